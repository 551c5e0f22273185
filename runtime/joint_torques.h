// The joint torques a planned motion needs, from the JointTorques kernels on
// each sample's reactions and contact points (the force distribution Analyze
// found: eq. 10-11 at the ZMP in single support, the staged split in double
// support), and their margin to the drives' efforts.
#pragma once

#include <array>

#include <bipedgen/runtime/analysis.h>

namespace bipedgen::runtime {

// tau[kJointCount] [N m], q order, positive turning the child segment about
// the joint's axis.
void SampleJointTorques(const SampleResult& s, const double* params, double* tau) noexcept;

// The smallest effort - |tau| over the walk [N m] (negative: beyond the
// effort), the joint and the time; joints without an effort limit are left out
// (margin +inf when none has one).
struct TorqueMargin {
  double margin = 0.0;
  double torque = 0.0;  // tau there [N m]
  int joint = 0;
  double t = 0.0;
  std::array<double, kJointCount> peak{};  // per joint: max |tau| [N m]
};
TorqueMargin ComputeTorqueMargin(const GaitPlan& plan, const Workspace& ws) noexcept;

}  // namespace bipedgen::runtime
