// Adversarial gaits, built from the shipped recording or synthesised, through
// the whole pipeline the app runs (PlanGait, Analyze, OptimizeSway) and
// through the bipedgen command. A gait the method cannot balance must stop at
// planning with an InputError that says why (exit 2, nothing written); one it
// can must give finite, sensible results.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/optimize/sway_optimizer.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>
#include "tests/support/temp_dir.h"
#include "tests/support/command.h"

namespace bipedgen {
namespace {

namespace fs = std::filesystem;
using model::JointRole;
using model::Side;
using runtime::GaitPlan;
using runtime::GaitRecording;
using runtime::JointIndex;
using runtime::PlanOptions;
using runtime::SampleResult;
using runtime::SwayParameters;
using runtime::Workspace;
using runtime::ZmpForm;

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

const model::RobotModel& Robot() {
  static const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  return robot;
}

const GaitRecording& Walk() {
  static const GaitRecording gait = runtime::ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  return gait;
}

// The contact travel of DetectPhases: the spring's h_max - h_min.
double ContactTravel() { return Robot().spring.h_max - Robot().spring.h_min; }

// --- the gaits -----------------------------------------------------------------

// (a1) The left leg stands straight and still while the right one walks: the
// left foot never lifts, and being the lowest it supports throughout.
GaitRecording StandingLeftLeg() {
  GaitRecording g = Walk();
  for (double& v : g.hip_flexion_left) v = 0.0;
  for (double& v : g.knee_angle_left) v = 0.0;
  return g;
}

// (a2) The left leg makes a third of its recorded motion: its foot shuffles,
// never more than the spring's travel above the ground, while the right leg
// walks and the support still passes between the feet.
GaitRecording ShufflingLeftFoot() {
  GaitRecording g = Walk();
  for (double& v : g.hip_flexion_left) v *= 0.3;
  for (double& v : g.knee_angle_left) v *= 0.3;
  return g;
}

// (b) Running, synthesised at 60 Hz: the legs swap between a stance knee of
// 20 deg and a swing knee of 89 deg within a fraction of a sample interval
// (tanh of a sine), hips swinging +-29 deg. The kinematic model sees the
// flight phase as single support on the lower foot; what makes it running
// is that no sample has both feet within the spring's travel.
GaitRecording Running() {
  GaitRecording g;
  constexpr double kRate = 60.0, kPeriod = 0.7;  // [Hz], [s]: a stride of running
  constexpr int kSamples = 211;
  g.source = "running (synthesised)";
  g.format = "opensim";
  g.sample_rate_hz = kRate;
  for (int i = 0; i < kSamples; ++i) {
    const double t = 0.5 + i / kRate;
    // Half a sample off the switching times, so no sample falls on one.
    const double w = std::sin(2.0 * std::numbers::pi * (t + 0.5 / kRate) / kPeriod);
    const double s = std::tanh(8.0 * w), hip = 0.5 * w;
    g.time.push_back(t);
    g.hip_flexion_left.push_back(hip);
    g.hip_flexion_right.push_back(-hip);
    g.knee_angle_left.push_back(-(0.35 + 0.6 * (1.0 + s)));
    g.knee_angle_right.push_back(-(0.35 + 0.6 * (1.0 - s)));
  }
  return g;
}

// (c) One recorded joint held at a value for the whole recording.
GaitRecording Frozen(std::vector<double> GaitRecording::*series, double value) {
  GaitRecording g = Walk();
  for (double& v : g.*series) v = value;
  return g;
}
double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
// (c1) The right knee seized at its first recorded angle (20 deg of flexion).
GaitRecording SeizedRightKnee() { return Frozen(&GaitRecording::knee_angle_right, Walk().knee_angle_right[0]); }
// (c2) The left knee locked straight: a stiff leg that cannot clear the ground.
GaitRecording LockedStraightLeftKnee() { return Frozen(&GaitRecording::knee_angle_left, 0.0); }
// (c3) The left hip held at its mean: the right foot comes down in mid-swing.
GaitRecording FrozenLeftHip() { return Frozen(&GaitRecording::hip_flexion_left, Mean(Walk().hip_flexion_left)); }

// (d) A step on the spot: the recorded knees, and hips flexed by half the knee
// (th3 = -th4 / 2) so that, with thigh and shin of one length (l3 = l4), each
// foot stays under its hip: the legs take turns but the robot goes nowhere.
GaitRecording StepOnTheSpot() {
  GaitRecording g = Walk();
  for (std::size_t i = 0; i < g.time.size(); ++i) {
    g.hip_flexion_left[i] = -0.5 * g.knee_angle_left[i];
    g.hip_flexion_right[i] = -0.5 * g.knee_angle_right[i];
  }
  return g;
}

// (e) The same angles with every time multiplied by 100 (0.6 Hz, 350 s).
constexpr double kStretch = 100.0;
GaitRecording Stretched() {
  GaitRecording g = Walk();
  for (double& t : g.time) t *= kStretch;
  g.sample_rate_hz /= kStretch;
  return g;
}

// --- checks --------------------------------------------------------------------

InputError::Parts PlanExpectingError(const GaitRecording& g, const PlanOptions& options = {}) {
  try {
    (void)runtime::PlanGait(Robot(), g, options);
  } catch (const InputError& e) {
    // Every part a user needs to act on it.
    EXPECT_FALSE(e.parts().where.empty()) << e.what();
    EXPECT_FALSE(e.parts().expected.empty()) << e.what();
    EXPECT_FALSE(e.parts().got.empty()) << e.what();
    EXPECT_FALSE(e.parts().hint.empty()) << e.what();
    return e.parts();
  }
  ADD_FAILURE() << "the gait was planned";
  return {};
}

bool Finite(const runtime::Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Every number a sample reports is finite, and the reported forces balance the
// CG's acceleration (eq. 7).
void ExpectFiniteAndBalanced(const Workspace& ws) {
  int bad = 0;
  for (const SampleResult& r : ws.samples) {
    bool ok = std::isfinite(r.margin) && std::isfinite(r.margin_lateral) && std::isfinite(r.margin_sagittal) &&
              std::isfinite(r.zmp5.x) && std::isfinite(r.zmp5.y) && std::isfinite(r.zmp6.x) &&
              std::isfinite(r.zmp6.y) && Finite(r.cg) && Finite(r.v_cg) && Finite(r.a_cg) && Finite(r.O_R) &&
              Finite(r.O_cg) && Finite(r.O_zmp5);
    for (int j = 0; j < 2; ++j)
      ok = ok && Finite(r.F[j]) && Finite(r.S[j]) && Finite(r.reaction[j]) && Finite(r.contact_point[j]) &&
           std::isfinite(r.spring[j]) && std::isfinite(r.mu[j]);
    for (int j = 0; j < runtime::kJointCount; ++j)
      ok = ok && std::isfinite(r.q[j]) && std::isfinite(r.qd[j]) && std::isfinite(r.qdd[j]);
    if (!ok && ++bad <= 3) ADD_FAILURE() << "a non-finite output at t = " << r.t;
    EXPECT_TRUE(r.in_domain) << "t = " << r.t;
    EXPECT_LT(r.force_residual, 1e-9) << "t = " << r.t;
  }
  EXPECT_EQ(bad, 0);
}

// What bipedgen optimize runs: the max-margin problem (and its comparisons).
optimize::SwayOptimization Optimize(const GaitPlan& plan, optimize::SupportPolygon polygon) {
  optimize::SwayOptimizeOptions o;
  o.problem.polygon = polygon;
  return optimize::OptimizeSway(plan, o);
}

std::string Describe(const optimize::SwaySolution& s) {
  return std::string(optimize::ToString(s.report.status)) + " (" + s.report.raw_message + ") " + s.report.note;
}

// The optimum is a real one: solved, a positive margin, and the analysis of
// its sway finite, balanced and with at least that margin everywhere.
void ExpectBalancedOptimum(const GaitPlan& plan, optimize::SupportPolygon polygon) {
  const optimize::SwayOptimization r = Optimize(plan, polygon);
  ASSERT_EQ(r.optimum.report.status, optimize::SolveStatus::kSolved) << Describe(r.optimum);
  EXPECT_GT(r.optimum.margin, 0.0);
  Workspace ws(plan);
  runtime::Analyze(plan, r.optimum.sway, ZmpForm::kPointMasses, ws);
  ExpectFiniteAndBalanced(ws);
  for (const SampleResult& s : ws.samples) {
    const double m = polygon == optimize::SupportPolygon::kLateral ? s.margin_lateral : s.margin;
    EXPECT_GE(m, r.optimum.margin - 1e-7) << "t = " << s.t;
  }
}

const SwayParameters kHalfStepSway{{0.2}, std::numbers::pi / 2};

// --- (a) a foot that never lifts -----------------------------------------------

TEST(AdversarialGait, StandingLegNeverLiftsAndNeverHandsOver) {
  const InputError::Parts p = PlanExpectingError(StandingLeftLeg());
  EXPECT_EQ(p.what, "the support never changes between the legs");
  EXPECT_EQ(p.got, "the left leg supports on all 211 samples");
}

TEST(AdversarialGait, ShufflingFootIsNamedAsNeverLifting) {
  const InputError::Parts p = PlanExpectingError(ShufflingLeftFoot());
  EXPECT_EQ(p.what, "the left foot never lifts");
  EXPECT_EQ(p.where, "gait phases");
  EXPECT_EQ(p.got, "at most 0.01 m above it on all 211 samples");
}

// --- (b) running ---------------------------------------------------------------

TEST(AdversarialGait, RunningHasNoDoubleSupport) {
  const GaitRecording g = Running();
  // It is running in the method's terms: the support changes at every stride,
  // and never are both F points within the contact travel (heights in R from
  // the kernel the phase detection uses, on the same trajectories).
  runtime::TimeScaleOptions ts;
  ts.speed_limit = Robot().drive_speed_limit;
  const runtime::JointTrajectories traj = runtime::BuildJointTrajectories(runtime::Retarget(g), ts);
  const model::ParameterVector params = model::PaperParameters(Robot());
  int changes = 0, previous = -1;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.time.size(); ++i) {
    double q[runtime::kJointCount], qd[runtime::kJointCount], qdd[runtime::kJointCount];
    double out[kernels::BalanceOut::kCount];
    traj.Evaluate(traj.scale.seconds_per_sample * static_cast<double>(i), q, qd, qdd);
    kernels::BalanceLeft(q, qd, qdd, params.data(), out);
    const double dz = out[kernels::BalanceOut::kF_L_z] - out[kernels::BalanceOut::kF_R_z];
    const int support = dz <= 0.0 ? 0 : 1;
    changes += previous >= 0 && support != previous ? 1 : 0;
    previous = support;
    closest = std::min(closest, std::abs(dz));
  }
  EXPECT_GE(changes, 8);
  EXPECT_GT(closest, ContactTravel());

  const InputError::Parts p = PlanExpectingError(g);
  EXPECT_EQ(p.what, "no double support in the recording");
  EXPECT_EQ(p.expected, "samples where both F points are within 0.01 m of the ground");
}

// --- (c) a frozen joint ----------------------------------------------------------

TEST(AdversarialGait, SeizedKneeWalksWithTheJointStill) {
  const GaitPlan plan = runtime::PlanGait(Robot(), SeizedRightKnee(), {});
  Workspace ws(plan);
  runtime::Analyze(plan, kHalfStepSway, ZmpForm::kPointMasses, ws);
  ExpectFiniteAndBalanced(ws);
  // The smoothing spline of a constant is that constant (to the rounding of
  // its largest lambda, the straight line's): the knee stands still, and the
  // ankle keeps the foot level with the hip alone.
  const int knee = JointIndex(Side::kRight, JointRole::kKnee);
  const int hip = JointIndex(Side::kRight, JointRole::kHipPitch);
  const int ankle = JointIndex(Side::kRight, JointRole::kAnklePitch);
  for (const SampleResult& r : ws.samples) {
    EXPECT_NEAR(r.q[knee], -Walk().knee_angle_right[0], 1e-12) << "t = " << r.t;
    EXPECT_NEAR(r.qd[knee], 0.0, 1e-12) << "t = " << r.t;
    EXPECT_NEAR(r.qdd[knee], 0.0, 1e-12) << "t = " << r.t;
    EXPECT_NEAR(r.q[ankle], -r.q[hip] - r.q[knee], 1e-15) << "t = " << r.t;
  }
  EXPECT_EQ(plan.phases.windows.size(), 5u);
  ExpectBalancedOptimum(plan, optimize::SupportPolygon::kLateral);
}

TEST(AdversarialGait, KneeLockedStraightNeverClearsTheGround) {
  const InputError::Parts p = PlanExpectingError(LockedStraightLeftKnee());
  EXPECT_EQ(p.what, "the left foot never lifts");
}

// The right foot comes down twice under the standing left leg and lifts
// again: brief touches, counted as contacts (both feet carry load) but not
// steps, so the sway keeps to the six real hand-overs.
TEST(AdversarialGait, FrozenHipTouchesDownWithoutAStep) {
  const GaitPlan plan = runtime::PlanGait(Robot(), FrozenLeftHip(), {});
  ASSERT_EQ(plan.phases.windows.size(), 6u);
  for (std::size_t k = 1; k < plan.phases.windows.size(); ++k)
    EXPECT_NE(plan.phases.windows[k].next, plan.phases.windows[k - 1].next);
  ASSERT_EQ(plan.phases.touches.size(), 2u);
  for (const runtime::BriefTouch& b : plan.phases.touches) {
    EXPECT_EQ(b.side, Side::kRight);
    for (int i = b.first; i <= b.last; ++i) {
      EXPECT_TRUE(plan.phases.samples[i].double_support()) << "sample " << i;
      EXPECT_EQ(plan.phases.samples[i].support, Side::kLeft) << "sample " << i;
    }
    EXPECT_EQ(plan.phases.samples[b.first - 1].support, Side::kLeft);
    EXPECT_EQ(plan.phases.samples[b.last + 1].support, Side::kLeft);
  }
  EXPECT_EQ(plan.sway.num_events(), 6);
}

// --- (d) a step on the spot ------------------------------------------------------

TEST(AdversarialGait, StepOnTheSpotBalancesWithoutGoingAnywhere) {
  const GaitPlan plan = runtime::PlanGait(Robot(), StepOnTheSpot(), {});
  ASSERT_GE(plan.phases.windows.size(), 4u);
  for (std::size_t k = 1; k < plan.phases.windows.size(); ++k)
    EXPECT_NE(plan.phases.windows[k].next, plan.phases.windows[k - 1].next);
  Workspace ws(plan);
  runtime::Analyze(plan, kHalfStepSway, ZmpForm::kPointMasses, ws);
  ExpectFiniteAndBalanced(ws);
  // Each foot stays under its hip (up to what the smoothing moves), so R
  // stays where it started; the recorded walk covers 0.49 m.
  for (const SampleResult& r : ws.samples)
    for (int j = 0; j < 2; ++j) EXPECT_LT(std::abs(r.F[j].x), 0.002) << "t = " << r.t;
  EXPECT_LT(std::abs(ws.samples.back().O_R.x - ws.samples.front().O_R.x), 0.01);
  // With the feet under the body the ZMP stays over them along x too: unlike
  // the walk, even the full 2-D polygon can be kept.
  ExpectBalancedOptimum(plan, optimize::SupportPolygon::kLateral);
  ExpectBalancedOptimum(plan, optimize::SupportPolygon::kFull);
}

// --- (e) a 100x time stretch -----------------------------------------------------

TEST(AdversarialGait, HundredfoldStretchHasTheSamePhasesAndIsQuasiStatic) {
  const GaitPlan walk = runtime::PlanGait(Robot(), Walk(), {});
  const GaitPlan slow = runtime::PlanGait(Robot(), Stretched(), {});
  // Phases depend on the angles only.
  ASSERT_EQ(slow.phases.samples.size(), walk.phases.samples.size());
  for (std::size_t i = 0; i < walk.phases.samples.size(); ++i) {
    EXPECT_EQ(slow.phases.samples[i].support, walk.phases.samples[i].support) << i;
    EXPECT_EQ(slow.phases.samples[i].double_support(), walk.phases.samples[i].double_support()) << i;
  }
  ASSERT_EQ(slow.phases.windows.size(), walk.phases.windows.size());
  for (std::size_t k = 0; k < walk.phases.windows.size(); ++k) {
    EXPECT_EQ(slow.phases.windows[k].first, walk.phases.windows[k].first);
    EXPECT_EQ(slow.phases.windows[k].last, walk.phases.windows[k].last);
  }
  // The drives only slow down: the stretched recording is already 49 times
  // slower than they allow, so it is played as recorded.
  EXPECT_EQ(slow.joints.scale.factor, 1.0);
  EXPECT_NEAR(slow.joints.scale.peak_speed, walk.joints.scale.peak_speed * walk.joints.scale.factor / kStretch,
              1e-6 * slow.joints.scale.peak_speed);
  Workspace ws(slow);
  runtime::Analyze(slow, kHalfStepSway, ZmpForm::kPointMasses, ws);
  ExpectFiniteAndBalanced(ws);
  // Quasi-static: accelerations 1/10^4 of the recording's put the ZMP on the
  // CG's ground projection to a few hundredths of a millimetre.
  for (const SampleResult& r : ws.samples) EXPECT_LT(std::hypot(r.zmp5.x - r.cg.x, r.zmp5.y - r.cg.y), 1e-4);
  ExpectBalancedOptimum(slow, optimize::SupportPolygon::kLateral);
}

TEST(AdversarialGait, HundredfoldStretchAtAFixedTimePerSampleIsTheSameWalk) {
  PlanOptions fixed;
  fixed.time_scale.mode = runtime::TimeScaleMode::kFixedPerSample;
  fixed.time_scale.seconds_per_sample = 0.08;
  const GaitPlan walk = runtime::PlanGait(Robot(), Walk(), fixed);
  const GaitPlan slow = runtime::PlanGait(Robot(), Stretched(), fixed);
  EXPECT_NEAR(slow.joints.scale.factor * kStretch, walk.joints.scale.factor, 1e-12 * walk.joints.scale.factor);
  ASSERT_EQ(slow.t.size(), walk.t.size());
  Workspace a(walk), b(slow);
  runtime::Analyze(walk, kHalfStepSway, ZmpForm::kPointMasses, a);
  runtime::Analyze(slow, kHalfStepSway, ZmpForm::kPointMasses, b);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const SampleResult &x = a.samples[i], &y = b.samples[i];
    EXPECT_NEAR(x.t, y.t, 1e-12 * x.t);
    for (const auto& [u, v] : {std::pair{x.zmp5.x, y.zmp5.x}, std::pair{x.zmp5.y, y.zmp5.y},
                              std::pair{x.margin, y.margin}, std::pair{x.O_R.x, y.O_R.x}})
      worst = std::max(worst, std::abs(u - v));
    EXPECT_NEAR(x.reaction[0].z, y.reaction[0].z, 1e-9) << "t = " << x.t;
  }
  EXPECT_LT(worst, 1e-12) << "largest difference [m]";
}

// The other way: a fixed time per sample so small or so large that the
// speeds, accelerations or the splines' cubic terms overflow. The phases
// would see NaN heights as "the right foot stands" and blame the gait.
TEST(AdversarialGait, TimeScaleBeyondDoublePrecisionIsNamed) {
  for (const double seconds_per_sample : {1e-300, 1e200}) {
    PlanOptions fixed;
    fixed.time_scale.mode = runtime::TimeScaleMode::kFixedPerSample;
    fixed.time_scale.seconds_per_sample = seconds_per_sample;
    const InputError::Parts p = PlanExpectingError(Walk(), fixed);
    EXPECT_EQ(p.what, "the time scale takes the motion beyond double precision") << seconds_per_sample;
    EXPECT_EQ(p.where.rfind("gait plan, joint ", 0), 0u) << p.where;
  }
}

// --- through the bipedgen command ------------------------------------------------

using CliRun = test_support::CommandResult;
using test_support::Bipedgen;

class AdversarialCli : public test_support::TempDirTest {
 protected:
  AdversarialCli() : TempDirTest("bipedgen_adversarial") {}

