#include <bipedgen/derive/biped/parameters.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <bipedgen/model/input_error.h>

namespace bipedgen::biped {
namespace {

constexpr double kTol = 1e-12;

Entry Constant(double v) { return {.param = -1, .scale = 0.0, .constant = v}; }
Entry Scaled(int param, double scale) { return {.param = param, .scale = scale, .constant = 0.0}; }
std::array<Entry, 3> Constants(const Eigen::Vector3d& v) { return {Constant(v.x()), Constant(v.y()), Constant(v.z())}; }

// Today's map of the paper's robot: its named lengths and masses as parameters.
RobotParameters PaperMap(const model::RobotModel& robot, const model::ParameterVector& defaults) {
  RobotParameters out;
  out.defaults = defaults;
  for (int p = 0; p < kNumParams; ++p) out.kernel_params.push_back(p);
  for (int side = 0; side < 2; ++side) {
    const model::LegModel& leg = robot.legs[side];
    const double sigma = model::SideSign(leg.side);
    ParameterMap::Leg& m = out.map.legs[side];
    for (int k = 0; k < kJoints; ++k) {
      const Eigen::Vector3d& o = leg.joints[k].origin_xyz;
      m.axis[k].elementary = leg.joints[k].axis;
      m.joint_origin[k] = Constants(o);
      if (k == 0) m.joint_origin[k][1] = Scaled(kD0, 0.5 * sigma);
      if (model::kLengthOfJoint[k] >= 0) m.joint_origin[k][2] = Scaled(model::kLengthOfJoint[k], -1.0);
      m.mass[k] = Scaled(kM1 + k, 1.0);
    }
    // Segment k spans from its joint to the next joint (or to the sole): a CoM
    // at the middle of that span scales with the span's length.
    for (int k = 0; k < kJoints; ++k) {
      const Eigen::Vector3d& c = leg.segments[k].com;
      m.com[k] = Constants(c);
      const int span = k + 1 < kJoints ? model::kLengthOfJoint[k + 1] : kH6;
      const double span_z = k + 1 < kJoints ? leg.joints[k + 1].origin_xyz.z() : leg.foot.sole_center.z();
      if (span >= 0 && c.z() != 0.0 && std::abs(c.z() - 0.5 * span_z) <= kTol) m.com[k][2] = Scaled(span, -0.5);
    }
    const Eigen::Vector3d& s = leg.foot.sole_center;
    m.sole = {Constant(s.x()), Constant(s.y()), Scaled(kH6, -1.0)};
  }
  out.map.body_com = Constants(robot.body.com);
  out.map.body_mass = Scaled(kM0, 1.0);
  out.map.shared_legs = true;
  return out;
}

// The kernels name the legs L and R (the separation's audit, the outputs):
// the left foot must be on the left, as PaperParameters asks of the hips.
void RequireLeftOnTheLeft(const model::RobotModel& robot) {
  std::array<double, 2> y{};
  for (int side = 0; side < 2; ++side)
    for (const model::JointModel& j : robot.legs[side].joints) y[side] += j.origin_xyz.y();
  if (y[0] > y[1]) return;
  throw InputError({.what = "the left leg is not on the left",
                    .where = robot.urdf_path + ": legs",
                    .expected = "the left leg's F at a larger y than the right's at the zero pose (y points left)",
                    .got = fmt::format("left {}, right {}", y[0], y[1]),
                    .hint = "swap the legs in the role map"});
}

Matrix3 ToMatrix3(const Eigen::Matrix3d& m) {
  Matrix3 out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = m(i, j);
  return out;
}

// Any other robot: each leg's own joints in its chain order, every number a
// constant; only g_Z is a parameter. `inertias`: the rigid segments' tensors.
RobotParameters GeneralMap(const model::RobotModel& robot, const model::SegmentInertias* inertias) {
  RequireLeftOnTheLeft(robot);
  RobotParameters out;
  out.paper_layout = false;
  out.defaults[kGZ] = model::kGravityZ;
  out.kernel_params = {kGZ};
  for (int side = 0; side < 2; ++side) {
    const model::LegModel& leg = robot.legs[side];
    ParameterMap::Leg& m = out.map.legs[side];
    for (int k = 0; k < kJoints; ++k) {
      const int role = static_cast<int>(leg.chain[k]);
      const model::JointModel& j = leg.joints[role];
      m.role[k] = role;
      m.joint_origin[k] = Constants(j.origin_xyz);
      m.axis[k] = JointAxis::Of({j.axis_vector.x(), j.axis_vector.y(), j.axis_vector.z()});
      m.com[k] = Constants(leg.segments[role].com);
      m.mass[k] = Constant(leg.segments[role].mass);
      if (inertias) m.inertia[k] = ToMatrix3(inertias->tensor[side][role]);
    }
    // The foot is the last link of the chain: the sole is in its frame.
    m.sole = Constants(leg.foot.sole_center);
  }
  out.map.body_com = Constants(robot.body.com);
  out.map.body_mass = Constant(robot.body.mass);
  out.map.shared_legs = false;
  return out;
}

}  // namespace

RobotParameters ReadParameters(const model::RobotModel& robot, model::InertiaModel inertia) {
  const model::SegmentInertias rigid =
      inertia == model::InertiaModel::kRigid ? model::RigidInertias(robot) : model::SegmentInertias{};
  RobotParameters p = model::HasPaperParameters(robot) && !rigid.any()
                          ? PaperMap(robot, model::PaperParameters(robot))
                          : GeneralMap(robot, rigid.any() ? &rigid : nullptr);
  p.inertia = inertia;
  p.rigid_segments = rigid.any();
  p.inertia_warnings = rigid.warnings;
  p.min_foot_separation = MinFootSeparation(robot);
  return p;
}

double MinFootSeparation(const model::RobotModel& robot) {
  std::array<double, 2> y{};
  for (int side = 0; side < 2; ++side)
    for (const model::JointModel& joint : robot.legs[side].joints) y[side] += joint.origin_xyz.y();
  return std::min(kMinFootSeparation, std::abs(y[0] - y[1]) / 3.0);
}

}  // namespace bipedgen::biped
