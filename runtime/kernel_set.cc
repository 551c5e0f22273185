#include <bipedgen/runtime/kernel_set.h>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::runtime {

namespace k = bipedgen::kernels;

KernelSet ShippedKernels(const model::RobotModel& robot) { return ShippedKernels(model::PaperParameters(robot)); }

KernelSet ShippedKernels(const model::ParameterVector& p) {
  KernelSet set;
  set.balance = {k::BalanceLeft, k::BalanceRight};
  set.balance_batch = {k::BalanceLeftBatch, k::BalanceRightBatch};
  set.zmp_sensitivity_batch = {k::ZmpSensitivityLeftBatch, k::ZmpSensitivityRightBatch};
  set.joint_torques_batch = {k::JointTorquesLeftBatch, k::JointTorquesRightBatch};
  set.skeleton_batch = k::SkeletonBatch;
  set.leg_kinematics = k::LegKinematics;
  set.params.assign(p.begin(), p.end());
  set.paper_layout = true;
  set.min_foot_separation = k::kMinFootSeparation;
  set.min_vertical_load_fraction = k::kMinVerticalLoadFraction;
  set.sole_depth = {p[model::kH6], p[model::kH6]};
  set.foot_mass = {p[model::kM6], p[model::kM6]};
  set.gravity = p[model::kGZ];
  set.origin = "shipped";
  return set;
}

void SetRobotValues(const model::RobotModel& robot, KernelSet& set) {
  for (const model::Side side : {model::Side::kLeft, model::Side::kRight}) {
    const model::LegModel& leg = robot.leg(side);
    const int s = static_cast<int>(side);
    set.sole_depth[s] = -leg.foot.sole_center.z();
    set.foot_mass[s] = leg.segments[static_cast<int>(leg.chain.back())].mass;
  }
  set.gravity = model::kGravityZ;
}

}  // namespace bipedgen::runtime
