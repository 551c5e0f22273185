#include <bipedgen/runtime/body_offset.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {

OffsetSpline::OffsetSpline(double t_begin, double t_end, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw InputError({.what = "invalid knot spacing of the body offset",
                      .where = "balance options",
                      .expected = "a spacing > 0 s",
                      .got = fmt::format("{}", spacing),
                      .hint = "use 0.1 s"});
  if (!(t_end > t_begin) || !std::isfinite(t_end - t_begin))
    throw InputError({.what = "empty time span for the body offset",
                      .where = "balance options",
                      .expected = "t_end > t_begin",
                      .got = fmt::format("[{}, {}]", t_begin, t_end),
                      .hint = "the gait needs more than one sample"});
  t0_ = t_begin;
  intervals_ = std::max(1, static_cast<int>(std::ceil((t_end - t_begin) / spacing - 1e-9)));
  h_ = (t_end - t_begin) / intervals_;
  c_.assign(intervals_ + 3, 0.0);
}

void OffsetSpline::SetCoefficients(std::span<const double> c) {
  if (c.size() != c_.size())
    throw InputError({.what = "wrong number of body offset coefficients",
                      .where = "body offset",
                      .expected = fmt::format("{}", c_.size()),
                      .got = fmt::format("{}", c.size()),
                      .hint = "the coefficients belong to the gait and knot spacing they were found for"});
  for (const double v : c)
    if (!std::isfinite(v))
      throw InputError({.what = "a body offset coefficient is not finite",
                        .where = "body offset",
                        .expected = "finite offsets [m]",
                        .got = fmt::format("{}", v),
                        .hint = "rerun the optimization"});
  std::copy(c.begin(), c.end(), c_.begin());
}

int OffsetSpline::NearestCoefficient(double t) const noexcept {
  // Basis function k peaks at t0 + (k - 1) h.
  const double k = std::round((t - t0_) / h_) + 1.0;
  return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(c_.size() - 1)));
}

OffsetSpline::Basis OffsetSpline::BasisAt(double t) const noexcept {
  Basis B;
  if (c_.empty()) return B;
  const double s = std::clamp((t - t0_) / h_, 0.0, static_cast<double>(intervals_));
  const int j = std::min(static_cast<int>(s), intervals_ - 1);
  const double u = s - j, u2 = u * u, u3 = u2 * u, v = 1.0 - u;
  B.first = j;
  B.w = {v * v * v / 6.0, (3 * u3 - 6 * u2 + 4) / 6.0, (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0, u3 / 6.0};
  B.wd = {-v * v / (2 * h_), (3 * u2 - 4 * u) / (2 * h_), (-3 * u2 + 2 * u + 1) / (2 * h_), u2 / (2 * h_)};
  const double h2 = h_ * h_;
  B.wdd = {v / h2, (3 * u - 2) / h2, (-3 * u + 1) / h2, u / h2};
  return B;
}

OffsetSpline::Value OffsetSpline::Evaluate(double t) const noexcept {
  Value v;
  if (c_.empty()) return v;
  const Basis B = BasisAt(t);
  for (int k = 0; k < 4; ++k) {
    const double c = c_[B.first + k];
    v.b += B.w[k] * c, v.bd += B.wd[k] * c, v.bdd += B.wdd[k] * c;
  }
  return v;
}

}  // namespace bipedgen::runtime
