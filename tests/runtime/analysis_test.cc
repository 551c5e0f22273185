// The runtime pipeline along the default gait: Newton-Euler balance of the
// reported forces (checked with the independent residual kernel), the ZMP as
// the centre of pressure, the world frame, the sway's smoothness and exact
// derivatives, and a per-sample loop that allocates nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/joint_torques.h>
#include <bipedgen/runtime/sensitivity.h>
#include <bipedgen/runtime/torque_sensitivity.h>
#include "tests/support/counting_allocator.h"


namespace bipedgen::runtime {
namespace {

namespace k = bipedgen::kernels;

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

class DefaultGait : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = new model::RobotModel(model::LoadRobot(Source("robots/trojnacki2011.urdf")));
    gait_ = new GaitRecording(ReadGait(Source("data/gait/subject01_walk1_ik.mot")));
    plan_ = new GaitPlan(PlanGait(*robot_, *gait_, PlanOptions{}));
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete gait_;
    delete robot_;
  }
  static model::RobotModel* robot_;
  static GaitRecording* gait_;
  static GaitPlan* plan_;
  const SwayParameters sway_{{0.2}, 1.5707963267948966};  // the half-step sway
};
model::RobotModel* DefaultGait::robot_ = nullptr;
GaitRecording* DefaultGait::gait_ = nullptr;
GaitPlan* DefaultGait::plan_ = nullptr;

TEST_F(DefaultGait, ReportedForcesSatisfyNewtonEuler) {
  Workspace ws(*plan_);
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  int double_support = 0;
  for (const SampleResult& r : ws.samples) {
    double reactions[6], contacts[6], out[6];
    for (int j = 0; j < 2; ++j) {
      reactions[3 * j] = r.reaction[j].x, reactions[3 * j + 1] = r.reaction[j].y, reactions[3 * j + 2] = r.reaction[j].z;
      contacts[3 * j] = r.contact_point[j].x, contacts[3 * j + 1] = r.contact_point[j].y;
      contacts[3 * j + 2] = r.contact_point[j].z;
    }
    const auto newton_euler = r.support == model::Side::kLeft ? k::NewtonEulerLeft : k::NewtonEulerRight;
    newton_euler(r.q.data(), r.qd.data(), r.qdd.data(), plan_->biped.params.data(), reactions, contacts, out);
    EXPECT_LT(std::abs(out[0]) + std::abs(out[1]) + std::abs(out[2]), 1e-9) << "t = " << r.t;
    if (r.double_support && r.contact_point_valid[0] && r.contact_point_valid[1]) {
      ++double_support;
      EXPECT_LT(std::abs(out[3]), 1e-9) << "(9x) at t = " << r.t;  // the moment (20b) was derived from
    }
  }
  EXPECT_GT(double_support, 10);
}

// Analyze evaluates the Balance kernels in blocks (the batch kernels); every
// sample must read exactly what the per-sample step gives for its state.
TEST_F(DefaultGait, BlocksGiveThePerSampleStepsBits) {
  Workspace ws(*plan_);
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  const auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const auto same3 = [&](const Point3& a, const Point3& b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); };
  double out[k::BalanceOut::kCount];
  int left = 0, right = 0;
  for (const SampleResult& r : ws.samples) {
    BalanceSample s;
    EvaluateBalance(plan_->biped, r.q.data(), r.qd.data(), r.qdd.data(), r.support, r.double_support, out, s);
    (r.support == model::Side::kLeft ? left : right) += 1;
    bool equal = same3(r.cg, s.cg) && same3(r.v_cg, s.v_cg) && same3(r.a_cg, s.a_cg) && same(r.zmp5.x, s.zmp5.x) &&
                 same(r.zmp5.y, s.zmp5.y) && same(r.zmp6.x, s.zmp6.x) && same(r.zmp6.y, s.zmp6.y) &&
                 same(r.Oz_R, s.Oz_R) && r.in_domain == s.in_domain;
    for (int j = 0; j < 2; ++j)
      equal = equal && same3(r.F[j], s.F[j]) && same3(r.S[j], s.S[j]) && same3(r.reaction[j], s.reaction[j]) &&
              same3(r.contact_point[j], s.contact_point[j]) && same(r.reaction_moment_x[j], s.reaction_moment_x[j]) &&
              same(r.reaction_moment_y[j], s.reaction_moment_y[j]) && same(r.mu[j], s.mu[j]) &&
              r.contact_point_valid[j] == s.contact_point_valid[j];
    ASSERT_TRUE(equal) << "t = " << r.t << ", support " << model::SideIndex(r.support);
    // The skeleton, from SkeletonBatch over consecutive samples, against the
    // per-sample Skeleton kernel.
    double skeleton[k::SkeletonOut::kCount];
    k::Skeleton(r.q.data(), plan_->biped.params.data(), skeleton);
    for (int j = 0; j < 2; ++j)
      for (int p = 0; p < 7; ++p) {
        const int e = 3 * (7 * j + p);
        ASSERT_TRUE(same3(r.skeleton[j][p], Point3{skeleton[e], skeleton[e + 1], skeleton[e + 2]}))
            << "t = " << r.t << ", leg " << j << ", point " << p;
      }
  }
  EXPECT_GT(left, 4);  // blocks of both legs, wider than the kernels' 4 lanes
  EXPECT_GT(right, 4);
}

