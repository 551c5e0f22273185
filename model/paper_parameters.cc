#include "model/paper_parameters.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "model/input_error.h"

namespace bipedgen::model {
namespace {

constexpr double kTol = 1e-12;

void RequireSame(const RobotModel& robot, const std::string& what, double left, double right) {
  if (std::abs(left - right) <= kTol * std::max(1.0, std::abs(left))) return;
  throw InputError({.what = "the legs are not mirror images",
                    .where = robot.urdf_path + ": " + what,
                    .expected = "the right leg's value to mirror the left's",
                    .got = fmt::format("left {}, right {}", left, right),
                    .hint = "the kernels share one set of lengths and masses between the legs (docs/model.md); "
                            "make the URDF symmetric"});
}

}  // namespace

const std::array<ParameterInfo, kNumParams>& ParameterTable() {
  static const std::array<ParameterInfo, kNumParams> table = {{
      {"d0", "m", "lateral distance between the hip joints"},
      {"l1", "m", "hip joint below R"},
      {"l2", "m", "hip roll to hip pitch"},
      {"l3", "m", "thigh: hip pitch to knee"},
      {"l4", "m", "shin: knee to ankle pitch"},
      {"l5", "m", "ankle pitch to ankle roll (F)"},
      {"h6", "m", "F above the sole point S"},
      {"m0", "kg", "body (trunk) at R"},
      {"m1", "kg", "upper part of the hip"},
      {"m2", "kg", "lower part of the hip"},
      {"m3", "kg", "thigh"},
      {"m4", "kg", "shin"},
      {"m5", "kg", "ankle"},
      {"m6", "kg", "foot"},
      {"gZ", "m/s^2", "gravity along z of R (negative)"},
  }};
  return table;
}

ParameterVector PaperParameters(const RobotModel& robot) {
  const LegModel& left = robot.leg(Side::kLeft);
  const LegModel& right = robot.leg(Side::kRight);
  RequireSame(robot, "hip yaw origin y (d0/2)", left.joints[0].origin_xyz.y(), -right.joints[0].origin_xyz.y());
  for (int k = 0; k < kJointsPerLeg; ++k) {
    if (kLengthOfJoint[k] >= 0)
      RequireSame(robot, "joint '" + left.joints[k].name + "' origin z", left.joints[k].origin_xyz.z(),
                  right.joints[k].origin_xyz.z());
    RequireSame(robot, "link '" + left.segments[k].link + "' mass", left.segments[k].mass, right.segments[k].mass);
  }
  RequireSame(robot, "sole z (h6)", left.foot.sole_center.z(), right.foot.sole_center.z());
  if (left.joints[0].origin_xyz.y() <= 0.0)
    throw InputError({.what = "the left hip is not on the left",
                      .where = robot.urdf_path + ": joint '" + left.joints[0].name + "'",
                      .expected = "origin y > 0 (y points to the left, docs/model.md)",
                      .got = fmt::format("{}", left.joints[0].origin_xyz.y()),
                      .hint = "swap the legs in the role map"});
  ParameterVector p{};
  p[kD0] = 2.0 * left.joints[0].origin_xyz.y();
  for (int k = 0; k < kJointsPerLeg; ++k)
    if (kLengthOfJoint[k] >= 0) p[kLengthOfJoint[k]] = -left.joints[k].origin_xyz.z();
  p[kH6] = -left.foot.sole_center.z();
  p[kM0] = robot.body.mass;
  for (int k = 0; k < kJointsPerLeg; ++k) p[kM1 + k] = left.segments[k].mass;
  p[kGZ] = kGravityZ;
  return p;
}

}  // namespace bipedgen::model
