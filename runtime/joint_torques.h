// The joint torques a planned motion needs, from the JointTorques kernels on
// each sample's reactions and contact points (the force distribution Analyze
// found: eq. 10-11 at the ZMP in single support, the staged split in double
// support), and their margin to the drives' efforts.
#pragma once

#include <array>

#include <bipedgen/runtime/analysis.h>

namespace bipedgen::runtime {

// The smallest effort - |tau| over the walk [N m] (negative: beyond the
// effort), the joint and the time (the earliest where several tie); tau in q
// order, positive turning the child segment about the joint's axis; joints
// without an effort limit are left out (margin +inf when none has one). The
// kernels' batch form on blocks of kSampleBlock samples (one block's buffers
// allocated per call).
struct TorqueMargin {
  double margin = 0.0;
  double torque = 0.0;  // tau there [N m]
  int joint = 0;
  double t = 0.0;
  std::array<double, kJointCount> peak{};  // per joint: max |tau| [N m]
};
TorqueMargin ComputeTorqueMargin(const GaitPlan& plan, const Workspace& ws);

}  // namespace bipedgen::runtime
