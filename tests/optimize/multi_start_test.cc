// The sway's phase is periodic and a local solver gets stuck: from the phase
// starts a user tried (0, -pi/2, 3, -3) Ipopt and NLopt stopped at no sway
// and called the problem infeasible. Solved from a fixed set of starts over
// the period as well (the multi-start, docs/optimize.md), every start reaches
// the default start's optimum.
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

std::string Describe(const SwaySolution& s) {
  return std::string(ToString(s.report.status)) + " " + s.report.raw_message + " " + s.report.note;
}

// a - b reduced into (-pi, pi]: 0 when the phases are the same modulo 2 pi.
double PhaseDifference(double a, double b) { return std::remainder(a - b, 2 * std::numbers::pi); }

constexpr double kStartPhases[] = {0.0, -1.5708, 3.0, -3.0};

TEST(MultiStart, EveryStartPhaseReachesTheDefaultStartsOptimum) {
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    const SwaySolution ref = SolveSway(DefaultPlan(), {}, With(b));
    ASSERT_EQ(ref.report.status, SolveStatus::kSolved) << Describe(ref);
    for (const double phase : kStartPhases) {
      SCOPED_TRACE(std::string(b == Backend::kIpopt ? "ipopt" : "nlopt") + " from phase " + std::to_string(phase));
      SwayProblemOptions o;
      o.start_phase = phase;
      const SwaySolution s = SolveSway(DefaultPlan(), o, With(b));
      ASSERT_EQ(s.report.status, SolveStatus::kSolved) << Describe(s);
      EXPECT_NEAR(s.margin, ref.margin, 1e-6);  // [m]
      EXPECT_NEAR(PhaseDifference(s.sway.phase, ref.sway.phase), 0.0, 1e-6);
      EXPECT_NEAR(s.sway.amplitude.at(0), ref.sway.amplitude.at(0), 1e-6);
      // Reported within one turn, (-pi, pi].
      EXPECT_GT(s.sway.phase, -std::numbers::pi);
      EXPECT_LE(s.sway.phase, std::numbers::pi);
    }
  }
}

// The default start reaches the best optimum: its solution is reported
// unchanged, the same as a single start's, and the scan's best phase (pi/2 at
// 0.1 rad, the default start itself) is not solved twice.
TEST(MultiStart, TheDefaultStartWinsWithItsOwnSolution) {
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    SwayProblemOptions single;
    single.multi_start = false;
    const SwaySolution one = SolveSway(DefaultPlan(), single, With(b));
    const SwaySolution s = SolveSway(DefaultPlan(), {}, With(b));
    EXPECT_FALSE(one.multi_start.has_value());
    ASSERT_TRUE(s.multi_start.has_value());
    const MultiStartReport& m = *s.multi_start;
    EXPECT_EQ(m.best, 0);
    EXPECT_EQ(m.problem, "this problem");
    EXPECT_EQ(m.scan.phase.size(), static_cast<std::size_t>(kScanPhases));
    ASSERT_GE(m.starts.size(), 1u);
    EXPECT_EQ(m.starts[0].start_phase, SwayProblemOptions{}.start_phase);
    for (std::size_t i = 1; i < m.starts.size(); ++i)
      EXPECT_NE(m.starts[i].start_phase, std::numbers::pi / 2) << "the given start solved twice";
    EXPECT_EQ(s.sway.amplitude, one.sway.amplitude);
    EXPECT_EQ(s.sway.phase, one.sway.phase);
    EXPECT_EQ(s.margin, one.margin);
    EXPECT_EQ(s.report.iterations, one.report.iterations);
    EXPECT_EQ(s.report.evaluations, one.report.evaluations);
    EXPECT_EQ(s.history.size(), one.history.size());
    EXPECT_EQ(m.starts[0].margin, s.margin);
  }
}

// From phase 0 the given start ends below zero and a seed of the scan wins.
TEST(MultiStart, TheReportSaysWhichStartWon) {
  SwayProblemOptions o;
  o.start_phase = 0.0;
  const SwaySolution s = SolveSway(DefaultPlan(), o, With(Backend::kIpopt));
  ASSERT_TRUE(s.multi_start.has_value());
  const MultiStartReport& m = *s.multi_start;
  ASSERT_GE(m.starts.size(), 2u);
  EXPECT_EQ(m.starts[0].start_phase, 0.0);
  EXPECT_EQ(m.starts[0].status, SolveStatus::kInfeasible);
  EXPECT_GT(m.best, 0);
  EXPECT_EQ(m.starts[m.best].status, SolveStatus::kSolved);
  EXPECT_EQ(m.starts[m.best].margin, s.margin);
  EXPECT_EQ(m.starts[m.best].phase, s.sway.phase);
  // The winner's own history, from its start.
  ASSERT_FALSE(s.history.empty());
  EXPECT_EQ(s.history.front().phase, m.starts[m.best].start_phase);
  for (const SwayStart& t : m.starts) EXPECT_LE(t.margin, s.margin + 1e-8);
}