  // The recording as an OpenSim file in radians, every digit kept.
  fs::path Write(const GaitRecording& g, const std::string& name) const {
    const fs::path path = dir_ / (name + ".mot");
    std::ofstream os(path);
    os << "Coordinates\nversion=1\ninDegrees=no\nendheader\n"
          "time\thip_flexion_r\tknee_angle_r\thip_flexion_l\tknee_angle_l\n";
    char line[160];
    for (int i = 0; i < g.size(); ++i) {
      std::snprintf(line, sizeof line, "%.17g\t%.17g\t%.17g\t%.17g\t%.17g\n", g.time[i], g.hip_flexion_right[i],
                    g.knee_angle_right[i], g.hip_flexion_left[i], g.knee_angle_left[i]);
      os << line;
    }
    return path;
  }

  // analyze and optimize both refuse the gait with the planning error, and
  // leave no output folder.
  void ExpectRefused(const GaitRecording& g, const std::string& name, const std::string& what) {
    const fs::path gait = Write(g, name);
    for (const char* command : {"analyze", "optimize"}) {
      const fs::path out = dir_ / (name + "_" + command);
      const CliRun r = Bipedgen(std::string(command) + " -q --gait " + gait.string() + " --out " + out.string());
      EXPECT_EQ(r.code, 2) << command << ": " << r.output;
      EXPECT_EQ(r.output.rfind("bipedgen: error: gait phases", 0), 0u) << command << ": " << r.output;
      EXPECT_NE(r.output.find(what), std::string::npos) << command << ": " << r.output;
      EXPECT_FALSE(fs::exists(out)) << command << " left " << out;
    }
  }

