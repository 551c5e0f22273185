// The walk on a flat floor (runtime/flat_floor.h): every contact a still,
// level footprint on z = 0; the body and the swing feet smooth; the legs'
// joints exact IK of it; over the default recording and a 100-step one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/leg_ik.h>

namespace bipedgen::runtime {
namespace {

using model::Side;

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

const model::RobotModel& Robot() {
  static const model::RobotModel r = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  return r;
}

// One gait cycle of the default recording (between two double supports that
// hand the support to the left leg) played `times` times: a long walk whose
// seams are as smooth as the recording's steps.
GaitRecording Cycles(int times) {
  const GaitRecording g = ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  const GaitPlan plan = PlanGait(Robot(), g, {});
  std::vector<int> to_left;
  for (const DoubleSupportWindow& w : plan.phases.windows)
    if (w.next == Side::kLeft) to_left.push_back(w.first);
  const int a = to_left.at(0), b = to_left.at(1);
  GaitRecording r = g;
  r.time.clear(), r.hip_flexion_left.clear(), r.hip_flexion_right.clear(), r.knee_angle_left.clear(),
      r.knee_angle_right.clear();
  const double dt = 1.0 / g.sample_rate_hz;
  for (int k = 0; k < times; ++k)
    for (int i = a; i < b; ++i) {
      r.time.push_back(static_cast<double>(r.time.size()) * dt);
      r.hip_flexion_left.push_back(g.hip_flexion_left[i]);
      r.hip_flexion_right.push_back(g.hip_flexion_right[i]);
      r.knee_angle_left.push_back(g.knee_angle_left[i]);
      r.knee_angle_right.push_back(g.knee_angle_right[i]);
    }
  return r;
}

GaitPlan Plan(const GaitRecording& g, Floor floor, int oversample = 1) {
  PlanOptions o;
  o.floor = floor;
  o.oversample = oversample;
  return PlanGait(Robot(), g, o);
}

const GaitRecording& Default() {
  static const GaitRecording g = ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  return g;
}

// The default recording without its first `k` samples.
GaitRecording From(int k) {
  GaitRecording r = Default();
  for (std::vector<double>* v : {&r.time, &r.hip_flexion_left, &r.hip_flexion_right, &r.knee_angle_left,
                                 &r.knee_angle_right})
    v->erase(v->begin(), v->begin() + k);
  return r;
}

// The standing foot's F point in O.
const Point3& StandingF(const SampleResult& r) { return r.O_F[model::SideIndex(r.support)]; }

Workspace Analysed(const GaitPlan& plan) {
  Workspace ws(plan);
  Analyze(plan, {{0.0}, 0.0}, ZmpForm::kPointMasses, ws);
  return ws;
}

bool InContact(const SampleResult& r, int j) { return r.contact[j]; }

// At the samples: a foot in contact is on its footprint, its sole on the
// floor (F within the spring's travel above h6), and F exactly h6 above z = 0
// (the spring at its stop) while it is the standing foot; a foot in the air
// is above the floor with its spring at rest.
TEST(FlatFloor, EveryContactIsAStillFootprintOnTheFloor) {
  const GaitPlan plan = Plan(Default(), Floor::kFlat);
  const Workspace ws = Analysed(plan);
  const double h6 = plan.biped.sole_depth[0], travel = Robot().spring.h_max - Robot().spring.h_min;
  int settling = 0;
  ASSERT_GE(plan.footprints.size(), 6u);
  int checked = 0;
  for (std::size_t i = 0; i < ws.samples.size(); ++i) {
    const SampleResult& r = ws.samples[i];
    for (int j = 0; j < 2; ++j) {
      if (!InContact(r, j)) {
        EXPECT_GT(r.O_F[j].z, h6 + travel - 1e-9) << "sample " << i;
        continue;
      }
      const Footprint* f = nullptr;
      for (const Footprint& p : plan.footprints)
        if (static_cast<int>(p.side) == j && static_cast<int>(i) >= p.first && static_cast<int>(i) <= p.last) f = &p;
      ASSERT_NE(f, nullptr) << "sample " << i << " foot " << j;
      if (model::SideIndex(r.support) == j) {
        EXPECT_NEAR(r.O_F[j].z, h6, 1e-9) << "sample " << i;
      }
      EXPECT_GE(r.O_F[j].z, h6 - 1e-9) << "sample " << i;
      EXPECT_LE(r.O_F[j].z, h6 + travel + 1e-9) << "sample " << i;
      if (r.O_F[j].z > h6 + 1e-6) ++settling;
      EXPECT_NEAR(r.O_F[j].x, f->xy.x(), 1e-9) << "sample " << i;
      EXPECT_NEAR(r.O_F[j].y, f->xy.y(), 1e-9) << "sample " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 250);
  EXPECT_GE(settling, 10);  // the landing and lifting feet pass through the spring's travel
}

// Between the samples the joints are splines: the feet stay level exactly
// (th5 = -th3 - th4, th6 = -th2), and in double support the two feet keep
// their footprints' distance within a fraction of a millimetre (sampled as
// the main job samples: twice per recorded sample).
TEST(FlatFloor, BetweenSamplesTheFeetStayLevelAndNearlyStill) {
  const GaitPlan plan = Plan(Default(), Floor::kFlat, 2);
  const auto feet = [&](double t) {
    double q[12], qd[12], qdd[12];
    plan.joints.Evaluate(t, q, qd, qdd);
    std::array<LegKinematicsValue, 2> v;
    for (const Side s : {Side::kLeft, Side::kRight}) {
      LegAngles a;
      std::copy(q + 6 * static_cast<int>(s), q + 6 * static_cast<int>(s) + 6, a.begin());
      v[static_cast<int>(s)] = EvaluateLegKinematics(plan.biped, s, a);
    }
    return v;
  };
  double worst_tilt = 0, worst_slide = 0;
  int double_support = 0;
  for (std::size_t i = 0; i + 1 < plan.t.size(); ++i) {
    const auto v = feet(0.5 * (plan.t[i] + plan.t[i + 1]));
    for (const auto& leg : v) worst_tilt = std::max(worst_tilt, std::abs(leg.foot(2, 2) - 1.0));
    const PhaseSample &a = plan.phases.samples[i], &b = plan.phases.samples[i + 1];
    if (!(a.double_support() && b.double_support())) continue;
    const Footprint *l = nullptr, *r = nullptr;
    for (const Footprint& f : plan.footprints)
      if (static_cast<int>(i) >= f.first && static_cast<int>(i) + 1 <= f.last) (f.side == Side::kLeft ? l : r) = &f;
    ASSERT_TRUE(l && r) << i;
    const Eigen::Vector2d apart = (v[1].F - v[0].F).head<2>(), want = r->xy - l->xy;
    worst_slide = std::max(worst_slide, (apart - want).norm());
    ++double_support;
  }
  EXPECT_LT(worst_tilt, 1e-14);
  EXPECT_GT(double_support, 30);
  EXPECT_LT(worst_slide, 5e-4);
  RecordProperty("worst_slide_mm", std::to_string(worst_slide * 1e3));
}

// A balance moves the body while the feet keep their footprints: the body's
// place in O moves by the offset, every foot in contact stays where it was.
TEST(FlatFloor, ABodyOffsetMovesTheBodyAndNotTheFeet) {
  const GaitPlan rec = Plan(Default(), Floor::kRecorded);
  const auto on_floor = [&](const BodyOffset& offset) {
    GaitPlan p = rec;
    FlatFloorWalk w = PutOnFlatFloor(rec.joints, rec.phases, rec.t, rec.biped, offset);
    p.joints = std::move(w.joints);
    p.footprints = std::move(w.footprints);
    return std::make_pair(p, Analysed(p));
  };
  const auto [plain, a] = on_floor(nullptr);
  const auto [moved, b] = on_floor([](double t) { return Eigen::Vector3d(0.01 * std::sin(2 * t), 0.004, 0.0); });
  // Analyze's O starts at the first standing foot: compare in that foot's frame.
  const SampleResult &a0 = a.samples[0], &b0 = b.samples[0];
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const SampleResult &ra = a.samples[i], &rb = b.samples[i];
    const double t = ra.t;
    EXPECT_NEAR((rb.O_R.x - StandingF(rb).x) - (ra.O_R.x - StandingF(ra).x), 0.01 * std::sin(2 * t), 1e-9)
        << i;
    EXPECT_NEAR((rb.O_R.y - StandingF(rb).y) - (ra.O_R.y - StandingF(ra).y), 0.004, 1e-9) << i;
    for (int j = 0; j < 2; ++j)
      if (InContact(ra, j)) {
        EXPECT_NEAR(rb.O_F[j].x - StandingF(b0).x, ra.O_F[j].x - StandingF(a0).x, 1e-9) << i;
        EXPECT_NEAR(rb.O_F[j].y - StandingF(b0).y, ra.O_F[j].y - StandingF(a0).y, 1e-9) << i;
        EXPECT_NEAR(rb.O_F[j].z, ra.O_F[j].z, 1e-9) << i;
      }
  }
}

// RealizeFlatFloor's d q / d offset (from the legs' Jacobian kernel) against
// central differences of the IK itself, the body moved at one sample only.
TEST(FlatFloor, TheJointsOffsetJacobianMatchesCentralDifferences) {
  const GaitPlan plan = Plan(Default(), Floor::kFlat);
  const std::size_t n = plan.t.size();
  std::vector<JointOffsetJacobian> J;
  RealizeFlatFloor(plan.flat, plan.biped, {}, plan.body_lowering, &J);
  ASSERT_EQ(J.size(), n);
  const auto joints_at = [&](std::size_t i, const Eigen::Vector3d& d) {
    std::vector<Eigen::Vector3d> offset(n, Eigen::Vector3d::Zero());
    offset[i] = d;
    const FlatFloorWalk w = RealizeFlatFloor(plan.flat, plan.biped, offset, plan.body_lowering);
    double q[kJointCount], qd[kJointCount], qdd[kJointCount];
    w.joints.Evaluate(plan.t[i], q, qd, qdd);
    return Eigen::Matrix<double, kJointCount, 1>(q);
  };
  double worst = 0.0;
  for (std::size_t i = 0; i < n; i += 17)
    for (int c = 0; c < 3; ++c) {
      const double h = 1e-6;
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(c) * h;
      const Eigen::Matrix<double, kJointCount, 1> fd = (joints_at(i, e) - joints_at(i, -e)) / (2 * h);
      for (int j = 0; j < kJointCount; ++j) {
        const double scale = std::max(1.0, std::abs(fd[j]));
        EXPECT_NEAR(J[i](j, c), fd[j], 1e-6 * scale) << "sample " << i << " joint " << j << " direction " << c;
        worst = std::max(worst, std::abs(J[i](j, c) - fd[j]) / scale);
      }
    }
  RecordProperty("worst_relative_difference", std::to_string(worst));
}

// A recording may start or end anywhere in a step. Cut just before a landing,
// it starts with that foot in the air, off its footprint: the swing's blend
// runs from beyond the recording's start instead of jumping the foot onto the
// footprint within a sample (the default recording cut at sample 70: the
// drive limit slowed the walk x11.9, against x3.72 for the whole recording).
// Cut just before a lift-off, the rear foot's spring is released as in the
// whole walk, partly before the recording's start, instead of within the cut
// window's first samples (cut at 43: x14.1). Every odd cut of the first 90
// samples, against the whole recording.
TEST(FlatFloor, ARecordingCutAnywhereInAStepIsNotSlowedByTheCut) {
  PlanOptions o;
  o.floor = Floor::kFlat;
  o.oversample = 2;
  const double whole = PlanGait(Robot(), Default(), o).joints.scale.factor;
  for (int k = 1; k < 90; k += 2) {
    const double factor = PlanGait(Robot(), From(k), o).joints.scale.factor;
    EXPECT_LT(factor, 1.15 * whole) << "cut at sample " << k;
    RecordProperty("cut_" + std::to_string(k) + "_slow_down", std::to_string(factor));
  }
}

// The recorded world frame steps the floor down at each change of support
// and drifts over a long recording; the flat floor stays at z = 0.
TEST(FlatFloor, StaysFlatOverAHundredStepRecording) {
  const GaitRecording g = Cycles(51);
  const auto standing_heights = [](const GaitPlan& plan) {
    const Workspace ws = Analysed(plan);
    double lo = 1e300, hi = -1e300;
    int changes = 0;
    for (std::size_t i = 0; i < ws.samples.size(); ++i) {
      const SampleResult& r = ws.samples[i];
      lo = std::min(lo, StandingF(r).z), hi = std::max(hi, StandingF(r).z);
      if (i > 0 && r.support != ws.samples[i - 1].support) ++changes;
    }
    return std::array<double, 3>{lo, hi, static_cast<double>(changes)};
  };
  const auto flat = standing_heights(Plan(g, Floor::kFlat));
  EXPECT_GE(flat[2], 100);
  const double h6 = model::PaperParameters(Robot())[model::kH6];
  EXPECT_NEAR(flat[0], h6, 1e-9);
  EXPECT_NEAR(flat[1], h6, 1e-9);
  // The same check fails on the recording's own world frame.
  const auto recorded = standing_heights(Plan(g, Floor::kRecorded));
  EXPECT_GT(recorded[1] - recorded[0], 0.05);
  RecordProperty("recorded_floor_span_m", std::to_string(recorded[1] - recorded[0]));
  RecordProperty("steps", std::to_string(flat[2]));
}

// Both feet in contact throughout, the left one a step ahead, while the
// standing right leg tilts the body back over its heel: the pinned left foot
// ends beyond its leg's reach, however far the body came down.
TEST(FlatFloor, AFootBeyondItsLegsReachIsABadInput) {
  RecordedJoints rj;
  const int n = 21;
  for (auto& q : rj.q) q.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    rj.time.push_back(0.05 * i);
    rj.q[JointIndex(Side::kLeft, model::JointRole::kHipPitch)][i] = -0.5;
    rj.q[JointIndex(Side::kLeft, model::JointRole::kKnee)][i] = 0.5;
    const double lean = 0.8 * i / (n - 1);
    rj.q[JointIndex(Side::kRight, model::JointRole::kHipPitch)][i] = -lean;
    rj.q[JointIndex(Side::kRight, model::JointRole::kAnklePitch)][i] = lean;
  }
  TimeScaleOptions ts;
  ts.mode = TimeScaleMode::kFixedPerSample;
  ts.seconds_per_sample = 0.05;
  ts.smoothing_rms = 0.0;
  const JointTrajectories joints = BuildJointTrajectories(rj, ts);
  Phases phases;
  phases.samples.assign(n, PhaseSample{Side::kRight, true, true});
  const BipedModel kernels = ShippedKernels(Robot());
  try {
    PutOnFlatFloor(joints, phases, rj.time, kernels);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parts().what, "a foot on the flat floor is beyond its leg's reach");
    EXPECT_NE(e.parts().got.find("the body lowered by"), std::string::npos) << e.what();
  }
}