// ComputeTorqueMargin runs the JointTorques kernels' batch form on blocks of
// each leg's samples; on a plan whose legs each stand for more than a block,
// its margin, joint, time, torque and peaks are the per-sample kernels' over
// the samples in time order, bit for bit, with uneven efforts so that the
// joint is not simply the one of the largest torque.
TEST_F(DefaultGait, TorqueMarginIsThePerSampleKernels) {
  PlanOptions o;
  o.oversample = 3;
  GaitPlan plan = PlanGait(*robot_, *gait_, o);
  for (int j = 0; j < kJointCount; ++j) plan.joint_effort[j] = 0.2 + 0.1 * j;
  Workspace ws(plan);
  Analyze(plan, sway_, ZmpForm::kPointMasses, ws);
  TorqueMargin want;
  want.margin = std::numeric_limits<double>::infinity();
  int left = 0, right = 0;
  for (const SampleResult& r : ws.samples) {
    double reactions[6], contacts[6], tau[kJointCount];
    for (int j = 0; j < 2; ++j) {
      reactions[3 * j] = r.reaction[j].x, reactions[3 * j + 1] = r.reaction[j].y, reactions[3 * j + 2] = r.reaction[j].z;
      contacts[3 * j] = r.contact_point[j].x, contacts[3 * j + 1] = r.contact_point[j].y;
      contacts[3 * j + 2] = r.contact_point[j].z;
    }
    const auto torques = r.support == model::Side::kLeft ? k::JointTorquesLeft : k::JointTorquesRight;
    torques(r.q.data(), r.qd.data(), r.qdd.data(), plan.biped.params.data(), reactions, contacts, tau);
    (r.support == model::Side::kLeft ? left : right) += 1;
    for (int j = 0; j < kJointCount; ++j) {
      want.peak[j] = std::max(want.peak[j], std::abs(tau[j]));
      const double room = plan.joint_effort[j] - std::abs(tau[j]);
      if (room < want.margin) want.margin = room, want.torque = tau[j], want.joint = j, want.t = r.t;
    }
  }
  ASSERT_GT(left, kSampleBlock);
  ASSERT_GT(right, kSampleBlock);
  const TorqueMargin got = ComputeTorqueMargin(plan, ws);
  EXPECT_EQ(got.margin, want.margin);
  EXPECT_EQ(got.torque, want.torque);
  EXPECT_EQ(got.joint, want.joint);
  EXPECT_EQ(got.t, want.t);
  for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(got.peak[j], want.peak[j]) << "joint " << j;
}

// The planned torques' margin to the drives' efforts: the URDF's 1.5 N m
// leaves room; the same walk with one drive's effort below its peak torque is
// reported beyond it, at that drive; without any effort there is no margin.
TEST_F(DefaultGait, TorqueMarginFindsTheDriveBeyondItsEffort) {
  Workspace ws(*plan_);
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  const TorqueMargin urdf = ComputeTorqueMargin(*plan_, ws);
  ASSERT_GT(urdf.margin, 0.0);
  EXPECT_DOUBLE_EQ(urdf.margin, plan_->joint_effort[urdf.joint] - std::abs(urdf.torque));
  for (int j = 0; j < kJointCount; ++j) EXPECT_GE(plan_->joint_effort[j] - urdf.peak[j], urdf.margin - 1e-15);
  GaitPlan weak = *plan_;
  const int knee = 3;  // thL4
  ASSERT_GT(urdf.peak[knee], 0.1);
  weak.joint_effort[knee] = 0.5 * urdf.peak[knee];
  const TorqueMargin beyond = ComputeTorqueMargin(weak, ws);
  EXPECT_EQ(beyond.joint, knee);
  EXPECT_DOUBLE_EQ(beyond.margin, -0.5 * urdf.peak[knee]);
  weak.joint_effort.fill(0.0);
  EXPECT_TRUE(std::isinf(ComputeTorqueMargin(weak, ws).margin));
}

