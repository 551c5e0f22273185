#include <bipedgen/model/paper_parameters.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <bipedgen/model/input_error.h>

namespace bipedgen::model {
namespace {

constexpr double kTol = 1e-12;

using Refusal = std::optional<InputError::Parts>;

Refusal Differs(const RobotModel& robot, const std::string& what, double left, double right) {
  if (std::abs(left - right) <= kTol * std::max(1.0, std::abs(left))) return std::nullopt;
  return InputError::Parts{.what = "the legs are not mirror images",
                           .where = robot.urdf_path + ": " + what,
                           .expected = "the right leg's value to mirror the left's",
                           .got = fmt::format("left {}, right {}", left, right),
                           .hint = "the shipped kernels share one set of lengths and masses between the legs "
                                   "(docs/model.md); this robot needs its own, which the commands derive and compile "
                                   "(app::LoadRobotKernels, docs/robot-files.md)"};
}

constexpr std::array<const char*, kJointsPerLeg> kRoleNames = {"hip yaw",    "hip roll",    "hip pitch",
                                                                "knee", "ankle pitch", "ankle roll"};
constexpr std::array<const char*, 3> kAxisNames = {"+x", "+y", "+z"};

}  // namespace

std::optional<LayoutDifference> PaperLayoutDifference(const RobotModel& robot) {
  for (const LegModel& leg : robot.legs) {
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const JointModel& at = leg.joints[static_cast<int>(leg.chain[k])];
      if (leg.chain[k] != static_cast<JointRole>(k))
        return LayoutDifference{at.name, fmt::format("the {} is joint {} of the leg from the body, the paper's {} is",
                                                     kRoleNames[static_cast<int>(at.role)], k + 1, kRoleNames[k])};
      const Eigen::Vector3d want = UnitVector(at.axis);
      if ((at.axis_vector - want).cwiseAbs().maxCoeff() > kTol)
        return LayoutDifference{
            at.name, fmt::format("axis {:.6g} {:.6g} {:.6g} in the body's axes at the zero pose, the paper's {} is {}",
                                 at.axis_vector.x(), at.axis_vector.y(), at.axis_vector.z(), kRoleNames[k],
                                 kAxisNames[static_cast<int>(at.axis)])};
    }
  }
  return std::nullopt;
}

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

namespace {

// Why PaperParameters refuses the robot, the first reason found; nothing when it accepts it.
Refusal PaperRefusal(const RobotModel& robot) {
  if (const std::optional<LayoutDifference> d = PaperLayoutDifference(robot))
    return InputError::Parts{
        .what = "the robot has not the paper's joint layout",
        .where = robot.urdf_path + ": joint '" + d->joint + "'",
        .expected = "legs chained hip yaw, roll, pitch, knee, ankle pitch, roll from the body, about "
                    "+z, +x, +y, +y, +y, +x of the body's axes at the zero pose",
        .got = d->what,
        .hint = "the shipped kernels are derived for the paper's layout (docs/model.md); this robot needs "
                "its own, which the commands derive and compile (app::LoadRobotKernels, docs/robot-files.md)"};
  const LegModel& left = robot.leg(Side::kLeft);
  const LegModel& right = robot.leg(Side::kRight);
  if (Refusal r =
          Differs(robot, "hip yaw origin y (d0/2)", left.joints[0].origin_xyz.y(), -right.joints[0].origin_xyz.y()))
    return r;
  for (int k = 0; k < kJointsPerLeg; ++k) {
    if (kLengthOfJoint[k] >= 0)
      if (Refusal r = Differs(robot, "joint '" + left.joints[k].name + "' origin z", left.joints[k].origin_xyz.z(),
                              right.joints[k].origin_xyz.z()))
        return r;
    if (Refusal r = Differs(robot, "link '" + left.segments[k].link + "' mass", left.segments[k].mass,
                            right.segments[k].mass))
      return r;
  }
  if (Refusal r = Differs(robot, "sole z (h6)", left.foot.sole_center.z(), right.foot.sole_center.z())) return r;
  return std::nullopt;
}

}  // namespace

bool HasPaperParameters(const RobotModel& robot) { return !PaperRefusal(robot); }

ParameterVector PaperParameters(const RobotModel& robot) {
  if (Refusal r = PaperRefusal(robot)) throw InputError(std::move(*r));
  const LegModel& left = robot.leg(Side::kLeft);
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
