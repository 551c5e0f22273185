#include <bipedgen/app/cli.h>

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <numbers>
#include <optional>
#include <regex>

#include <bipedgen/app/data_dir.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/input_text.h>

namespace bipedgen::app {
namespace {

// The value as a finite decimal number, or the reason it is not one.
std::optional<double> Decimal(const std::string& text, std::string& why) {
  static const std::regex kDecimal(R"(^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$)");
  if (text.empty()) {
    why = "empty value: expected a number";
    return std::nullopt;
  }
  if (!std::regex_match(text, kDecimal)) {
    why = fmt::format("expected a decimal number, got {}", QuoteForMessage(text));
    return std::nullopt;
  }
  const double x = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(x)) {
    why = fmt::format("expected a finite number, got {} (beyond a double)", QuoteForMessage(text));
    return std::nullopt;
  }
  return x;
}

CLI::Validator RealCheck(std::function<bool(double)> ok, std::string expected, std::string description) {
  return CLI::Validator(
      [ok = std::move(ok), expected = std::move(expected)](std::string& text) -> std::string {
        std::string why;
        const std::optional<double> x = Decimal(text, why);
        if (!x) return why;
        if (!ok(*x)) return fmt::format("expected {}, got {:.6g}", expected, *x);
        return "";
      },
      std::move(description));
}

}  // namespace

CLI::Validator FiniteReal() {
  return RealCheck([](double) { return true; }, "a finite number", "NUMBER");
}

CLI::Validator PositiveReal() {
  return RealCheck([](double x) { return x > 0.0; }, "a number > 0", "POSITIVE");
}

CLI::Validator NonNegativeReal() {
  return RealCheck([](double x) { return x >= 0.0; }, "a number >= 0", "NONNEGATIVE");
}

CLI::Validator RealIn(double lo, double hi, const std::string& unit) {
  const std::string range = fmt::format("{:.6g} to {:.6g}{}{}", lo, hi, unit.empty() ? "" : " ", unit);
  return RealCheck([lo, hi](double x) { return x >= lo && x <= hi; }, range, "in " + range);
}

std::string AutoOrInProblem(const std::string& text, double lo, double hi, const std::string& noun,
                            const std::string& unit) {
  if (text == "auto") return "";
  const std::string range = fmt::format("{:.6g} to {:.6g}{}{}", lo, hi, unit.empty() ? "" : " ", unit);
  std::string why;
  const std::optional<double> x = Decimal(text, why);
  if (!x) return fmt::format("expected auto or {} in {}, {}", noun, range, why.substr(why.find("got")));
  if (!(*x >= lo && *x <= hi)) return fmt::format("expected auto or {} in {}, got {:.6g}", noun, range, *x);
  return "";
}

namespace {

CLI::Validator AutoOrIn(double lo, double hi, const std::string& noun, const std::string& unit = "") {
  return CLI::Validator([=](std::string& text) { return AutoOrInProblem(text, lo, hi, noun, unit); }, "auto|VALUE");
}

}  // namespace

CLI::Validator PhaseValue() { return RealIn(-2 * std::numbers::pi, 2 * std::numbers::pi, "rad"); }

CLI::Validator IntegerIn(long lo, long hi) {
  const std::string range = fmt::format("{} to {}", lo, hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        static const std::regex kInteger(R"(^[+-]?[0-9]+$)");
        if (text.empty()) return "empty value: expected a whole number";
        if (!std::regex_match(text, kInteger))
          return fmt::format("expected a whole number in decimal digits, got {}", QuoteForMessage(text));
        // CLI11 reads a leading 0 as octal: drop the zeros, keeping one digit.
        const std::size_t digits = text[0] == '+' || text[0] == '-' ? 1 : 0;
        const std::size_t first = std::min(text.find_first_not_of('0', digits), text.size() - 1);
        text = (text[0] == '-' ? "-" : "") + text.substr(first);
        errno = 0;
        const long long v = std::strtoll(text.c_str(), nullptr, 10);
        if (errno == ERANGE || v < lo || v > hi) return fmt::format("expected {}, got {}", range, QuoteForMessage(text));
        return "";
      },
      "in " + range);
}

CLI::Validator PathValue() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty()) return "empty path: expected a file or folder path";
        if (!IsUtf8(text))
          return fmt::format("path is not UTF-8: expected a path in UTF-8 (bipedgen records it in JSON), got {} "
                             "(rename the file or folder)",
                             QuoteForMessage(text, 200));
        return "";
      },
      "PATH");
}