// The TorqueSensitivity kernels fold the force distribution into the torques:
// at every sample, single and double support, their torques are the
// JointTorques kernels' on Analyze's reactions and contact points, and their
// derivative along a direction of the state is the central difference of
// their own torques.
TEST_F(DefaultGait, TorqueSensitivityIsJointTorquesOnTheDistributionWithItsDerivative) {
  Workspace ws(*plan_);
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  TorqueSensitivity ts(plan_->biped);
  std::vector<int> at;
  for (const SampleResult& r : ws.samples) {
    TorqueSensitivity::State state;
    std::copy(r.q.begin(), r.q.end(), state.begin());
    std::copy(r.qd.begin(), r.qd.end(), state.begin() + kJointCount);
    std::copy(r.qdd.begin(), r.qdd.end(), state.begin() + 2 * kJointCount);
    at.push_back(ts.Add(state, r.support, r.double_support, nullptr));
  }
  ts.Evaluate();
  int double_support = 0, single_support = 0;
  for (std::size_t i = 0; i < ws.samples.size(); ++i) {
    const SampleResult& r = ws.samples[i];
    double reactions[6], contacts[6], tau[kJointCount];
    for (int j = 0; j < 2; ++j)
      for (int c = 0; c < 3; ++c) {
        reactions[3 * j + c] = c == 0 ? r.reaction[j].x : c == 1 ? r.reaction[j].y : r.reaction[j].z;
        contacts[3 * j + c] = c == 0 ? r.contact_point[j].x : c == 1 ? r.contact_point[j].y : r.contact_point[j].z;
      }
    const auto torques = r.support == model::Side::kLeft ? k::JointTorquesLeft : k::JointTorquesRight;
    torques(r.q.data(), r.qd.data(), r.qdd.data(), plan_->biped.params.data(), reactions, contacts, tau);
    (r.double_support ? double_support : single_support) += 1;
    for (int j = 0; j < kJointCount; ++j)
      ASSERT_NEAR(ts.Torque(at[i], j), tau[j], 1e-12 * (1.0 + std::abs(tau[j]))) << "t = " << r.t << ", joint " << j;
  }
  EXPECT_GT(double_support, 20);
  EXPECT_GT(single_support, 20);

  // Central differences along random directions, at single- and double-support samples.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked_ds = 0, checked_ss = 0;
  for (std::size_t i = 0; i < ws.samples.size(); i += 7) {
    const SampleResult& r = ws.samples[i];
    TorqueSensitivity::State state, direction, plus, minus;
    std::copy(r.q.begin(), r.q.end(), state.begin());
    std::copy(r.qd.begin(), r.qd.end(), state.begin() + kJointCount);
    std::copy(r.qdd.begin(), r.qdd.end(), state.begin() + 2 * kJointCount);
    for (double& d : direction) d = u(rng);
    const double h = 1e-6;
    for (int e = 0; e < TorqueSensitivity::kStateSize; ++e)
      plus[e] = state[e] + h * direction[e], minus[e] = state[e] - h * direction[e];
    ts.Clear();
    const int a = ts.Add(state, r.support, r.double_support, &direction);
    const int p = ts.Add(plus, r.support, r.double_support, nullptr);
    const int m = ts.Add(minus, r.support, r.double_support, nullptr);
    ts.Evaluate();
    for (int j = 0; j < kJointCount; ++j) {
      const double fd = (ts.Torque(p, j) - ts.Torque(m, j)) / (2 * h);
      ASSERT_NEAR(ts.Derivative(a, j), fd, 1e-6 * (1.0 + std::abs(fd))) << "t = " << r.t << ", joint " << j;
    }
    (r.double_support ? checked_ds : checked_ss) += 1;
  }
  EXPECT_GT(checked_ds, 3);
  EXPECT_GT(checked_ss, 3);
}

