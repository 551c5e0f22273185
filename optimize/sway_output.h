// The optimization's result files: the optimized joint trajectories (CSV and
// JSON, for position-controlled servos), the ZMP margins per sample, and the
// solver report. SI units and radians; numbers printed shortest round-trip.
#pragma once

#include <array>
#include <string>

#include <bipedgen/optimize/sway_optimizer.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/joint_torques.h>

namespace bipedgen::optimize {

using runtime::JointNames;

// t_s, then <joint>_rad for the 12 joints, then <joint>_rad_s.
std::string TrajectoryCsv(const runtime::Workspace& ws, const JointNames& names);
// {"time_s": [...], "joints": [{"name", "symbol", "position_unit", "position", "velocity_unit", "velocity"}]}.
std::string TrajectoryJson(const runtime::Workspace& ws, const JointNames& names);
// t_s, margin_lateral_m, margin_sagittal_m, margin_2d_m, support_leg_0L_1R, double_support.
std::string MarginsCsv(const runtime::Workspace& ws);

struct SolverReportInputs {
  const SwayOptimization& result;
  const SwayOptimizeOptions& options;
  const runtime::GaitPlan& plan;  // with the optimum's body offset
  const runtime::Workspace& ws;   // Analyze of plan at result.optimum.sway
  const JointNames& names;
};
// Status, solver, algorithm, raw code and message, iterations, evaluations,
// time, the optimum (with the body offset of the 2-D balance), the worst
// samples, the comparisons (paper start, paper phase), the sagittal margin,
// the lateral ranges of the ZMP and F points, each joint's deviation from the
// recorded angles, and the joints' margins to their limits and drive speed.
std::string SolverJson(const SolverReportInputs& in);

// Lateral ranges in O about the walking line (the mean y of the feet's F
// points over the walk) [m], for the comparison with the paper's figures.
struct LateralRanges {
  double zmp_min = 0, zmp_max = 0;
  std::array<double, 2> f_min{}, f_max{};  // F_L, F_R
};
LateralRanges ComputeLateralRanges(const runtime::Workspace& ws, runtime::ZmpForm form);

// Per joint: RMS and largest |q - q_recorded| over the samples [rad], q the
// analysed motion (sway and body offset included), q_recorded the retargeted
// recording's angle at the same time.
struct JointDeviation {
  std::array<double, runtime::kJointCount> rms{}, max{};
};
JointDeviation ComputeJointDeviation(const runtime::GaitPlan& plan, const runtime::Workspace& ws);

// The smallest distance of any joint to its position limits [rad], of any
// joint speed to the drive limit [rad/s] and of any joint torque to its effort
// limit (negative: beyond), where.
struct JointMargins {
  double position = 0, speed = 0;
  int position_joint = 0, speed_joint = 0;
  double position_t = 0, speed_t = 0;
  runtime::TorqueMargin torque;
};
JointMargins ComputeJointMargins(const runtime::GaitPlan& plan, const runtime::Workspace& ws);

}  // namespace bipedgen::optimize
