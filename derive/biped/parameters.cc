#include "derive/biped/parameters.h"

#include <cmath>

namespace bipedgen::biped {
namespace {

constexpr double kTol = 1e-12;

Axis3 ToAxis(model::Axis a) {
  switch (a) {
    case model::Axis::kX: return Axis3::kX;
    case model::Axis::kY: return Axis3::kY;
    case model::Axis::kZ: return Axis3::kZ;
  }
  return Axis3::kZ;
}

Entry Constant(double v) { return {.param = -1, .scale = 0.0, .constant = v}; }
Entry Scaled(int param, double scale) { return {.param = param, .scale = scale, .constant = 0.0}; }

}  // namespace

RobotParameters ReadParameters(const model::RobotModel& robot) {
  RobotParameters out;
  out.defaults = model::PaperParameters(robot);
  for (int side = 0; side < 2; ++side) {
    const model::LegModel& leg = robot.legs[side];
    const double sigma = model::SideSign(leg.side);
    ParameterMap::Leg& m = out.map.legs[side];
    for (int k = 0; k < kJoints; ++k) {
      const Eigen::Vector3d& o = leg.joints[k].origin_xyz;
      m.axis[k] = ToAxis(leg.joints[k].axis);
      m.joint_origin[k] = {Constant(o.x()), Constant(o.y()), Constant(o.z())};
      if (k == 0) m.joint_origin[k][1] = Scaled(kD0, 0.5 * sigma);
      if (model::kLengthOfJoint[k] >= 0) m.joint_origin[k][2] = Scaled(model::kLengthOfJoint[k], -1.0);
    }
    // Segment k spans from its joint to the next joint (or to the sole): a CoM
    // at the middle of that span scales with the span's length.
    for (int k = 0; k < kJoints; ++k) {
      const Eigen::Vector3d& c = leg.segments[k].com;
      m.com[k] = {Constant(c.x()), Constant(c.y()), Constant(c.z())};
      const int span = k + 1 < kJoints ? model::kLengthOfJoint[k + 1] : kH6;
      const double span_z = k + 1 < kJoints ? leg.joints[k + 1].origin_xyz.z() : leg.foot.sole_center.z();
      if (span >= 0 && c.z() != 0.0 && std::abs(c.z() - 0.5 * span_z) <= kTol) m.com[k][2] = Scaled(span, -0.5);
    }
    const Eigen::Vector3d& s = leg.foot.sole_center;
    m.sole = {Constant(s.x()), Constant(s.y()), Scaled(kH6, -1.0)};
  }
  const Eigen::Vector3d& b = robot.body.com;
  out.map.body_com = {Constant(b.x()), Constant(b.y()), Constant(b.z())};
  return out;
}

}  // namespace bipedgen::biped