// Eq. (11) and (12): the ZMP of eq. (5) is the centre of pressure of the
// vertical reactions — at the ZMP itself in single support; in double support
// along x with the contact points of (20a), along y at the F points of (16).
TEST_F(DefaultGait, Eq5ZmpIsTheCentreOfPressure) {
  Workspace ws(*plan_);
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  for (const SampleResult& r : ws.samples) {
    if (!r.double_support) {
      EXPECT_EQ(r.contact_point[model::SideIndex(r.support)].x, r.zmp5.x);
      EXPECT_EQ(r.contact_point[model::SideIndex(r.support)].y, r.zmp5.y);
      continue;
    }
    const double Z = r.reaction[0].z + r.reaction[1].z;
    const double cop_x = (r.reaction[0].z * r.F[0].x + r.reaction_moment_x[0] + r.reaction[1].z * r.F[1].x +
                          r.reaction_moment_x[1]) / Z;
    const double cop_y = (r.reaction[0].z * r.F[0].y + r.reaction[1].z * r.F[1].y) / Z;
    EXPECT_NEAR(cop_x, r.zmp5.x, 1e-12) << "t = " << r.t;
    EXPECT_NEAR(cop_y, r.zmp5.y, 1e-12) << "t = " << r.t;
  }
}

TEST_F(DefaultGait, StandingFootKeepsItsPlaceInTheWorld) {
  Workspace ws(*plan_);
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  for (std::size_t i = 1; i < ws.samples.size(); ++i) {
    const SampleResult &a = ws.samples[i - 1], &b = ws.samples[i];
    if (a.support == b.support) {
      EXPECT_NEAR(a.O_F[model::SideIndex(a.support)].x, b.O_F[model::SideIndex(b.support)].x, 1e-12);
      EXPECT_NEAR(a.O_F[model::SideIndex(a.support)].y, b.O_F[model::SideIndex(b.support)].y, 1e-12);
      EXPECT_NEAR(a.O_F[model::SideIndex(a.support)].z, b.O_F[model::SideIndex(b.support)].z, 1e-12);
    }
    // Hand-over (section 4.5): R moves opposite to the foot that stood at the
    // previous sample, so its path has no jump where the support changes.
    const int s = model::SideIndex(a.support);
    EXPECT_NEAR(b.O_R.x - a.O_R.x, -(b.F[s].x - a.F[s].x), 1e-12) << "t = " << b.t;
    EXPECT_NEAR(b.O_R.y - a.O_R.y, -(b.F[s].y - a.F[s].y), 1e-12) << "t = " << b.t;
    EXPECT_NEAR(b.O_R.z - a.O_R.z, -(b.F[s].z - a.F[s].z), 1e-12) << "t = " << b.t;
  }
  // The robot walks forward.
  EXPECT_GT(ws.samples.back().O_R.x - ws.samples.front().O_R.x, 0.3);
}

TEST_F(DefaultGait, PhasesAlternateWithDoubleSupportBetweenSteps) {
  ASSERT_GE(plan_->phases.windows.size(), 3u);
  for (std::size_t k = 1; k < plan_->phases.windows.size(); ++k)
    EXPECT_NE(plan_->phases.windows[k].next, plan_->phases.windows[k - 1].next);
}

TEST_F(DefaultGait, SwayIsC2AcrossStepsOfDifferentLength) {
  SwayParameters per_step{std::vector<double>(plan_->sway.num_events()), 1.0};
  for (std::size_t k = 0; k < per_step.amplitude.size(); ++k) per_step.amplitude[k] = 0.1 + 0.05 * k;
  const double h = 1e-7;
  for (double t : plan_->sway.event_times()) {
    const SwayValue a = plan_->sway.Evaluate(t - h, per_step), b = plan_->sway.Evaluate(t + h, per_step);
    EXPECT_NEAR(a.q, b.q, 1e-5);
    EXPECT_NEAR(a.qd, b.qd, 1e-4);
    EXPECT_NEAR(a.qdd, b.qdd, 1e-3);
  }
}

