// The sway problem on the default robot and gait through both backends: the
// same optimum, a positive lateral margin at the half-step phase, none at the
// paper's phase, and infeasible problems named as such.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <bipedgen/optimize/sway_optimizer.h>
#include "tests/optimize/default_gait.h"

namespace bipedgen::optimize {
namespace {

using testing::DefaultPlan;

SolverSettings With(Backend b) {
  SolverSettings s;
  s.backend = b;
  return s;
}

void ExpectSameOptimum(const SwaySolution& a, const SwaySolution& b, double tol = 1e-6) {
  ASSERT_EQ(a.sway.amplitude.size(), b.sway.amplitude.size());
  for (std::size_t k = 0; k < a.sway.amplitude.size(); ++k)
    EXPECT_NEAR(a.sway.amplitude[k], b.sway.amplitude[k], tol) << "amplitude " << k;
  EXPECT_NEAR(a.sway.phase, b.sway.phase, tol);
  EXPECT_NEAR(a.margin, b.margin, tol);  // [m]
}

std::string Describe(const SwaySolution& s) {
  return std::string(ToString(s.report.status)) + " " + s.report.raw_message + " " + s.report.note;
}

TEST(DefaultGait, IpoptAndNloptReachTheSameMaxMarginOptimum) {
  const SwaySolution ipopt = SolveSway(DefaultPlan(), {}, With(Backend::kIpopt));
  const SwaySolution nlopt = SolveSway(DefaultPlan(), {}, With(Backend::kNlopt));
  ASSERT_EQ(ipopt.report.status, SolveStatus::kSolved) << Describe(ipopt);
  ASSERT_EQ(nlopt.report.status, SolveStatus::kSolved) << Describe(nlopt);
  ExpectSameOptimum(ipopt, nlopt);
  // The half-step phase keeps the lateral ZMP inside the foothold at every sample.
  EXPECT_GT(ipopt.margin, 0.010);
  EXPECT_NEAR(ipopt.sway.phase, std::numbers::pi / 2, 0.2);
  EXPECT_GT(ipopt.sway.amplitude[0], 0.1);
  EXPECT_LT(ipopt.sway.amplitude[0], 0.4);
  EXPECT_LE(ipopt.report.max_violation, 1e-8);
  // At a max-min optimum several samples share the smallest margin.
  ASSERT_GE(ipopt.worst.size(), 2u);
  EXPECT_NEAR(ipopt.worst[1].margin, ipopt.margin, 1e-8);
}

TEST(DefaultGait, EveryGradientBasedVariantReachesTheSameOptimum) {
  const SwaySolution ref = SolveSway(DefaultPlan(), {}, With(Backend::kNlopt));
  SolverSettings fd = With(Backend::kIpopt);
  fd.ipopt.hessian = IpoptHessian::kFiniteDifference;
  SolverSettings mma = With(Backend::kNlopt);
  mma.nlopt.algorithm = NloptAlgorithm::kMma;
  // MMA stops on ftol at the boundary with a violation at its subproblems'
  // accuracy, which moves with the last bits of the kernels' values: 1.2e-8
  // (12 nm of margin) with the link-by-link kernels, under 1e-8 before.
  mma.nlopt.constraint_tolerance = 1e-7;
  for (const SolverSettings& s : {fd, mma}) {
    const SwaySolution r = SolveSway(DefaultPlan(), {}, s);
    ASSERT_EQ(r.report.status, SolveStatus::kSolved) << Describe(r);
    ExpectSameOptimum(ref, r);
  }
  // Derivative-free: the same optimum, to a looser tolerance.
  SolverSettings cobyla = With(Backend::kNlopt);
  cobyla.nlopt.algorithm = NloptAlgorithm::kCobyla;
  const SwaySolution c = SolveSway(DefaultPlan(), {}, cobyla);
  ASSERT_EQ(c.report.status, SolveStatus::kSolved) << Describe(c);
  ExpectSameOptimum(ref, c, 1e-5);
}

TEST(DefaultGait, IpoptAndNloptReachTheSameOptimumWithOneAmplitudePerStep) {
  SwayProblemOptions o;
  o.per_step = true;
  const SwaySolution ipopt = SolveSway(DefaultPlan(), o, With(Backend::kIpopt));
  const SwaySolution nlopt = SolveSway(DefaultPlan(), o, With(Backend::kNlopt));
  ASSERT_EQ(ipopt.report.status, SolveStatus::kSolved) << Describe(ipopt);
  ASSERT_EQ(nlopt.report.status, SolveStatus::kSolved) << Describe(nlopt);
  EXPECT_EQ(ipopt.sway.amplitude.size(), static_cast<std::size_t>(DefaultPlan().sway.num_events()));
  ExpectSameOptimum(ipopt, nlopt);
  // More freedom, no smaller margin than with one amplitude.
  const SwaySolution one = SolveSway(DefaultPlan(), {}, With(Backend::kNlopt));
  EXPECT_GE(ipopt.margin, one.margin - 1e-9);
}

TEST(DefaultGait, IpoptAndNloptReachTheSameMinAmplitudeOptimum) {
  SwayProblemOptions o;
  o.objective = SwayObjective::kMinAmplitude;
  o.required_margin = 0.005;
  const SwaySolution ipopt = SolveSway(DefaultPlan(), o, With(Backend::kIpopt));
  const SwaySolution nlopt = SolveSway(DefaultPlan(), o, With(Backend::kNlopt));
  ASSERT_EQ(ipopt.report.status, SolveStatus::kSolved) << Describe(ipopt);
  ASSERT_EQ(nlopt.report.status, SolveStatus::kSolved) << Describe(nlopt);
  ExpectSameOptimum(ipopt, nlopt);
  // The smallest sway meets the required margin exactly.
  EXPECT_NEAR(nlopt.margin, 0.005, 1e-8);
  ASSERT_TRUE(nlopt.feasibility.has_value());
  const SwaySolution max_margin = SolveSway(DefaultPlan(), {}, With(Backend::kNlopt));
  EXPECT_LT(nlopt.sway.amplitude[0], max_margin.sway.amplitude[0]);
}

TEST(DefaultGait, TheWorkingSetFindsTheOptimumOfAllRows) {
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    const SwaySolution all = SolveSway(DefaultPlan(), {}, With(b), 5, false);
    const SwaySolution ws = SolveSway(DefaultPlan(), {}, With(b), 5, true);
    ASSERT_EQ(ws.report.status, SolveStatus::kSolved) << Describe(ws);
    EXPECT_GT(ws.working_set_rounds, 0);
    EXPECT_LT(ws.working_set_rows, ws.constraints / 4);
    ExpectSameOptimum(all, ws, 1e-8);
  }
}

// The progress record in the sway's terms, over the working-set rounds: it
// starts at the start, ends at the optimum with the same margin, is numbered
// on across rounds, and each margin is the gait's at that point (checked
// against a solve that starts there and may not move).
TEST(DefaultGait, TheHistoryGoesFromTheStartToTheOptimum) {
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    const SwayProblemOptions o;
    const SwaySolution s = SolveSway(DefaultPlan(), o, With(b));
    ASSERT_EQ(s.report.status, SolveStatus::kSolved) << Describe(s);
    ASSERT_EQ(s.history.size(), s.report.history.size());
    ASSERT_GE(s.history.size(), 2u);
    EXPECT_EQ(s.history.front().amplitude, o.start_amplitude);
    EXPECT_EQ(s.history.front().phase, o.start_phase);
    // Ipopt hands back its last iterate up to rounding in the bound
    // relaxation; NLopt its best point, which its last evaluation reached.
    EXPECT_NEAR(s.history.back().margin, s.margin, 1e-10);
    EXPECT_NEAR(s.history.back().amplitude[0], s.sway.amplitude[0], 1e-10);
    for (std::size_t k = 1; k < s.history.size(); ++k) {
      EXPECT_GT(s.history[k].index, s.history[k - 1].index);
      EXPECT_GE(s.history[k].round, s.history[k - 1].round);
    }
    EXPECT_EQ(s.history.back().round, s.working_set_rounds);
    EXPECT_GT(s.history.back().margin, s.history.front().margin);

    const SwayIterate& mid = s.history[s.history.size() / 2];
    SwayProblemOptions at = o;
    at.start_amplitude = mid.amplitude;
    at.start_phase = mid.phase;
    SwayProblem p(DefaultPlan(), at);
    std::vector<double> x0(p.num_variables()), margins(DefaultPlan().t.size());
    p.InitialPoint(x0);
    p.SampleMargins(x0, margins);
    EXPECT_EQ(*std::min_element(margins.begin(), margins.end()), mid.margin);
  }
}