// The flat floor for a layout without the closed-form IK (another robot's
// kernels): Newton from a bent leg for the lowering, from the recorded pose
// for the walk. On the paper's robot, told its kernels have no closed form,
// it finds the closed form's walk: the same lowering, the same joints at the
// samples, every foot on its target. (On a fixed time scale: the drive limit's
// would differ in its last bits, the ankles' splines being fitted, not the
// closed form's combinations.)
TEST(FlatFloor, NewtonWithoutTheClosedFormFindsTheClosedFormsWalk) {
  PlanOptions o;
  o.floor = Floor::kFlat;
  o.time_scale.mode = TimeScaleMode::kFixedPerSample;
  const GaitPlan closed = PlanGait(Robot(), Default(), o);
  BipedModel general = ShippedKernels(Robot());
  general.paper_layout = false;
  const GaitPlan newton = PlanGait(Robot(), Default(), o, general);
  EXPECT_NEAR(newton.body_lowering, closed.body_lowering, 1e-12);
  ASSERT_EQ(newton.t.size(), closed.t.size());
  double worst = 0.0;
  for (const double t : closed.t) {
    double qa[kJointCount], qb[kJointCount], qd[kJointCount], qdd[kJointCount];
    closed.joints.Evaluate(t, qa, qd, qdd);
    newton.joints.Evaluate(t, qb, qd, qdd);
    for (int j = 0; j < kJointCount; ++j) worst = std::max(worst, std::abs(qa[j] - qb[j]));
  }
  EXPECT_LT(worst, 1e-9) << "largest joint difference at the samples [rad]";
  const Workspace a = Analysed(closed), b = Analysed(newton);
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(a.samples[i].O_F[j].z, b.samples[i].O_F[j].z, 1e-10) << "sample " << i;
      EXPECT_NEAR(a.samples[i].O_F[j].x, b.samples[i].O_F[j].x, 1e-10) << "sample " << i;
    }
}

}  // namespace
}  // namespace bipedgen::runtime