TEST_F(DefaultGait, SwayDerivativesMatchFiniteDifferences) {
  SwayParameters p{std::vector<double>(plan_->sway.num_events(), 0.15), 0.9};
  for (std::size_t k = 0; k < p.amplitude.size(); ++k) p.amplitude[k] += 0.01 * k;
  const double h = 1e-6;
  for (int param = 0; param <= static_cast<int>(p.amplitude.size()); ++param) {
    for (double t = 0.05; t < plan_->t.back(); t += 0.37) {
      SwayParameters up = p, down = p;
      double& up_v = param < static_cast<int>(p.amplitude.size()) ? up.amplitude[param] : up.phase;
      double& down_v = param < static_cast<int>(p.amplitude.size()) ? down.amplitude[param] : down.phase;
      up_v += h;
      down_v -= h;
      const SwayValue a = plan_->sway.Evaluate(t, up), b = plan_->sway.Evaluate(t, down);
      const SwayValue d = plan_->sway.Derivative(t, p, param);
      EXPECT_NEAR(d.q, (a.q - b.q) / (2 * h), 1e-7);
      EXPECT_NEAR(d.qd, (a.qd - b.qd) / (2 * h), 1e-6);
      EXPECT_NEAR(d.qdd, (a.qdd - b.qdd) / (2 * h), 1e-5);
    }
  }
}

// The optimizer's derivatives come from the sensitivity kernels; central
// differences of the plain analysis must agree.
TEST_F(DefaultGait, ZmpSensitivitiesMatchFiniteDifferences) {
  SwayParameters p{{0.2}, 1.3};
  SensitivityWorkspace sens(*plan_);
  AnalyzeSensitivity(*plan_, p, ZmpForm::kPointMasses, sens);
  const double h = 1e-6;
  for (int param = 0; param < 2; ++param) {
    SwayParameters up = p, down = p;
    (param == 0 ? up.amplitude[0] : up.phase) += h;
    (param == 0 ? down.amplitude[0] : down.phase) -= h;
    Workspace wu(*plan_), wd(*plan_);
    Analyze(*plan_, up, ZmpForm::kPointMasses, wu);
    Analyze(*plan_, down, ZmpForm::kPointMasses, wd);
    for (std::size_t i = 0; i < plan_->t.size(); ++i) {
      const SwaySample& s = sens.samples[i];
      int j = 0;
      while (j < s.n_nonzero && s.param[j] != param) ++j;
      ASSERT_LT(j, s.n_nonzero);
      const double fd_y = (wu.samples[i].zmp5.y - wd.samples[i].zmp5.y) / (2 * h);
      const double fd_sy = (wu.samples[i].S[0].y - wd.samples[i].S[0].y) / (2 * h);
      EXPECT_NEAR(s.d_zmp[j].y, fd_y, 1e-6 * (1 + std::abs(fd_y))) << "t = " << plan_->t[i] << " param " << param;
      EXPECT_NEAR(s.d_sole[j][0].y, fd_sy, 1e-6 * (1 + std::abs(fd_sy)));
    }
  }
}

TEST_F(DefaultGait, PerSampleLoopAllocatesNothing) {
  Workspace ws(*plan_);
  SensitivityWorkspace sens(*plan_);
  const long before = bipedgen::test_support::AllocationCount();
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  AnalyzeSensitivity(*plan_, sway_, ZmpForm::kPointMasses, sens);
  EXPECT_EQ(bipedgen::test_support::AllocationCount() - before, 0);
}

TEST_F(DefaultGait, EveryOutputIsFiniteAndInTheKernelsDomain) {
  Workspace ws(*plan_);
  Analyze(*plan_, sway_, ZmpForm::kPointMasses, ws);
  for (const SampleResult& r : ws.samples) {
    EXPECT_TRUE(r.in_domain) << "t = " << r.t;
    for (double v : {r.zmp5.x, r.zmp5.y, r.zmp6.x, r.zmp6.y, r.margin, r.margin_lateral, r.margin_sagittal,
                     r.reaction[0].z, r.reaction[1].z, r.contact_point[0].x, r.contact_point[1].y, r.mu[0], r.mu[1],
                     r.spring[0], r.spring[1]})
      EXPECT_TRUE(std::isfinite(v)) << "t = " << r.t;
  }
}

TEST(SupportMargin, SignedDistanceOfARectangleAndAHull) {
  const std::array<Point3, 2> soles = {Point3{0.0, 0.031, 0.0}, Point3{0.05, -0.031, 0.0}};
  // Single support, left foot 0.1 x 0.06 around (0, 0.031): the centre is 30 mm from the long edges.
  PolygonMargin m = SupportMargin({0.0, 0.031}, soles, {model::Side::kLeft, false}, {0.1, 0.06});
  EXPECT_NEAR(m.signed_distance, 0.03, 1e-15);
  EXPECT_NEAR(m.lateral, 0.03, 1e-15);
  EXPECT_NEAR(m.sagittal, 0.05, 1e-15);
  // Outside by 10 mm laterally.
  m = SupportMargin({0.0, 0.071}, soles, {model::Side::kLeft, false}, {0.1, 0.06});
  EXPECT_NEAR(m.signed_distance, -0.01, 1e-15);
  EXPECT_NEAR(m.lateral, -0.01, 1e-15);
  // Outside a corner: Euclidean distance.
  m = SupportMargin({0.08, 0.081}, soles, {model::Side::kLeft, false}, {0.1, 0.06});
  EXPECT_NEAR(m.signed_distance, -std::hypot(0.03, 0.02), 1e-15);
  // Double support: the hull of both feet contains the midpoint between them.
  m = SupportMargin({0.025, 0.0}, soles, {model::Side::kLeft, true}, {0.1, 0.06});
  EXPECT_GT(m.signed_distance, 0.0);
  EXPECT_NEAR(m.lateral, 0.061, 1e-15);
}

