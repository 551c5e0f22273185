// The bipedgen subcommands. Each takes its parsed options and returns an exit
// code; InputError propagates to main, which reports it (exit 2).
#pragma once

#include <string>

#include "app/exit_codes.h"

namespace bipedgen::app {

// Options shared by every subcommand.
struct CommonOptions {
  std::string robot;   // URDF; its role map beside it unless roles is set
  std::string roles;
  std::string gait;    // .mot/.sto/.csv
  std::string csv_angle_unit = "deg";
  std::string out;     // output folder
  bool quiet = false;
};

// The shipped defaults: the paper's robot and the OpenSim recording.
std::string DefaultRobotPath();
std::string DefaultGaitPath();

struct DeriveOptions {
  bool check = false;         // compare with the folder instead of writing it
  std::string compare_paper;  // if set: write the paper comparison (docs/derivation.md) here
};

ExitCode RunAnalyze(const CommonOptions& common);
ExitCode RunDerive(const CommonOptions& common, const DeriveOptions& options);

}  // namespace bipedgen::app
