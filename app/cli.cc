#include "app/cli.h"

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "model/input_error.h"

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

}  // namespace

void AddCommonOptions(CLI::App& cmd, CommonOptions& o, const std::string& default_out) {
  o.robot = DefaultRobotPath();
  o.gait = DefaultGaitPath();
  o.out = default_out;
  cmd.add_option("--robot", o.robot, "robot URDF; its role map <stem>.roles.json beside it")
      ->capture_default_str();
  cmd.add_option("--roles", o.roles, "role map (default: beside the URDF)");
  cmd.add_option("--gait", o.gait, "recorded gait: OpenSim .mot/.sto, .csv or BVH motion capture .bvh")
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
                 "(default: the common skeletons' names; docs/gait-files.md)");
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
  cmd.add_option("--floor", o.floor,
                 "recorded: the recording's world frame (the standing foot still, the floor stepping at each change "
                 "of support; the paper's); flat: every contact a footprint on z = 0, the legs by exact IK")
      ->check(CLI::IsMember({"recorded", "flat"}))
      ->capture_default_str();
}


void AddDeriveOptions(CLI::App& cmd, DeriveOptions& o) {
  cmd.add_flag("--check", o.check, "compare the folder with the derivation; exit 4 and list the files when it is stale");
  cmd.add_option("--compare-paper", o.compare_paper,
                 "also write the paper's printed equations beside the derived ones to this Markdown file "
                 "(docs/derivation.md)");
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