TEST(DefaultGait, ThePapersPhaseGivesNoPositiveLateralMargin) {
  SwayOptimizeOptions o;
  o.compare_paper_start = false;
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    o.solver = With(b);
    const SwayOptimization r = OptimizeSway(DefaultPlan(), o);
    ASSERT_TRUE(r.paper_phase.has_value());
    const SwaySolution& p = *r.paper_phase;
    EXPECT_EQ(p.sway.phase, 0.0);
    EXPECT_LT(p.margin, 0.0);
    EXPECT_EQ(p.report.status, SolveStatus::kInfeasible) << Describe(p);
    EXPECT_LT(p.margin, r.optimum.margin - 0.010);
  }
}

TEST(DefaultGait, TheFullPolygonIsInfeasibleBecauseOfTheSagittalMargin) {
  SwayProblemOptions o;
  o.polygon = SupportPolygon::kFull;
  const SwaySolution s = SolveSway(DefaultPlan(), o, With(Backend::kNlopt));
  EXPECT_EQ(s.report.status, SolveStatus::kInfeasible) << Describe(s);
  EXPECT_LT(s.margin, -0.02);
  EXPECT_FALSE(s.worst.empty());
}

TEST(Infeasible, AFootTooNarrowIsNamedWithItsWorstSamples) {
  runtime::GaitPlan plan = DefaultPlan();
  plan.biped.sole.width *= 0.01;
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    const SwaySolution s = SolveSway(plan, {}, With(b));
    EXPECT_EQ(s.report.status, SolveStatus::kInfeasible) << Describe(s);
    EXPECT_LT(s.margin, 0.0);
    EXPECT_NE(s.report.note.find("no sway keeps the ZMP"), std::string::npos) << s.report.note;
    ASSERT_FALSE(s.worst.empty());
    EXPECT_LE(s.worst.size(), 5u);
    EXPECT_DOUBLE_EQ(s.worst.front().margin, s.margin);
    for (std::size_t i = 1; i < s.worst.size(); ++i) EXPECT_GE(s.worst[i].margin, s.worst[i - 1].margin);
    for (const WorstSample& w : s.worst) EXPECT_DOUBLE_EQ(w.t, plan.t[w.index]);
  }
}