void AddCommonOptions(CLI::App& cmd, CommonOptions& o, const std::string& default_out) {
  o.robot = DefaultRobotPath();
  o.gait = DefaultGaitPath();
  o.out = default_out;
  cmd.add_option("--robot", o.robot, "robot URDF; its role map <stem>.roles.json beside it")
      ->check(PathValue())
      ->capture_default_str();
  cmd.add_option("--roles", o.roles, "role map (default: beside the URDF)")->check(PathValue());
  cmd.add_option("--inertia", o.inertia,
                 "the leg segments: point masses (the paper's eq. 5) or rigid bodies with the URDF's inertia "
                 "tensors (their rates of angular momentum move the ZMP)")
      ->check(CLI::IsMember({"point", "rigid"}))
      ->capture_default_str();
  cmd.add_option("--gait", o.gait, "recorded gait: OpenSim .mot/.sto, .csv or BVH motion capture .bvh")
      ->check(PathValue())
      ->capture_default_str();
  cmd.add_option("--csv-angle-unit", o.csv_angle_unit, "unit of the angle columns of a .csv gait")
      ->check(CLI::IsMember({"deg", "rad"}))
      ->capture_default_str();
  cmd.add_option("--knee-sign", o.knee_sign,
                 "which way the gait's knee_angle counts flexion: auto (detected from the walk), negative "
                 "(Gait2392, Gait2354) or positive (Rajagopal 2015)")
      ->check(CLI::IsMember({"auto", "negative", "positive"}))
      ->capture_default_str();
  cmd.add_option("--bvh-map", o.bvh_map,
                 "for a .bvh gait: a role map naming the skeleton's pelvis, thigh, shank and foot joints "
                 "(default: the common skeletons' names; docs/gait-files.md)")
      ->check(PathValue());
  cmd.add_option("--out", o.out, "output folder")->check(PathValue())->capture_default_str();
  cmd.add_flag("-q,--quiet", o.quiet, "print nothing but errors");
}

void AddPipelineOptions(CLI::App& cmd, PipelineOptions& o) {
  cmd.add_option("--time-scale", o.time_scale,
                 "drive-limit: the smallest slow-down that keeps every joint within the drive speed limit; fixed: "
                 "--seconds-per-sample per recorded sample (the paper's 0.08 s)")
      ->check(CLI::IsMember({"drive-limit", "fixed"}))
      ->capture_default_str();
  cmd.add_option("--seconds-per-sample", o.seconds_per_sample,
                 "robot time per recorded sample for --time-scale fixed [s], 0.001 to 60 (docs/errors.md says why)")
      ->check(RealIn(kMinSecondsPerSample, kMaxSecondsPerSample, "s"))
      ->capture_default_str();
  cmd.add_option("--zmp", o.zmp, "ZMP for the margins: eq5 (all point masses) or eq6 (CG only)")
      ->check(CLI::IsMember({"eq5", "eq6"}))
      ->capture_default_str();
  cmd.add_option("--oversample", o.oversample, "analysis samples per recorded sample")
      ->transform(IntegerIn(1, 64))
      ->capture_default_str();
  cmd.add_option("--floor", o.floor,
                 "recorded: the recording's world frame (the standing foot still, the floor stepping at each change "
                 "of support; the paper's); flat: every contact a footprint on z = 0, the legs by exact IK")
      ->check(CLI::IsMember({"recorded", "flat"}))
      ->capture_default_str();
  cmd.add_option("--stride-scale", o.stride_scale,
                 "the hips' flexion scaled about its mean by this (0.1 to 1), shortening the steps; auto: on the flat "
                 "floor, the longest of 1, 0.9, ..., 0.5 the robot's legs reach (and, for optimize, balance), else 1")
      ->check(AutoOrIn(0.1, 1.0, "a scale"))
      ->capture_default_str();
  cmd.add_option("--smoothing", o.smoothing,
                 "each recorded joint's smoothing spline leaves this RMS residual [deg]; auto: 0.1 deg, or the "
                 "recording's noise where its fourth differences show more (docs/motion.md)")
      ->check(AutoOrIn(0.0, kMaxSmoothingDeg, "an RMS", "deg"))
      ->capture_default_str();
}


void AddDeriveOptions(CLI::App& cmd, DeriveOptions& o) {
  cmd.add_flag("--check", o.check, "compare the folder with the derivation; exit 4 and list the files when it is stale");
  cmd.add_flag("--bench-kernels", o.bench_kernels,
               "emit the benchmark's kernels (Core and Full, docs/benchmarks.md) instead of the product's, into --out "
               "DIR (not generated/; the bench build makes them in its build tree); the paper's robot only");
  cmd.add_option("--compare-paper", o.compare_paper,
                 "also write the paper's printed equations beside the derived ones to this Markdown file "
                 "(docs/derivation.md)")
      ->check(PathValue());
  // Checked by RunDerive, so that a bad value gets the InputError's what,
  // expected, got and hint (docs/errors.md).
  cmd.add_option("--scalar", o.scalar,
                 "the kernels' scalar type: double (default, generated/) or float (namespace "
                 "bipedgen::kernels_float, into the --out folder; docs/controller.md)");
}

int RunReportingErrors(const std::string& program, const std::function<ExitCode()>& command) {
  const auto fail = [&](ExitCode code, const std::string& message) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), message.c_str());
    return ToInt(code);
  };
  try {
    return ToInt(command());
  } catch (const InputError& e) {
    return fail(ExitCode::kBadInput, e.what());
  } catch (const std::exception& e) {
    return fail(ExitCode::kInternalError,
                std::string("internal error: ") + e.what() + " (please report this with the command line)");
  }
}

std::string DefaultRobotPath() { return DataDir() + "/robots/trojnacki2011.urdf"; }
std::string DefaultGaitPath() { return DataDir() + "/data/gait/subject01_walk1_ik.mot"; }


}  // namespace bipedgen::app
