// The sagittal balance (the body's forward offset, realised by the legs' IK):
// its derivatives against central differences of its own values, its
// sparsity, the lateral problem untouched by it, and its solves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <map>
#include <cstdio>

#include "model/input_error.h"
#include "optimize/sway_optimizer.h"
#include "optimize/sway_problem.h"
#include "runtime/analysis.h"
#include "tests/optimize/default_gait.h"

namespace bipedgen::optimize {
namespace {

using testing::DefaultRecording;
using testing::DefaultRobot;

const runtime::GaitPlan& FlatPlan() {
  static const runtime::GaitPlan plan = [] {
    runtime::PlanOptions o;
    o.floor = runtime::Floor::kFlat;
    o.offset_room = 0.05;
    return runtime::PlanGait(DefaultRobot(), DefaultRecording(), o);
  }();
  return plan;
}

SwayProblemOptions TwoD(SwayObjective objective = SwayObjective::kMaxMargin) {
  SwayProblemOptions o;
  o.objective = objective;
  o.polygon = SupportPolygon::kFull;
  o.offset_spacing = 0.1;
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

}  // namespace
}  // namespace bipedgen::optimize
namespace bipedgen::optimize {
TEST(SagittalBalanceScratch, History) {
  SwayProblemOptions o = TwoD();
  SolverSettings solver;
  const SwaySolution s = SolveSway(FlatPlan(), o, solver, 5, true, true);
  for (const SwayIterate& h : s.history)
    if (h.index % 5 == 0) std::printf("%d r%d obj %.5f A %.4f d %.4f margin %.2f mm\n", h.index, h.round, h.objective, h.amplitude[0], h.phase, h.margin * 1e3);
  std::printf("status %s margin %.2f\n", std::string(ToString(s.report.status)).c_str(), s.margin * 1e3);
}
}