TEST(Infeasible, ARequiredMarginOfATenthOfAMetreIsInfeasible) {
  SwayProblemOptions o;
  o.objective = SwayObjective::kMinAmplitude;
  o.required_margin = 0.1;
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    const SwaySolution s = SolveSway(DefaultPlan(), o, With(b));
    EXPECT_EQ(s.report.status, SolveStatus::kInfeasible) << Describe(s);
    EXPECT_NE(s.report.note.find("below the required"), std::string::npos) << s.report.note;
    ASSERT_TRUE(s.feasibility.has_value());
    EXPECT_EQ(s.feasibility->status, SolveStatus::kSolved);
    EXPECT_FALSE(s.worst.empty());
    EXPECT_LT(s.margin, 0.1);
  }
}

TEST(WorstSamples, AreLocalMinimaSmallestFirst) {
  const runtime::GaitPlan& plan = DefaultPlan();
  std::vector<double> m(plan.t.size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = std::cos(0.1 * static_cast<double>(i)) + 1e-3 * i;
  const std::vector<WorstSample> w = WorstSamples(plan, m, 3);
  ASSERT_EQ(w.size(), 3u);
  for (const WorstSample& s : w) {
    if (s.index > 0) {
      EXPECT_LT(m[s.index], m[s.index - 1]);
    }
    if (s.index + 1 < static_cast<int>(m.size())) {
      EXPECT_LE(m[s.index], m[s.index + 1]);
    }
  }
  EXPECT_LE(w[0].margin, w[1].margin);
  EXPECT_LE(w[1].margin, w[2].margin);
}

}  // namespace
}  // namespace bipedgen::optimize