  // analyze plans the gait and warns of its brief touches on stderr, unless quiet.
  void ExpectTouchesWarned(const GaitRecording& g, const std::string& name, const std::string& warning) {
    const fs::path gait = Write(g, name);
    const fs::path out = dir_ / (name + "_analyze");
    CliRun r = Bipedgen("analyze --gait " + gait.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("bipedgen: warning: " + warning), std::string::npos) << r.output;
    r = Bipedgen("analyze -q --gait " + gait.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output, "");
  }

  // analyze and optimize both succeed and write their files, no temporaries.
  void ExpectBalanced(const GaitRecording& g, const std::string& name, const std::string& optimize_args = "") {
    const fs::path gait = Write(g, name);
    const fs::path analyzed = dir_ / (name + "_analyze"), optimized = dir_ / (name + "_optimize");
    CliRun r = Bipedgen("analyze -q --amplitude 0.2 --phase 1.5708 --gait " + gait.string() + " --out " +
                        analyzed.string());
    EXPECT_EQ(r.code, 0) << r.output;
    for (const char* f : {"inputs.json", "analysis.csv", "analysis.json"})
      EXPECT_TRUE(fs::is_regular_file(analyzed / f)) << f;
    r = Bipedgen("optimize -q " + optimize_args + " --gait " + gait.string() + " --out " + optimized.string());
    EXPECT_EQ(r.code, 0) << r.output;
    for (const char* f : {"trajectory.csv", "margins.csv", "solver.json", "analysis.csv"})
      EXPECT_TRUE(fs::is_regular_file(optimized / f)) << f;
    for (const fs::path& d : {analyzed, optimized}) {
      if (!fs::is_directory(d)) continue;
      for (const auto& e : fs::directory_iterator(d))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary left behind: " << e.path();
    }
  }
};

TEST_F(AdversarialCli, FootThatNeverLiftsExitsTwo) {
  ExpectRefused(StandingLeftLeg(), "standing", "the support never changes between the legs");
  ExpectRefused(ShufflingLeftFoot(), "shuffling", "the left foot never lifts");
}

TEST_F(AdversarialCli, RunningExitsTwo) { ExpectRefused(Running(), "running", "no double support in the recording"); }

TEST_F(AdversarialCli, FrozenJoints) {
  ExpectBalanced(SeizedRightKnee(), "seized_knee");
  ExpectRefused(LockedStraightLeftKnee(), "straight_knee", "the left foot never lifts");
  ExpectTouchesWarned(FrozenLeftHip(), "frozen_hip", "2 brief touches: right foot ");
}

TEST_F(AdversarialCli, StepOnTheSpotIsBalancedInTheFullPolygon) {
  ExpectBalanced(StepOnTheSpot(), "on_the_spot", "--polygon full");
}

TEST_F(AdversarialCli, HundredfoldStretchIsBalanced) { ExpectBalanced(Stretched(), "stretched"); }

TEST_F(AdversarialCli, TimeScaleBeyondDoublePrecisionExitsTwo) {
  const fs::path out = dir_ / "out";
  const CliRun r = Bipedgen("analyze -q --time-scale fixed --seconds-per-sample 1e-300 --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  // The option's plausible range (0.001 to 60 s, docs/errors.md) stops it
  // before the plan; AdversarialGait.TimeScaleBeyondDoublePrecisionIsNamed
  // keeps the library's own check.
  EXPECT_NE(r.output.find("--seconds-per-sample: expected 0.001 to 60 s, got 1e-300"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace bipedgen
