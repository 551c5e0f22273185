// The leg IK (runtime/leg_ik.h) and the derived LegKinematics kernel it steps
// on: the kernel's F against the Balance kernel's, its Jacobian against central
// differences, and the IK exact on poses made by forward kinematics.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <string>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/leg_ik.h>

namespace bipedgen::runtime {
namespace {

using model::Side;

const BipedModel& Kernels() {
  static const BipedModel p =
      ShippedKernels(model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/trojnacki2011.urdf"));
  return p;
}

// A walking leg's pose with the foot flat: th5 = -th3 - th4, th6 = -th2.
LegAngles FlatFootPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> yaw(-0.3, 0.3), roll(-0.3, 0.3), pitch(-0.8, 0.8), knee(0.05, 1.5);
  LegAngles th{yaw(rng), roll(rng), pitch(rng), knee(rng), 0.0, 0.0};
  th[4] = -th[2] - th[3];
  th[5] = -th[1];
  return th;
}

TEST(LegKinematicsKernel, OutputLayoutIsTheOneTheIkReads) {
  const auto* n = kernels::kLegKinematicsOutputNames;
  EXPECT_STREQ(n[0], "F_L_x");
  EXPECT_STREQ(n[3], "foot_L_00");
  EXPECT_STREQ(n[11], "foot_L_22");
  EXPECT_STREQ(n[12], "dF_L_x_dthL1");
  EXPECT_STREQ(n[15], "axis_thL1_x");
  EXPECT_STREQ(n[12 + 6 * 5 + 5], "axis_thL6_z");
  EXPECT_STREQ(n[48], "F_R_x");
  EXPECT_STREQ(n[48 + 12 + 6 * 3 + 1], "dF_R_y_dthR4");
  EXPECT_EQ(kernels::LegKinematicsDims::kOut, 96);
}

TEST(LegKinematicsKernel, FIsTheBalanceKernelsF) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 50; ++n) {
    double q[12], zero[12] = {}, out[kernels::BalanceOut::kCount];
    for (double& x : q) x = u(rng);
    kernels::BalanceLeft(q, zero, zero, Kernels().params.data(), out);
    for (const Side s : {Side::kLeft, Side::kRight}) {
      LegAngles th;
      std::copy(q + 6 * static_cast<int>(s), q + 6 * static_cast<int>(s) + 6, th.begin());
      const Eigen::Vector3d F = EvaluateLegKinematics(Kernels(), s, th).F;
      const int at = s == Side::kLeft ? kernels::BalanceOut::kF_L_x : kernels::BalanceOut::kF_R_x;
      EXPECT_NEAR(F.x(), out[at], 1e-15);
      EXPECT_NEAR(F.y(), out[at + 1], 1e-15);
      EXPECT_NEAR(F.z(), out[at + 2], 1e-15);
    }
  }
}

TEST(LegKinematicsKernel, JacobianEqualsCentralDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-6;
  double worst_linear = 0, worst_angular = 0;
  for (int n = 0; n < 50; ++n)
    for (const Side s : {Side::kLeft, Side::kRight}) {
      LegAngles th;
      for (double& x : th) x = u(rng);
      const LegKinematicsValue v = EvaluateLegKinematics(Kernels(), s, th);
      for (int j = 0; j < 6; ++j) {
        LegAngles a = th, b = th;
        a[j] += h, b[j] -= h;
        const LegKinematicsValue va = EvaluateLegKinematics(Kernels(), s, a), vb = EvaluateLegKinematics(Kernels(), s, b);
        const Eigen::Vector3d dF = (va.F - vb.F) / (2 * h);
        const Eigen::AngleAxisd turn(va.foot * vb.foot.transpose());  // the foot's rotation over 2h, in R
        const Eigen::Vector3d w = turn.angle() * turn.axis() / (2 * h);
        worst_linear = std::max(worst_linear, (dF - v.jacobian.col(j).head<3>()).cwiseAbs().maxCoeff());
        worst_angular = std::max(worst_angular, (w - v.jacobian.col(j).tail<3>()).cwiseAbs().maxCoeff());
      }
    }
  EXPECT_LT(worst_linear, 1e-9);
  EXPECT_LT(worst_angular, 1e-8);
}

TEST(LegIk, ExactOnFlatFootPosesOfBothLegs) {
  std::mt19937 rng(3);
  double worst_closed = 0, worst = 0, worst_angle = 0;
  for (int n = 0; n < 500; ++n)
    for (const Side s : {Side::kLeft, Side::kRight}) {
      const LegAngles want = FlatFootPose(rng);
      const LegTarget target{EvaluateLegKinematics(Kernels(), s, want).F, want[0]};
      bool reachable = false;
      const LegAngles closed = ClosedFormLegIk(Kernels(), s, target, &reachable);
      EXPECT_TRUE(reachable);
      worst_closed = std::max(worst_closed, (EvaluateLegKinematics(Kernels(), s, closed).F - target.F).norm());
      const LegIkResult r = SolveLegIk(Kernels(), s, target);
      ASSERT_TRUE(r.converged) << n;
      worst = std::max(worst, r.position_error);
      for (int j = 0; j < 6; ++j) worst_angle = std::max(worst_angle, std::abs(r.th[j] - want[j]));
      // The foot is level and turned by the yaw.
      const Eigen::Matrix3d foot = EvaluateLegKinematics(Kernels(), s, r.th).foot;
      EXPECT_LT((foot - Eigen::AngleAxisd(want[0], Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-12);
    }
  EXPECT_LT(worst_closed, 1e-12);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_angle, 1e-9);  // the pose that made the target, knee forward
}

TEST(LegIk, NewtonConvergesFromAFarStart) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> off(-0.2, 0.2);
  for (int n = 0; n < 100; ++n) {
    const LegAngles want = FlatFootPose(rng);
    const LegTarget target{EvaluateLegKinematics(Kernels(), Side::kRight, want).F, want[0]};
    LegAngles start = want;
    for (double& x : start) x += off(rng);
    const LegIkResult r = SolveLegIk(Kernels(), Side::kRight, target, &start);
    EXPECT_TRUE(r.converged) << n << ": " << r.position_error << " m after " << r.iterations;
    EXPECT_LE(r.iterations, 12);
  }
}

TEST(LegIk, ATargetBeyondTheLegsReachIsFlagged) {
  const LegIkResult r = SolveLegIk(Kernels(), Side::kLeft, {Eigen::Vector3d(0.0, 0.031, -0.6), 0.0});
  EXPECT_FALSE(r.reachable);
  EXPECT_FALSE(r.converged);
  for (const double x : r.th) EXPECT_TRUE(std::isfinite(x));
  EXPECT_NEAR(r.th[3], 0.0, 1e-12);  // stretched
}

}  // namespace
}  // namespace bipedgen::runtime
