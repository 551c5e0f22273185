#include <bipedgen/runtime/biped_model.h>

#include <Eigen/Core>
#include <fmt/format.h>

#include <cmath>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {

namespace {

namespace k = bipedgen::kernels;

// The values every kernel set takes from the robot itself, not from its kernels' parameters.
void SetBodyValues(const model::RobotModel& robot, BipedModel& set) {
  set.sole = CommonSole(robot);
  set.total_mass = robot.TotalMass();
}

}  // namespace

BipedModel ShippedKernels(const model::RobotModel& robot) {
  const model::ParameterVector p = model::PaperParameters(robot);
  BipedModel set;
  set.balance = {k::BalanceLeft, k::BalanceRight};
  set.balance_batch = {k::BalanceLeftBatch, k::BalanceRightBatch};
  set.zmp_sensitivity_batch = {k::ZmpSensitivityLeftBatch, k::ZmpSensitivityRightBatch};
  set.joint_torques_batch = {k::JointTorquesLeftBatch, k::JointTorquesRightBatch};
  set.torque_sensitivity_batch = {k::TorqueSensitivityLeftBatch, k::TorqueSensitivityRightBatch};
  set.skeleton_batch = k::SkeletonBatch;
  set.leg_kinematics = k::LegKinematics;
  set.params.assign(p.begin(), p.end());
  set.paper_layout = true;
  set.min_foot_separation = k::kMinFootSeparation;
  set.min_vertical_load_fraction = k::kMinVerticalLoadFraction;
  set.sole_depth = {p[model::kH6], p[model::kH6]};
  set.foot_mass = {p[model::kM6], p[model::kM6]};
  set.leg_length = {p[model::kL3] + p[model::kL4], p[model::kL3] + p[model::kL4]};
  set.gravity = p[model::kGZ];
  set.joint_sign.fill(1.0);  // the paper's layout: every axis its role's
  set.origin = "shipped";
  SetBodyValues(robot, set);
  return set;
}

void SetRobotValues(const model::RobotModel& robot, BipedModel& set) {
  for (const model::Side side : model::kSides) {
    const model::LegModel& leg = robot.leg(side);
    const int s = model::SideIndex(side);
    set.sole_depth[s] = -leg.foot.sole_center.z();
    set.foot_mass[s] = leg.segments[static_cast<int>(leg.chain.back())].mass;
    // Joint positions at the zero pose, along the chain.
    std::array<Eigen::Vector3d, model::kJointsPerLeg> at;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const model::JointRole role : leg.chain) {
      p += leg.joints[static_cast<int>(role)].origin_xyz;
      at[static_cast<int>(role)] = p;
    }
    const auto where = [&at](model::JointRole r) { return at[static_cast<int>(r)]; };
    set.leg_length[s] = (where(model::JointRole::kKnee) - where(model::JointRole::kHipPitch)).norm() +
                        (where(model::JointRole::kAnklePitch) - where(model::JointRole::kKnee)).norm();
    for (int k = 0; k < model::kJointsPerLeg; ++k) {
      const model::JointModel& joint = leg.joints[k];
      set.joint_sign[s * model::kJointsPerLeg + k] = joint.axis_vector[static_cast<int>(joint.axis)] < 0.0 ? -1.0 : 1.0;
    }
  }
  set.gravity = model::kGravityZ;
  SetBodyValues(robot, set);
}

SoleSize CommonSole(const model::RobotModel& robot) {
  const model::FootModel &left = robot.leg(model::Side::kLeft).foot, &right = robot.leg(model::Side::kRight).foot;
  constexpr double kTolerance = 1e-9;  // [m]
  if (std::abs(left.length_x - right.length_x) > kTolerance || std::abs(left.width_y - right.width_y) > kTolerance)
    throw InputError({.what = "the feet's soles differ in size",
                      .where = robot.urdf_path + ": links '" + left.link + "', '" + right.link + "'",
                      .expected = "one sole rectangle for both feet (the support polygon takes one size)",
                      .got = fmt::format("left {} x {} m, right {} x {} m", left.length_x, left.width_y,
                                         right.length_x, right.width_y),
                      .hint = "give both feet the same sole in the URDF's collision boxes or the role map's "
                              "\"sole\" (docs/robot-files.md)"});
  return {left.length_x, left.width_y};
}

}  // namespace bipedgen::runtime
