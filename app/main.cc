// bipedgen: derive, analyze, optimize and report a biped's balanced gait.
// Thin: parses options, calls the libraries, maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "model/input_error.h"

#ifndef BIPEDGEN_VERSION
#error "BIPEDGEN_VERSION must be defined by the build"
#endif
#ifndef BIPEDGEN_DATA_DIR
#error "BIPEDGEN_DATA_DIR must be defined by the build"
#endif

namespace bipedgen::app {
namespace {

// The shipped robot and gait live in the data folder; BIPEDGEN_DATA_DIR in the
// environment points elsewhere (an installed tree, a user's copy).
std::string DataDir() {
  const char* env = std::getenv("BIPEDGEN_DATA_DIR");
  return env && *env ? env : BIPEDGEN_DATA_DIR;
}

void AddCommonOptions(CLI::App& cmd, CommonOptions& o, const std::string& default_out) {
  o.robot = DefaultRobotPath();
  o.gait = DefaultGaitPath();
  o.out = default_out;
  cmd.add_option("--robot", o.robot, "robot URDF; its role map <stem>.roles.json beside it")
      ->capture_default_str();
  cmd.add_option("--roles", o.roles, "role map (default: beside the URDF)");
  cmd.add_option("--gait", o.gait, "recorded gait: OpenSim .mot/.sto or .csv")->capture_default_str();
  cmd.add_option("--csv-angle-unit", o.csv_angle_unit, "unit of the angle columns of a .csv gait")
      ->check(CLI::IsMember({"deg", "rad"}))
      ->capture_default_str();
  cmd.add_option("--out", o.out, "output folder")->capture_default_str();
  cmd.add_flag("-q,--quiet", o.quiet, "print nothing but errors");
}

void AddPipelineOptions(CLI::App& cmd, PipelineOptions& o) {
  cmd.add_option("--time-scale", o.time_scale,
                 "drive-limit: the smallest slow-down that keeps every joint within the drive speed limit; fixed: "
                 "--seconds-per-sample per recorded sample (the paper's 0.08 s)")
      ->check(CLI::IsMember({"drive-limit", "fixed"}))
      ->capture_default_str();
  cmd.add_option("--seconds-per-sample", o.seconds_per_sample, "robot time per recorded sample for --time-scale fixed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--zmp", o.zmp, "ZMP for the margins: eq5 (all point masses) or eq6 (CG only)")
      ->check(CLI::IsMember({"eq5", "eq6"}))
      ->capture_default_str();
  cmd.add_option("--oversample", o.oversample, "analysis samples per recorded sample")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
}

int Fail(ExitCode code, const std::string& message) {
  std::fprintf(stderr, "bipedgen: error: %s\n", message.c_str());
  return ToInt(code);
}

}  // namespace

std::string DefaultRobotPath() { return DataDir() + "/robots/trojnacki2011.urdf"; }
std::string DefaultGaitPath() { return DataDir() + "/data/gait/subject01_walk1_ik.mot"; }

int Main(int argc, char** argv) {
  CLI::App app{"bipedgen: a biped's balance equations, derived symbolically, emitted as "
               "singularity-free C++ kernels, and its lateral sway optimized so the ZMP stays "
               "in the foot.\nExit codes: 0 ok, 1 internal error, 2 bad input, 3 infeasible, "
               "4 generated code stale."};
  app.set_version_flag("--version", std::string("bipedgen ") + BIPEDGEN_VERSION);
  app.require_subcommand(1);

  CommonOptions analyze_opts;
  PipelineOptions analyze_pipeline;
  AnalyzeOptions analyze_flags;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "run the paper's pipeline on the robot and the gait with a given sway; write out/");
  AddCommonOptions(*analyze, analyze_opts, "out");
  AddPipelineOptions(*analyze, analyze_pipeline);
  analyze->add_option("--amplitude", analyze_flags.amplitude,
                      "sway amplitude th2 [rad]: one, or one per double-support window")
      ->capture_default_str();
  analyze->add_option("--phase", analyze_flags.phase,
                      "sway phase offset [rad]: 0 puts the largest inclination in mid double support (the "
                      "paper's choice), pi/2 = 1.5708 in mid single support")
      ->capture_default_str();

  CommonOptions derive_opts;
  DeriveOptions derive_flags;
  CLI::App* derive = app.add_subcommand(
      "derive", "derive the balance equations for the robot and emit the kernels into generated/");
  AddCommonOptions(*derive, derive_opts, "generated");
  derive->add_flag("--check", derive_flags.check,
                   "compare the folder with the derivation; exit 4 and list the files when it is stale");
  derive->add_option("--compare-paper", derive_flags.compare_paper,
                     "also write the paper's printed equations beside the derived ones to this Markdown file "
                     "(docs/derivation.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : ToInt(ExitCode::kBadInput);
  }

  try {
    if (*analyze) return ToInt(RunAnalyze(analyze_opts, analyze_pipeline, analyze_flags));
    if (*derive) return ToInt(RunDerive(derive_opts, derive_flags));
  } catch (const InputError& e) {
    return Fail(ExitCode::kBadInput, e.what());
  } catch (const std::exception& e) {
    return Fail(ExitCode::kInternalError, std::string("internal error: ") + e.what() +
                                              " (please report this with the command line)");
  }
  return Fail(ExitCode::kInternalError, "no subcommand ran");
}

}  // namespace bipedgen::app

int main(int argc, char** argv) { return bipedgen::app::Main(argc, argv); }
