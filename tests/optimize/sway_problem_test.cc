// The sway problem's derivatives (from the generated sensitivity kernels)
// against central differences of its own values, its sparsity, and its
// margins against the runtime's analysis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <set>
#include <utility>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/optimize/sway_problem.h>
#include <bipedgen/runtime/analysis.h>
#include "tests/optimize/default_gait.h"

namespace bipedgen::optimize {
namespace {

using testing::DefaultPlan;

struct Config {
  SwayObjective objective;
  SupportPolygon polygon;
  bool per_step;
  bool fix_phase;
};

std::string Describe(const Config& c) {
  return std::string(c.objective == SwayObjective::kMaxMargin ? "max-margin" : "min-amplitude") +
         (c.polygon == SupportPolygon::kLateral ? " lateral" : " full") + (c.per_step ? " per-step" : " one-amplitude") +
         (c.fix_phase ? " fixed-phase" : " free-phase");
}

void PrintTo(const Config& c, std::ostream* os) { *os << Describe(c); }

SwayProblemOptions OptionsFor(const Config& c) {
  SwayProblemOptions o;
  o.objective = c.objective;
  o.polygon = c.polygon;
  o.per_step = c.per_step;
  o.fix_phase = c.fix_phase;
  o.start_phase = 1.2;
  o.start_amplitude = {0.15};
  return o;
}

// A point away from the start, with different amplitudes per event.
std::vector<double> TestPoint(SwayProblem& p) {
  std::vector<double> x(p.num_variables());
  p.InitialPoint(x);
  for (int k = 0; k < p.num_amplitudes(); ++k) x[k] = 0.12 + 0.03 * k;
  if (p.phase_index() >= 0) x[p.phase_index()] = 1.3;
  if (p.margin_index() >= 0) x[p.margin_index()] = 0.003;
  return x;
}

class SwayProblemDerivatives : public ::testing::TestWithParam<Config> {};

TEST_P(SwayProblemDerivatives, GradientAndJacobianMatchCentralDifferences) {
  SwayProblem p(DefaultPlan(), OptionsFor(GetParam()));
  const int n = p.num_variables(), m = p.num_constraints();
  std::vector<double> x = TestPoint(p);

  std::vector<double> grad(n);
  p.ObjectiveGradient(x, grad);
  const SparsityPattern& s = p.JacobianStructure();
  std::vector<double> jac(s.size());
  p.JacobianValues(x, jac);
  std::vector<double> dense(std::size_t(m) * n, 0.0);
  for (int k = 0; k < s.size(); ++k) dense[std::size_t(s.rows[k]) * n + s.cols[k]] = jac[k];

  std::vector<double> gp(m), gm(m);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6;
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const double fd_f = (p.Objective(xp) - p.Objective(xm)) / (2 * h);
    EXPECT_NEAR(grad[j], fd_f, 1e-7) << Describe(GetParam()) << " d f / d " << p.VariableName(j);
    p.Constraints(xp, gp);
    p.Constraints(xm, gm);
    int bad = 0;
    for (int i = 0; i < m && bad < 5; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      const double exact = dense[std::size_t(i) * n + j];
      // Includes the entries outside the structure: they must be zero.
      if (std::abs(exact - fd) > 1e-7 * std::max(1.0, std::abs(fd))) {
        ++bad;
        ADD_FAILURE() << Describe(GetParam()) << ": row " << i << " (sample " << p.rows()[i].sample << ", kind "
                      << static_cast<int>(p.rows()[i].kind) << ") d/d " << p.VariableName(j) << ": exact " << exact
                      << ", central difference " << fd;
      }
    }
  }
}

TEST_P(SwayProblemDerivatives, JacobianIsSparseAndWellFormed) {
  SwayProblem p(DefaultPlan(), OptionsFor(GetParam()));
  const SparsityPattern& s = p.JacobianStructure();
  std::set<std::pair<int, int>> seen;
  std::vector<int> per_row(p.num_constraints(), 0), amplitudes_per_row(p.num_constraints(), 0);
  for (int k = 0; k < s.size(); ++k) {
    ASSERT_GE(s.rows[k], 0);
    ASSERT_LT(s.rows[k], p.num_constraints());
    ASSERT_GE(s.cols[k], 0);
    ASSERT_LT(s.cols[k], p.num_variables());
    EXPECT_TRUE(seen.insert({s.rows[k], s.cols[k]}).second) << "duplicate entry " << s.rows[k] << ", " << s.cols[k];
    ++per_row[s.rows[k]];
    if (s.cols[k] < p.num_amplitudes()) ++amplitudes_per_row[s.rows[k]];
  }
  // Two amplitudes, the phase and the margin at most.
  EXPECT_LE(*std::max_element(per_row.begin(), per_row.end()), 4);
  EXPECT_LE(*std::max_element(amplitudes_per_row.begin(), amplitudes_per_row.end()), 2);
  if (GetParam().per_step) {
    EXPECT_GT(p.num_amplitudes(), 2);
  }
  const int samples = static_cast<int>(DefaultPlan().t.size());
  if (GetParam().polygon == SupportPolygon::kLateral) {
    EXPECT_EQ(p.num_constraints(), 4 * samples);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllOptions, SwayProblemDerivatives,
    ::testing::Values(Config{SwayObjective::kMaxMargin, SupportPolygon::kLateral, false, false},
                      Config{SwayObjective::kMaxMargin, SupportPolygon::kLateral, true, false},
                      Config{SwayObjective::kMaxMargin, SupportPolygon::kFull, false, false},
                      Config{SwayObjective::kMaxMargin, SupportPolygon::kFull, true, false},
                      Config{SwayObjective::kMinAmplitude, SupportPolygon::kLateral, false, false},
                      Config{SwayObjective::kMinAmplitude, SupportPolygon::kFull, true, false},
                      Config{SwayObjective::kMaxMargin, SupportPolygon::kLateral, true, true},
                      Config{SwayObjective::kMinAmplitude, SupportPolygon::kLateral, false, true}),
    [](const ::testing::TestParamInfo<Config>& info) {
      const Config& c = info.param;
      return std::string(c.objective == SwayObjective::kMaxMargin ? "MaxMargin" : "MinAmplitude") +
             (c.polygon == SupportPolygon::kLateral ? "Lateral" : "Full") + (c.per_step ? "PerStep" : "OneAmplitude") +
             (c.fix_phase ? "FixedPhase" : "FreePhase");
    });

// The problem's margins are the runtime's: lateral exactly, and the 2-D one
// wherever the ZMP is inside (outside, the edge rows bound the distance).
TEST(SwayProblem, MarginsAgreeWithTheRuntimeAnalysis) {
  const runtime::GaitPlan& plan = DefaultPlan();
  for (const SupportPolygon polygon : {SupportPolygon::kLateral, SupportPolygon::kFull}) {
    SwayProblemOptions o;
    o.polygon = polygon;
    o.per_step = true;
    SwayProblem p(plan, o);
    std::vector<double> x = TestPoint(p);
    std::vector<double> margins(plan.t.size());
    p.SampleMargins(x, margins);
    runtime::Workspace ws(plan);
    runtime::Analyze(plan, p.SwayAt(x), o.form, ws);
    int inside = 0;
    for (std::size_t i = 0; i < plan.t.size(); ++i) {
      const runtime::SampleResult& r = ws.samples[i];
      if (polygon == SupportPolygon::kLateral) {
        EXPECT_NEAR(margins[i], r.margin_lateral, 1e-12) << "t = " << r.t;
      } else if (r.margin > 0) {
        ++inside;
        EXPECT_NEAR(margins[i], r.margin, 1e-12) << "t = " << r.t;
      } else {
        EXPECT_LE(margins[i], 1e-12) << "t = " << r.t;
        EXPECT_GE(margins[i], r.margin - 1e-12) << "t = " << r.t;
      }
    }
    if (polygon == SupportPolygon::kFull) {
      EXPECT_GT(inside, 10);
    }
  }
}

TEST(SwayProblem, LimitRowsAreTheSwayAngleAndSpeed) {
  const runtime::GaitPlan& plan = DefaultPlan();
  SwayProblem p(plan, {});
  std::vector<double> x = TestPoint(p), g(p.num_constraints()), lo(p.num_constraints()), hi(p.num_constraints());
  p.Constraints(x, g);
  p.ConstraintBounds(lo, hi);
  const runtime::SwayParameters sway = p.SwayAt(x);
  for (int r = 0; r < p.num_constraints(); ++r) {
    const RowInfo& info = p.rows()[r];
    const runtime::SwayValue v = plan.sway.Evaluate(plan.t[info.sample], sway);
    if (info.kind == RowKind::kRollLimit) {
      EXPECT_DOUBLE_EQ(g[r], v.q);
      EXPECT_DOUBLE_EQ(lo[r], std::max(plan.hip_roll_lower, -plan.ankle_roll_upper));
      EXPECT_DOUBLE_EQ(hi[r], std::min(plan.hip_roll_upper, -plan.ankle_roll_lower));
    } else if (info.kind == RowKind::kSpeedLimit) {
      EXPECT_DOUBLE_EQ(g[r], v.qd);
      EXPECT_DOUBLE_EQ(hi[r], plan.drive_speed_limit);
    }
  }
}

TEST(SwayProblem, StartsFeasibleInEpigraphForm) {
  SwayProblem p(DefaultPlan(), {});
  std::vector<double> x(p.num_variables()), g(p.num_constraints()), lo(p.num_constraints()), hi(p.num_constraints());
  p.InitialPoint(x);
  p.Constraints(x, g);
  p.ConstraintBounds(lo, hi);
  double worst = 0;
  for (int i = 0; i < p.num_constraints(); ++i) worst = std::max({worst, lo[i] - g[i], g[i] - hi[i]});
  EXPECT_LE(worst, 1e-15);
  EXPECT_DOUBLE_EQ(x[p.phase_index()], std::numbers::pi / 2);
}

TEST(SwayProblem, RejectsInvalidOptions) {
  SwayProblemOptions o;
  o.start_amplitude = {0.1, 0.2};
  EXPECT_THROW(SwayProblem(DefaultPlan(), o), InputError);
  o = {};
  o.start_amplitude = {-0.1};
  EXPECT_THROW(SwayProblem(DefaultPlan(), o), InputError);
  o = {};
  o.start_phase = 4.0;
  EXPECT_THROW(SwayProblem(DefaultPlan(), o), InputError);
  o = {};
  o.required_margin = -1e-3;
  EXPECT_THROW(SwayProblem(DefaultPlan(), o), InputError);
}

}  // namespace
}  // namespace bipedgen::optimize