TEST(PlanGait, RejectsARecordingWhereOneLegNeverLands) {
  const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  GaitRecording g = ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  // The left leg held up in deep flexion: the right one supports throughout.
  for (double& v : g.hip_flexion_left) v = 1.5;
  for (double& v : g.knee_angle_left) v = -2.0;
  try {
    PlanGait(robot, g, PlanOptions{});
    FAIL() << "a recording without a step was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("never changes"), std::string::npos) << e.what();
  }
}

TEST(PlanGait, RejectsAGaitTooShortForAStep) {
  const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  GaitRecording g = ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  const auto cut = [](std::vector<double>& v) { v.resize(40); };
  cut(g.time), cut(g.hip_flexion_left), cut(g.hip_flexion_right), cut(g.knee_angle_left), cut(g.knee_angle_right);
  try {
    PlanGait(robot, g, PlanOptions{});
    FAIL() << "a 0.65 s excerpt was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("double"), std::string::npos) << e.what();
  }
}

// The shipped kernels share one set of lengths and masses between the legs:
// a robot whose legs differ needs its own (the commands load them), and the
// shipped set refuses it, naming the first value that differs.
TEST(ShippedKernels, RefuseLegsThatAreNotMirrorImages) {
  const std::string urdf = Source("robots/trojnacki2011.urdf");
  std::string text;
  {
    std::ifstream in(urdf, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t shin = text.find("<link name=\"R_shin\">");
  ASSERT_NE(shin, std::string::npos);
  const std::size_t mass = text.find("<mass value=\"0.103\"/>", shin);
  ASSERT_NE(mass, std::string::npos);
  text.replace(mass, std::string("<mass value=\"0.103\"/>").size(), "<mass value=\"0.2\"/>");
  std::ifstream roles_in(Source("robots/trojnacki2011.roles.json"), std::ios::binary);
  const std::string roles((std::istreambuf_iterator<char>(roles_in)), {});
  const model::RobotModel robot = model::ParseRobot(text, roles, "asymmetric.urdf", "asymmetric.roles.json");
  try {
    (void)ShippedKernels(robot);
    FAIL() << "the shipped kernels took legs that are not mirror images";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("link 'L_shin' mass: the legs are not mirror images"), std::string::npos) << what;
    EXPECT_NE(what.find("left 0.103, right 0.2"), std::string::npos) << what;
  }
  EXPECT_NO_THROW((void)ShippedKernels(model::LoadRobot(urdf)));
}

// One sole rectangle serves both feet in the support polygon: feet of
// different sizes are refused, not planned with the left one's.
TEST(PlanGait, RefusesFeetWhoseSolesDiffer) {
  std::string text;
  {
    std::ifstream in(Source("robots/trojnacki2011.urdf"), std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string box = "<box size=\"0.1 0.06 0.004\"/>";
  const std::size_t last = text.rfind(box);
  ASSERT_NE(last, std::string::npos);
  text.replace(last, box.size(), "<box size=\"0.12 0.06 0.004\"/>");
  std::ifstream roles_in(Source("robots/trojnacki2011.roles.json"), std::ios::binary);
  const std::string roles((std::istreambuf_iterator<char>(roles_in)), {});
  const model::RobotModel robot = model::ParseRobot(text, roles, "soles.urdf", "soles.roles.json");
  const GaitRecording g = ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  try {
    (void)PlanGait(robot, g, PlanOptions{});
    FAIL() << "feet of two sizes were planned";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the feet's soles differ in size"), std::string::npos) << what;
    EXPECT_NE(what.find("left 0.1 x 0.06 m, right 0.12 x 0.06 m"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace bipedgen::runtime
