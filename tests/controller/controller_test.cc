// The controller API (runtime/controller.h): one Tick per sample agrees with
// Analyze along the default gait, the models from a robot and from the
// kernels' defaults agree, a NaN input is reported rather than trapped, and
// the per-tick path allocates nothing (counting allocator, as
// tests/runtime/analysis_test.cc does for Analyze).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/controller.h>
#include <bipedgen/runtime/gait_io.h>
#include "tests/support/counting_allocator.h"


namespace bipedgen::runtime {
namespace {

namespace k = bipedgen::kernels;

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

void ExpectSame(const Point3& a, const Point3& b, const char* what, double t) {
  EXPECT_EQ(a.x, b.x) << what << " at t = " << t;
  EXPECT_EQ(a.y, b.y) << what << " at t = " << t;
  EXPECT_EQ(a.z, b.z) << what << " at t = " << t;
}

JointState RandomState(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> q(-0.4, 0.4), qd(-2, 2), qdd(-10, 10);
  JointState js;
  for (int i = 0; i < kJointCount; ++i) js.q[i] = q(rng), js.qd[i] = qd(rng), js.qdd[i] = qdd(rng);
  return js;
}

TEST(Controller, TickAgreesWithAnalyzeAlongTheDefaultGait) {
  const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  const GaitPlan plan = PlanGait(robot, ReadGait(Source("data/gait/subject01_walk1_ik.mot")), PlanOptions{});
  const SwayParameters sway{{0.2}, 1.5707963267948966};
  for (const ZmpForm form : {ZmpForm::kPointMasses, ZmpForm::kCgOnly}) {
    Workspace analysis(plan);
    Analyze(plan, sway, form, analysis);
    const ControllerModel model = MakeControllerModel(robot, form);
    ControllerWorkspace ws;
    int double_support = 0;
    for (const SampleResult& s : analysis.samples) {
      JointState js;
      js.q = s.q, js.qd = s.qd, js.qdd = s.qdd;
      const SupportState support = s.support_state();
      const TickResult& r = Tick(model, js, support, ws);
      double_support += s.double_support;
      ASSERT_TRUE(r.finite) << "t = " << s.t;
      EXPECT_EQ(r.in_domain, s.in_domain) << "t = " << s.t;
      for (int j = 0; j < 2; ++j) {
        ExpectSame(r.F[j], s.F[j], "F", s.t);
        ExpectSame(r.S[j], s.S[j], "S", s.t);
        ExpectSame(r.reaction[j], s.reaction[j], "reaction", s.t);
        ExpectSame(r.contact_point[j], s.contact_point[j], "contact point", s.t);
        EXPECT_EQ(r.contact_point_valid[j], s.contact_point_valid[j]) << "t = " << s.t;
        EXPECT_EQ(r.mu[j], s.mu[j]) << "t = " << s.t;
      }
      ExpectSame(r.cg, s.cg, "CG", s.t);
      ExpectSame(r.v_cg, s.v_cg, "v_CG", s.t);
      ExpectSame(r.a_cg, s.a_cg, "a_CG", s.t);
      EXPECT_EQ(r.zmp5.x, s.zmp5.x);
      EXPECT_EQ(r.zmp5.y, s.zmp5.y);
      EXPECT_EQ(r.zmp6.x, s.zmp6.x);
      EXPECT_EQ(r.zmp6.y, s.zmp6.y);
      EXPECT_NEAR(r.ground_z, s.O_zmp5.z - s.O_R.z, 1e-15) << "t = " << s.t;  // the ground seen from R
      EXPECT_EQ(r.margin.signed_distance, s.margin) << "t = " << s.t;
      EXPECT_EQ(r.margin.lateral, s.margin_lateral);
      EXPECT_EQ(r.margin.sagittal, s.margin_sagittal);
    }
    EXPECT_GT(double_support, 0);
  }
}

// The built-in robot text (model::ShippedRobot) reads as the files do: every
// value the controller takes, bit for bit.
TEST(Controller, DefaultModelIsTheShippedRobot) {
  const ControllerModel a = MakeControllerModel(model::LoadRobot(Source("robots/trojnacki2011.urdf")));
  const ControllerModel b = DefaultControllerModel();
  EXPECT_EQ(a.biped.params, b.biped.params);
  EXPECT_EQ(a.biped.sole.length, b.biped.sole.length);
  EXPECT_EQ(a.biped.sole.width, b.biped.sole.width);
  EXPECT_EQ(a.biped.total_mass, b.biped.total_mass);
  EXPECT_EQ(a.biped.sole_depth, b.biped.sole_depth);
  EXPECT_EQ(a.biped.foot_mass, b.biped.foot_mass);
  EXPECT_EQ(a.biped.leg_length, b.biped.leg_length);
  EXPECT_EQ(a.biped.joint_sign, b.biped.joint_sign);
  EXPECT_EQ(a.biped.gravity, b.biped.gravity);
  // docs/model.md's robot.
  EXPECT_NEAR(b.biped.total_mass, 1.515, 1e-12);
  EXPECT_EQ(b.biped.sole.length, 0.100);
  EXPECT_EQ(b.biped.sole.width, 0.060);
}

TEST(Controller, ReactionsBalanceTheCgAcceleration) {
  // (eq. 7): sum R = m (a_CG - g), in single and in double support.
  const ControllerModel model = DefaultControllerModel();
  ControllerWorkspace ws;
  std::mt19937_64 rng(7);
  int checked = 0;
  for (int n = 0; n < 200; ++n) {
    JointState js = RandomState(rng);
    for (const bool dbl : {false, true})
      for (const model::Side side : {model::Side::kLeft, model::Side::kRight}) {
        const TickResult& r = Tick(model, js, {side, dbl}, ws);
        ASSERT_TRUE(r.finite);
        if (!r.in_domain) continue;
        ++checked;
        const double m = model.biped.total_mass, gZ = model.biped.gravity;
        EXPECT_NEAR(r.reaction[0].x + r.reaction[1].x, m * r.a_cg.x, 1e-9);
        EXPECT_NEAR(r.reaction[0].y + r.reaction[1].y, m * r.a_cg.y, 1e-9);
        EXPECT_NEAR(r.reaction[0].z + r.reaction[1].z, m * (r.a_cg.z - gZ), 1e-9);
        if (!dbl) {
          EXPECT_EQ(r.reaction[side == model::Side::kLeft ? 1 : 0].z, 0.0);
        }
      }
  }
  EXPECT_GT(checked, 400);
}

TEST(Controller, NonFiniteInputIsReportedNotThrown) {
  const ControllerModel model = DefaultControllerModel();
  ControllerWorkspace ws;
  JointState js;
  js.q[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Tick(model, js, {model::Side::kLeft, false}, ws).finite);
  js.q[3] = 0.3;
  EXPECT_TRUE(Tick(model, js, {model::Side::kLeft, false}, ws).finite);
}

TEST(Controller, TickAllocatesNothing) {
  const ControllerModel model = DefaultControllerModel();
  ControllerWorkspace ws;
  std::mt19937_64 rng(3);
  std::vector<JointState> states(1000);
  for (JointState& js : states) js = RandomState(rng);
  double sink = 0;
  const long before = bipedgen::test_support::AllocationCount();
  for (int rep = 0; rep < 10; ++rep)
    for (std::size_t i = 0; i < states.size(); ++i) {
      const SupportState support{i % 2 ? model::Side::kRight : model::Side::kLeft, i % 3 == 0};
      sink += Tick(model, states[i], support, ws).margin.signed_distance;
    }
  EXPECT_EQ(bipedgen::test_support::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(Controller, KernelsAllocateNothing) {
  std::mt19937_64 rng(5);
  const JointState js = RandomState(rng);
  double out[64];
  const long before = bipedgen::test_support::AllocationCount();
  for (int rep = 0; rep < 100; ++rep) {
    k::BalanceLeft(js.q.data(), js.qd.data(), js.qdd.data(), k::kDefaultParameters, out);
    k::BalanceRight(js.q.data(), js.qd.data(), js.qdd.data(), k::kDefaultParameters, out);
    k::Skeleton(js.q.data(), k::kDefaultParameters, out);
  }
  EXPECT_EQ(bipedgen::test_support::AllocationCount() - before, 0);
}

}  // namespace
}  // namespace bipedgen::runtime
