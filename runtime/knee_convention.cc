#include <bipedgen/runtime/knee_convention.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct KneeExtent {
  double positive = 0.0, negative = 0.0;  // the largest angle each way [rad], >= 0
};

KneeExtent ExtentOf(std::span<const double> knee) {
  KneeExtent e;
  for (const double a : knee) e.positive = std::max(e.positive, a), e.negative = std::max(e.negative, -a);
  return e;
}

// The way this knee flexes, or nothing when its range says neither clearly.
std::optional<KneeSign> SignOf(const KneeExtent& e) {
  if (e.positive >= kKneeMinFlexionRad && e.negative <= kKneeMaxCounterShare * e.positive)
    return KneeSign::kFlexionPositive;
  if (e.negative >= kKneeMinFlexionRad && e.positive <= kKneeMaxCounterShare * e.negative)
    return KneeSign::kFlexionNegative;
  return std::nullopt;
}

std::string RangeText(const KneeExtent& e) {
  return fmt::format("{:+.1f}..{:+.1f} deg", -e.negative * kDeg, e.positive * kDeg);
}

}  // namespace

std::string KneeSignName(KneeSign sign) {
  switch (sign) {
    case KneeSign::kFlexionNegative: return "flexion negative (Gait2392)";
    case KneeSign::kFlexionPositive: return "flexion positive (Rajagopal)";
    case KneeSign::kDetect: break;
  }
  return "detected from the data";
}

KneeSign DetectKneeSign(std::span<const double> left, std::span<const double> right,
                        const std::string& source) {
  const KneeExtent el = ExtentOf(left), er = ExtentOf(right);
  const std::optional<KneeSign> sl = SignOf(el), sr = SignOf(er);
  const std::string ranges = fmt::format("knee_angle L {}, R {}", RangeText(el), RangeText(er));
  const char* hint =
      "give the convention with --knee-sign negative (Gait2392, Gait2354) or positive (Rajagopal 2015 and "
      "the models built on it)";
  if (sl && sr && *sl != *sr)
    throw InputError({.what = "the knees flex in opposite directions",
                      .where = source,
                      .expected = "both knee_angle columns flexing the same way",
                      .got = ranges,
                      .hint = "one of the knee columns is negated or from another model; repair the file"});
  if (!sl && !sr)
    throw InputError({.what = "the knee convention cannot be told from the data",
                      .where = source,
                      .expected = fmt::format("a knee flexing at least {:.0f} deg one way and at most {:.0f}% of that the "
                                              "other (a walking knee)",
                                              kKneeMinFlexionRad * kDeg, kKneeMaxCounterShare * 100),
                      .got = ranges,
                      .hint = hint});
  return sl ? *sl : *sr;
}

}  // namespace bipedgen::runtime
