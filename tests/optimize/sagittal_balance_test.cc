// The sagittal balance (the body's forward offset, realised by the legs' IK):
// its derivatives against central differences of its own values, its
// sparsity, the lateral problem untouched by it, and its solves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/optimize/sway_optimizer.h>
#include <bipedgen/optimize/sway_problem.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/joint_torques.h>
#include "tests/optimize/default_gait.h"

namespace bipedgen::optimize {
namespace {

using testing::DefaultRecording;
using testing::DefaultRobot;

runtime::GaitPlan PlanFlat(const runtime::GaitRecording& gait, int oversample) {
  runtime::PlanOptions o;
  o.floor = runtime::Floor::kFlat;
  o.offset_room = 0.05;
  o.oversample = oversample;
  return runtime::PlanGait(DefaultRobot(), gait, o);
}

const runtime::GaitPlan& FlatPlan() {
  static const runtime::GaitPlan plan = PlanFlat(DefaultRecording(), 1);
  return plan;
}

// The main job's plan: the default walk sampled twice per recorded sample.
const runtime::GaitPlan& MainJobPlan() {
  static const runtime::GaitPlan plan = PlanFlat(DefaultRecording(), 2);
  return plan;
}

// The default recording with its hip and knee angles scaled: shorter steps.
runtime::GaitRecording Scaled(double factor) {
  runtime::GaitRecording g = DefaultRecording();
  for (auto* v : {&g.hip_flexion_left, &g.hip_flexion_right, &g.knee_angle_left, &g.knee_angle_right})
    for (double& a : *v) a *= factor;
  return g;
}

// The analysis of a solution: its plan moved by its offset.
runtime::Workspace Analysed(const runtime::GaitPlan& base, const SwaySolution& s) {
  runtime::GaitPlan plan = base;
  if (!s.offset.empty()) runtime::SetBodyOffset(plan, s.offset);
  runtime::Workspace ws(plan);
  runtime::Analyze(plan, s.sway, runtime::ZmpForm::kPointMasses, ws);
  return ws;
}

double Smallest2dMargin(const runtime::Workspace& ws) {
  double m = 1e300;
  for (const runtime::SampleResult& r : ws.samples) m = std::min(m, r.margin);
  return m;
}

double LargestOffset(const SwaySolution& s) {
  double b = 0.0;
  for (double c : s.offset.coefficients()) b = std::max(b, std::abs(c));
  return b;
}

SwayProblemOptions TwoD(SwayObjective objective = SwayObjective::kMaxMargin) {
  SwayProblemOptions o;
  o.objective = objective;
  o.polygon = SupportPolygon::kFull;
  o.offset_spacing = 0.3;
  o.start_amplitude = {0.15};
  o.start_phase = 1.3;
  return o;
}

// An offset that is not zero, varying along the walk.
std::vector<double> TestPoint(SwayProblem& p) {
  std::vector<double> x(p.num_variables());
  p.InitialPoint(x);
  for (int k = 0; k < p.num_offsets(); ++k) x[p.offset_index() + k] = 0.012 * std::sin(0.7 * k);
  if (p.margin_index() >= 0) x[p.margin_index()] = 0.003;
  return x;
}

TEST(SagittalBalance, JacobianMatchesCentralDifferences) {
  for (const SwayObjective objective : {SwayObjective::kMaxMargin, SwayObjective::kMinAmplitude}) {
    SwayProblem p(FlatPlan(), TwoD(objective));
    const int n = p.num_variables(), m = p.num_constraints();
    const std::vector<double> x = TestPoint(p);
    std::vector<double> grad(n);
    p.ObjectiveGradient(x, grad);
    const SparsityPattern& s = p.JacobianStructure();
    std::vector<double> jac(s.size());
    p.JacobianValues(x, jac);
    std::vector<double> dense(std::size_t(m) * n, 0.0);
    for (int k = 0; k < s.size(); ++k) dense[std::size_t(s.rows[k]) * n + s.cols[k]] = jac[k];
    std::vector<double> gp(m), gm(m);
    int bad = 0;
    double worst = 0.0;
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6;
      std::vector<double> xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      EXPECT_NEAR(grad[j], (p.Objective(xp) - p.Objective(xm)) / (2 * h), 1e-7) << p.VariableName(j);
      p.Constraints(xp, gp);
      p.Constraints(xm, gm);
      for (int i = 0; i < m; ++i) {
        const double fd = (gp[i] - gm[i]) / (2 * h), exact = dense[std::size_t(i) * n + j];
        worst = std::max(worst, std::abs(exact - fd) / std::max(1.0, std::abs(fd)));
        // Includes the entries outside the structure: they must be zero.
        if (std::abs(exact - fd) > 1e-6 * std::max(1.0, std::abs(fd)) && bad++ < 8)
          ADD_FAILURE() << "row " << i << " (sample " << p.rows()[i].sample << ", kind "
                        << static_cast<int>(p.rows()[i].kind) << ", joint " << p.rows()[i].joint << ") d/d "
                        << p.VariableName(j) << ": exact " << exact << ", central difference " << fd;
      }
    }
    RecordProperty("worst_relative_difference", std::to_string(worst));
  }
}

// A working set asks for its rows' entries only (JacobianValuesOfRows): the
// same numbers as the whole Jacobian's, bit for bit; and SmallestMargin is
// the smallest of SampleMargins, remembered or not.
TEST(SagittalBalance, RowsJacobianAndSmallestMarginAreTheWholeProblems) {
  SwayProblem p(FlatPlan(), TwoD());
  const std::vector<double> x = TestPoint(p);
  const SparsityPattern& s = p.JacobianStructure();
  std::vector<double> all(s.size());
  p.JacobianValues(x, all);
  std::vector<int> rows;
  for (int r = 0; r < p.num_constraints(); r += 3) rows.push_back(r);
  std::vector<double> picked, some(s.size());
  for (int k = 0; k < s.size(); ++k)
    if (s.rows[k] % 3 == 0) picked.push_back(all[k]);
  p.JacobianValuesOfRows(x, rows, some);
  some.resize(picked.size());
  EXPECT_EQ(some, picked);
  std::vector<double> margins(FlatPlan().t.size());
  p.SampleMargins(x, margins);
  const double smallest = *std::min_element(margins.begin(), margins.end());
  EXPECT_EQ(p.SmallestMargin(x), smallest);  // remembered from the analysis at x
  SwayProblem fresh(FlatPlan(), TwoD());
  EXPECT_EQ(fresh.SmallestMargin(x), smallest);  // analysed anew
}

// The default walk needs the sagittal part: the sway alone leaves the ZMP
// outside the feet along x; with the body offset every sample keeps 5 mm,
// hand-overs included, and the analysis of the result agrees with the
// problem's own margin.
TEST(SagittalBalance, TheDefaultWalkNeedsTheOffsetAndGetsFiveMillimetres) {
  const runtime::GaitPlan& plan = MainJobPlan();
  SwayProblemOptions lateral;
  const SwaySolution l = SolveSway(plan, lateral, {});
  ASSERT_EQ(l.report.status, SolveStatus::kSolved) << l.report.note;
  const double without = Smallest2dMargin(Analysed(plan, l));
  EXPECT_LT(without, 0.0);

  SwayProblemOptions o = TwoD();
  const SwaySolution s = SolveSway(plan, o, {});
  ASSERT_EQ(s.report.status, SolveStatus::kSolved) << s.report.note;
  const double with = Smallest2dMargin(Analysed(plan, s));
  EXPECT_GE(with, 0.005);
  EXPECT_NEAR(with, s.margin, 1e-6);
  EXPECT_GT(LargestOffset(s), 0.005);
  RecordProperty("margin_2d_sway_alone_mm", std::to_string(without * 1e3));
  RecordProperty("margin_2d_with_offset_mm", std::to_string(with * 1e3));
}

// SolveSway's choices for the 2-D balance (the KKT systems' Schur complement,
// the margin scaled) against MUMPS on the unscaled problem: the same optimum.
TEST(SagittalBalance, TheSchurComplementAndTheScaledMarginReachMumpssOptimum) {
  const runtime::GaitPlan& plan = MainJobPlan();
  const SwayProblemOptions o = TwoD();
  const SwaySolution s = SolveSway(plan, o, {});
  SolverSettings mumps;
  mumps.ipopt.kkt_solver = KktSolver::kMumps;
  mumps.ipopt.objective_scaling = 1.0;
  const SwaySolution m = SolveSway(plan, o, mumps);
  ASSERT_EQ(s.report.status, SolveStatus::kSolved) << s.report.note;
  ASSERT_EQ(m.report.status, SolveStatus::kSolved) << m.report.note;
  EXPECT_NE(s.report.algorithm.find("Schur complement"), std::string::npos) << s.report.algorithm;
  EXPECT_NE(m.report.algorithm.find("MUMPS"), std::string::npos) << m.report.algorithm;
  EXPECT_NEAR(s.margin, m.margin, 1e-9);
  RecordProperty("iterations_schur_scaled", s.report.iterations);
  RecordProperty("iterations_mumps_unscaled", m.report.iterations);
}

// Short steps keep the CG over the feet: the sway alone keeps the ZMP inside
// the 2-D polygon, and the closest motion with half that margin hardly moves
// the body (the sway does the work).
TEST(SagittalBalance, AWalkTheSwayAloneBalancesKeepsTheOffsetNearZero) {
  const runtime::GaitPlan plan = PlanFlat(Scaled(0.5), 2);
  SwayProblemOptions lateral;
  lateral.polygon = SupportPolygon::kFull;
  const SwaySolution l = SolveSway(plan, lateral, {});
  ASSERT_EQ(l.report.status, SolveStatus::kSolved) << l.report.note;
  const double alone = Smallest2dMargin(Analysed(plan, l));
  ASSERT_GT(alone, 0.0) << "the sway alone must balance this walk";

  SwayProblemOptions o = TwoD(SwayObjective::kMinAmplitude);
  o.required_margin = 0.5 * alone;
  const SwaySolution s = SolveSway(plan, o, {});
  ASSERT_EQ(s.report.status, SolveStatus::kSolved) << s.report.note;
  EXPECT_GE(Smallest2dMargin(Analysed(plan, s)), o.required_margin - 1e-6);
  EXPECT_LT(LargestOffset(s), 1e-3);
  RecordProperty("margin_2d_sway_alone_mm", std::to_string(alone * 1e3));
  RecordProperty("largest_offset_mm", std::to_string(LargestOffset(s) * 1e3));
}

// No motion keeps 35 mm inside a 60 mm wide foot: infeasible, with the best
// margin that can be reached and the samples that limit it.
TEST(SagittalBalance, AMarginWiderThanTheFootIsInfeasible) {
  SwayProblemOptions o = TwoD(SwayObjective::kMinAmplitude);
  o.required_margin = 0.035;
  const SwaySolution s = SolveSway(MainJobPlan(), o, {});
  EXPECT_EQ(s.report.status, SolveStatus::kInfeasible);
  EXPECT_LT(s.margin, 0.030);
  EXPECT_FALSE(s.worst.empty());
  EXPECT_NE(s.report.note.find("below the required 35.00 mm"), std::string::npos) << s.report.note;
  // The feet limit it (no joint at a bound there); said for each worst sample.
  for (const WorstSample& w : s.worst) EXPECT_FALSE(w.limited_by.empty());
  RecordProperty("limited_by", s.worst.front().limited_by);
}

// The planned torques as the analysis reports them (the JointTorques kernels
// on Analyze's force distribution, not the problem's rows).
runtime::TorqueMargin Torques(const runtime::GaitPlan& base, const SwaySolution& s) {
  runtime::GaitPlan plan = base;
  if (!s.offset.empty()) runtime::SetBodyOffset(plan, s.offset);
  return runtime::ComputeTorqueMargin(plan, Analysed(base, s));
}

// With the knees' drives weaker than the default walk's knee torques, the
// torque rows change the motion: every planned torque within its effort
// (as the analysis finds it), 5 mm of 2-D margin kept. Weaker still, no motion
// keeps the robot up on its knees: infeasible, the knees' efforts named.
TEST(SagittalBalance, TheTorqueRowsKeepEveryDriveWithinItsEffort) {
  runtime::GaitPlan plan = FlatPlan();
  SwayProblemOptions o = TwoD(SwayObjective::kMinAmplitude);
  const SwaySolution free = SolveSway(plan, o, {});
  ASSERT_EQ(free.report.status, SolveStatus::kSolved) << free.report.note;
  const runtime::TorqueMargin urdf = Torques(plan, free);
  const int knees[] = {3, 9};  // thL4, thR4
  const double peak = std::max(urdf.peak[knees[0]], urdf.peak[knees[1]]);
  const double effort = 0.95 * peak;
  for (const int k : knees) plan.joint_effort[k] = effort;
  EXPECT_LT(Torques(plan, free).margin, -0.04 * peak) << "the free optimum must be beyond the weaker knees";

  const SwaySolution held = SolveSway(plan, o, {});
  ASSERT_EQ(held.report.status, SolveStatus::kSolved) << held.report.note;
  const runtime::TorqueMargin t = Torques(plan, held);
  EXPECT_GE(t.margin, -1e-6);
  EXPECT_GE(Smallest2dMargin(Analysed(plan, held)), o.required_margin - 1e-6);
  RecordProperty("knee_peak_free_nm", std::to_string(peak));
  RecordProperty("knee_peak_held_nm", std::to_string(std::max(t.peak[knees[0]], t.peak[knees[1]])));

  for (const int k : knees) plan.joint_effort[k] = 0.3 * peak;
  const SwaySolution weak = SolveSway(plan, o, {});
  EXPECT_EQ(weak.report.status, SolveStatus::kInfeasible);
  ASSERT_FALSE(weak.worst.empty());
  bool named = false;
  for (const WorstSample& w : weak.worst) named = named || w.limited_by.find("4 at its effort") != std::string::npos;
  EXPECT_TRUE(named) << weak.worst.front().limited_by;
  RecordProperty("limited_by", weak.worst.front().limited_by);
}

// The problem refuses what it cannot realise.
TEST(SagittalBalance, NeedsTheFlatFloorAndRoomToMove) {
  const auto fails = [](const runtime::GaitPlan& plan, SwayProblemOptions o, const char* what) {
    try {
      SwayProblem p(plan, o);
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails(testing::DefaultPlan(), TwoD(), "needs the flat floor");
  SwayProblemOptions lateral = TwoD();
  lateral.polygon = SupportPolygon::kLateral;
  fails(FlatPlan(), lateral, "the full polygon");
  runtime::PlanOptions no_room;
  no_room.floor = runtime::Floor::kFlat;
  fails(runtime::PlanGait(DefaultRobot(), DefaultRecording(), no_room), TwoD(), "no room to move");
  SwayProblemOptions weight = TwoD();
  weight.offset_weight = std::nan("");
  fails(FlatPlan(), weight, "invalid body offset weight");
  SwayProblemOptions start = TwoD();
  start.start_offset = {0.0, 0.0};
  fails(FlatPlan(), start, "wrong number of start offsets");
}

// An offset belongs to its plan: the flat floor, the same span, finite values.
TEST(SagittalBalance, ABodyOffsetMustFitItsPlan) {
  const auto fails = [](const std::function<void()>& f, const char* what) {
    try {
      f();
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  runtime::GaitPlan recorded = testing::DefaultPlan();
  runtime::GaitPlan flat = FlatPlan();
  const runtime::OffsetSpline fits = runtime::ZeroBodyOffset(flat, 0.3);
  fails([&] { runtime::SetBodyOffset(recorded, fits); }, "a body offset needs the flat floor");
  fails([&] { runtime::SetBodyOffset(flat, runtime::OffsetSpline(0.0, 1.0, 0.3)); }, "does not span the gait");
  runtime::OffsetSpline b = fits;
  fails([&] { b.SetCoefficients(std::vector<double>(b.size() + 1, 0.0)); }, "wrong number of body offset coefficients");
  fails([&] { b.SetCoefficients(std::vector<double>(b.size(), std::nan(""))); }, "is not finite");
  fails([] { runtime::OffsetSpline(0.0, 1.0, 0.0); }, "invalid knot spacing");
  fails([] { runtime::OffsetSpline(1.0, 1.0, 0.1); }, "empty time span");
  // A fitting offset is taken.
  std::vector<double> c(b.size());
  for (int k = 0; k < b.size(); ++k) c[k] = 0.01 * std::sin(0.5 * k);
  b.SetCoefficients(c);
  runtime::SetBodyOffset(flat, b);
  EXPECT_EQ(flat.body_offset.size(), b.size());
}

}  // namespace
}  // namespace bipedgen::optimize
