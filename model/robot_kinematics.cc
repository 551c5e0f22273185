#include <bipedgen/model/robot_kinematics.h>

#include <Eigen/Geometry>

namespace bipedgen::model {

LegPoint LegForward(const LegModel& leg, const LegAngles& q) {
  LegPoint out;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  for (const JointRole role : leg.chain) {
    const int r = static_cast<int>(role);
    const JointModel& j = leg.joints[r];
    at += axes * j.origin_xyz;
    axes = axes * Eigen::AngleAxisd(q[r], j.axis_vector).toRotationMatrix();
    out.segment_com[r] = at + axes * leg.segments[r].com;
  }
  out.F = at;
  out.S = at + axes * leg.foot.sole_center;
  out.foot_axes = axes;
  return out;
}

Eigen::Vector3d CenterOfMass(const RobotModel& robot, const std::array<LegAngles, 2>& q) {
  Eigen::Vector3d moment = robot.body.mass * robot.body.com;
  for (int side = 0; side < 2; ++side) {
    const LegPoint p = LegForward(robot.legs[side], q[side]);
    for (int r = 0; r < kJointsPerLeg; ++r) moment += robot.legs[side].segments[r].mass * p.segment_com[r];
  }
  return moment / robot.TotalMass();
}

}  // namespace bipedgen::model
