#include <bipedgen/runtime/leg_ik.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::runtime {
namespace {

namespace k = bipedgen::kernels;

// kernels::LegKinematics' layout: per leg (L at 0, R at kPerLeg) F, the foot's
// rotation row by row, then per joint dF/dth and the joint's axis
// (tests/runtime/leg_ik_test.cc checks these against kLegKinematicsOutputNames).
constexpr int kPerLeg = 48, kFoot = 3, kJointBlock = 12, kPerJoint = 6;
constexpr double kTolerance = 1e-12;
constexpr int kMaxIterations = 20;
// Without a closed form, Newton may start far from the target (a bent leg,
// or a recorded pose with the knee straight): more steps, each at most this
// long [rad].
constexpr int kMaxIterationsWithoutClosedForm = 60;
constexpr double kMaxStepWithoutClosedForm = 0.3;

// The knee bent by 0.6 rad, the hip and the ankle pitched back by half of it
// each: the foot level and the knee forward, in the URDF's signs.
LegAngles BentLeg(const BipedModel& kernels, model::Side side) noexcept {
  constexpr LegAngles kPaper = {0.0, 0.0, -0.3, 0.6, -0.3, 0.0};
  LegAngles th{};
  for (int k = 0; k < model::kJointsPerLeg; ++k)
    th[k] = kernels.joint_sign[static_cast<int>(side) * model::kJointsPerLeg + k] * kPaper[k];
  return th;
}

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

LegKinematicsValue EvaluateLegKinematics(const BipedModel& kernels, model::Side side,
                                         const LegAngles& th) noexcept {
  double q[k::LegKinematicsDims::kQ] = {};
  const int leg = static_cast<int>(side);
  std::copy(th.begin(), th.end(), q + leg * model::kJointsPerLeg);
  double out[k::LegKinematicsDims::kOut];
  kernels.leg_kinematics(q, kernels.params.data(), out);
  const double* o = out + leg * kPerLeg;
  LegKinematicsValue v;
  v.F = {o[0], o[1], o[2]};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.foot(r, c) = o[kFoot + 3 * r + c];
  for (int j = 0; j < model::kJointsPerLeg; ++j)
    for (int c = 0; c < 6; ++c) v.jacobian(c, j) = o[kJointBlock + kPerJoint * j + c];
  return v;
}

LegAngles ClosedFormLegIk(const BipedModel& kernels, model::Side side, const LegTarget& target,
                          bool* reachable) noexcept {
  using model::kD0, model::kL1, model::kL2, model::kL3, model::kL4, model::kL5;
  const std::vector<double>& p = kernels.params;
  // F - J1 in the yawed hip frame: Rz(yaw) Rx(th2) [Ry(th3) ... with th3 + th4 +
  // th5 = 0 and th6 = -th2 the foot stays Rz(yaw), level.
  const Eigen::Vector3d hip(0.0, model::SideSign(side) * p[kD0] / 2, -p[kL1]);
  const Eigen::Vector3d d = Rz(-target.yaw) * (target.F - hip);
  LegAngles th{};
  th[0] = target.yaw;
  th[1] = std::atan2(d.y(), -d.z());
  th[5] = -th[1];
  // In the rolled plane: from the hip pitch axis (l2 below the roll) to the
  // ankle pitch axis (l5 above F), reached by the thigh l3 and the shin l4.
  const double x = d.x(), z = -std::hypot(d.y(), d.z()) + p[kL2] + p[kL5];
  const double l3 = p[kL3], l4 = p[kL4];
  const double reach = std::hypot(x, z);
  const double c4 = (reach * reach - l3 * l3 - l4 * l4) / (2 * l3 * l4);
  if (reachable) *reachable = c4 >= -1.0 && c4 <= 1.0;
  th[3] = std::acos(std::clamp(c4, -1.0, 1.0));
  const double a = l3 + l4 * std::cos(th[3]), b = l4 * std::sin(th[3]);
  th[2] = std::atan2(-x, -z) - std::atan2(b, a);
  th[4] = -th[2] - th[3];
  return th;
}

LegIkResult SolveLegIk(const BipedModel& kernels, model::Side side, const LegTarget& target,
                       const LegAngles* start) noexcept {
  LegIkResult r;
  const bool guarded = !kernels.paper_layout;
  r.th = start ? *start : guarded ? BentLeg(kernels, side) : ClosedFormLegIk(kernels, side, target, &r.reachable);
  const int max_iterations = guarded ? kMaxIterationsWithoutClosedForm : kMaxIterations;
  const Eigen::Matrix3d want = Rz(target.yaw);
  for (;; ++r.iterations) {
    const LegKinematicsValue v = EvaluateLegKinematics(kernels, side, r.th);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.F - v.F;
    const Eigen::AngleAxisd turn(want * v.foot.transpose());  // from the foot to the target, in R
    e.tail<3>() = turn.angle() * turn.axis();
    r.position_error = e.head<3>().norm();
    r.orientation_error = std::abs(turn.angle());
    r.converged = r.position_error < kTolerance && r.orientation_error < kTolerance;
    if (r.converged || r.iterations == max_iterations || !r.reachable) {
      r.jacobian = v.jacobian;
      break;
    }
    Eigen::Matrix<double, 6, 1> step = v.jacobian.fullPivLu().solve(e);
    if (guarded && step.norm() > kMaxStepWithoutClosedForm) step *= kMaxStepWithoutClosedForm / step.norm();
    for (int j = 0; j < model::kJointsPerLeg; ++j) r.th[j] += step[j];
  }
  if (guarded) r.reachable = r.converged;
  return r;
}

}  // namespace bipedgen::runtime