// The 2-D balance starts from the lateral optimum: the lateral stage's
// multi-start takes it there from phase 0 too.
TEST(MultiStart, TheTwoDBalanceStartsFromTheLateralOptimumFromAnyStart) {
  runtime::PlanOptions po;
  po.floor = runtime::Floor::kFlat;
  po.offset_room = 0.05;
  const runtime::GaitPlan plan = runtime::PlanGait(testing::DefaultRobot(), testing::DefaultRecording(), po);
  SwayProblemOptions o;
  o.polygon = SupportPolygon::kFull;
  o.offset_spacing = 0.3;
  const SwaySolution ref = SolveSway(plan, o, With(Backend::kIpopt), 5, true, false);
  o.start_phase = 0.0;
  const SwaySolution s = SolveSway(plan, o, With(Backend::kIpopt), 5, true, false);
  ASSERT_EQ(ref.report.status, SolveStatus::kSolved) << Describe(ref);
  ASSERT_EQ(s.report.status, SolveStatus::kSolved) << Describe(s);
  ASSERT_TRUE(s.multi_start.has_value());
  EXPECT_NE(s.multi_start->problem.find("lateral"), std::string::npos);
  EXPECT_GT(s.multi_start->best, 0);
  EXPECT_NEAR(s.margin, ref.margin, 1e-6);
  EXPECT_NEAR(PhaseDifference(s.sway.phase, ref.sway.phase), 0.0, 1e-6);
}

// Truly infeasible (a foot a hundredth as wide): still infeasible, every start
// tried and ended below zero, and the note says so.
TEST(MultiStart, AnInfeasibleProblemIsInfeasibleFromEveryStart) {
  runtime::GaitPlan plan = DefaultPlan();
  plan.biped.sole.width *= 0.01;
  for (const Backend b : {Backend::kIpopt, Backend::kNlopt}) {
    const SwaySolution s = SolveSway(plan, {}, With(b));
    EXPECT_EQ(s.report.status, SolveStatus::kInfeasible) << Describe(s);
    ASSERT_TRUE(s.multi_start.has_value());
    const MultiStartReport& m = *s.multi_start;
    const std::vector<SwayStart> expected = MultiStarts({}, m.scan);
    ASSERT_EQ(m.starts.size(), expected.size());
    EXPECT_GE(m.starts.size(), static_cast<std::size_t>(kScanPhases / 2));  // the fallbacks too
    for (std::size_t i = 0; i < m.starts.size(); ++i) {
      EXPECT_EQ(m.starts[i].start_phase, expected[i].start_phase);
      EXPECT_NE(m.starts[i].status, SolveStatus::kSolved) << "start " << i;
      EXPECT_LE(m.starts[i].margin, s.margin + 1e-8);  // a tie within the tolerance goes to the earlier start
    }
    EXPECT_NE(s.report.note.find("no sway keeps the ZMP"), std::string::npos) << s.report.note;
    EXPECT_NE(s.report.note.find("of " + std::to_string(m.starts.size())), std::string::npos) << s.report.note;
  }
}

TEST(MultiStart, SeedsAreTheScansLocalMaximaBestFirst) {
  PhaseScan scan;
  scan.amplitude = 0.1;
  for (int k = 1; k <= kScanPhases; ++k) scan.phase.push_back(-std::numbers::pi + k * std::numbers::pi / 8);
  // Peaks at k = 3 (0.5), 10 (0.9) and 16 joined with k = 1 across the period's end (0.7).
  scan.margin = {0.6, 0.1, 0.5, 0.2, 0.0, 0.0, 0.1, 0.2, 0.3, 0.9, 0.4, 0.3, 0.2, 0.3, 0.4, 0.7};
  SwayProblemOptions o;
  o.start_phase = 1.0;
  std::vector<SwayStart> all = MultiStarts(o, scan), s;
  for (const SwayStart& t : all) (t.fallback ? void() : s.push_back(t));
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].start_phase, 1.0);
  EXPECT_EQ(s[1].start_phase, scan.phase[9]);
  EXPECT_EQ(s[2].start_phase, scan.phase[15]);
  EXPECT_EQ(s[3].start_phase, scan.phase[2]);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_EQ(s[i].start_amplitude, std::vector<double>{0.1});
  // The given start is not solved twice.
  o.start_amplitude = {0.1};
  o.start_phase = scan.phase[9];
  all = MultiStarts(o, scan);
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const SwayStart& t) { return !t.fallback; }), 3);
  // Then the fallbacks, solved only when no earlier start was: every other
  // phase of the scan, -3pi/4 to pi, less the seeds among them (phase[9] is
  // -pi + 10 pi/8, phase[15] is pi).
  std::vector<double> fallbacks;
  for (const SwayStart& t : all)
    if (t.fallback) fallbacks.push_back(t.start_phase);
  EXPECT_EQ(fallbacks, (std::vector<double>{scan.phase[1], scan.phase[3], scan.phase[5], scan.phase[7],
                                            scan.phase[11], scan.phase[13]}));
  EXPECT_FALSE(all[1].fallback);
}

TEST(MultiStart, PhasesAreReducedIntoOneTurn) {
  EXPECT_EQ(ReducePhase(1.0), 1.0);
  EXPECT_EQ(ReducePhase(std::numbers::pi), std::numbers::pi);
  EXPECT_NEAR(ReducePhase(-std::numbers::pi), std::numbers::pi, 1e-15);
  EXPECT_NEAR(ReducePhase(-std::numbers::pi - 1e-9), std::numbers::pi - 1e-9, 1e-15);
  EXPECT_NEAR(ReducePhase(std::numbers::pi + 1e-9), -std::numbers::pi + 1e-9, 1e-15);
}

}  // namespace
}  // namespace bipedgen::optimize
