// Both backends on small problems stated through the same Nlp interface, with
// known optima; status mapping, the NLopt re-check, and failures as values.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <bipedgen/optimize/ipopt_backend.h>
#include <bipedgen/optimize/nlopt_backend.h>
#include <bipedgen/optimize/nlp.h>
#include <bipedgen/optimize/solve_status.h>

namespace bipedgen::optimize {
namespace {

// maximise m  s.t.  m <= 1 - (x - 0.3)^2 - (y - 0.1)^2,  m <= 0.5 + x,
// -1 <= x, y <= 1: a max-min like the sway problem. y = 0.1 is fixed by
// curvature alone; x where the two bounds meet: x^2 + 0.4 x - 0.41 = 0.
class EpigraphProblem : public Nlp {
 public:
  static double XStar() { return (-0.4 + std::sqrt(1.8)) / 2; }
  int num_variables() const noexcept override { return 3; }
  int num_constraints() const noexcept override { return 2; }
  void VariableBounds(std::span<double> lo, std::span<double> hi) const override {
    lo[0] = lo[1] = -1, hi[0] = hi[1] = 1;
    lo[2] = -kInfinity, hi[2] = kInfinity;
  }
  void ConstraintBounds(std::span<double> lo, std::span<double> hi) const override {
    lo[0] = lo[1] = 0, hi[0] = hi[1] = kInfinity;
  }
  void InitialPoint(std::span<double> x) const override { x[0] = -0.5, x[1] = 0.8, x[2] = -2.0; }
  double Objective(std::span<const double> x) override { return -x[2]; }
  void ObjectiveGradient(std::span<const double>, std::span<double> g) override { g[0] = g[1] = 0, g[2] = -1; }
  void Constraints(std::span<const double> x, std::span<double> g) override {
    g[0] = 1 - (x[0] - 0.3) * (x[0] - 0.3) - (x[1] - 0.1) * (x[1] - 0.1) - x[2];
    g[1] = 0.5 + x[0] - x[2];
  }
  const SparsityPattern& JacobianStructure() const noexcept override { return pattern_; }
  void JacobianValues(std::span<const double> x, std::span<double> v) override {
    v[0] = -2 * (x[0] - 0.3), v[1] = -2 * (x[1] - 0.1), v[2] = -1;
    v[3] = 1, v[4] = -1;
  }

 private:
  SparsityPattern pattern_{{0, 0, 0, 1, 1}, {0, 1, 2, 0, 2}};
};

// minimise x^2 + y^2  s.t.  x + 2y >= 1,  -1 <= x y <= 1 (inactive),
// 0.3 <= x <= 1: the bound on x is active, (0.3, 0.35).
class MinNormProblem : public Nlp {
 public:
  int num_variables() const noexcept override { return 2; }
  int num_constraints() const noexcept override { return 2; }
  void VariableBounds(std::span<double> lo, std::span<double> hi) const override {
    lo[0] = 0.3, hi[0] = 1, lo[1] = -kInfinity, hi[1] = kInfinity;
  }
  void ConstraintBounds(std::span<double> lo, std::span<double> hi) const override {
    lo[0] = 1, hi[0] = kInfinity, lo[1] = -1, hi[1] = 1;
  }
  void InitialPoint(std::span<double> x) const override { x[0] = 0.9, x[1] = 0.9; }
  double Objective(std::span<const double> x) override { return x[0] * x[0] + x[1] * x[1]; }
  void ObjectiveGradient(std::span<const double> x, std::span<double> g) override { g[0] = 2 * x[0], g[1] = 2 * x[1]; }
  void Constraints(std::span<const double> x, std::span<double> g) override {
    g[0] = x[0] + 2 * x[1];
    g[1] = x[0] * x[1];
  }
  const SparsityPattern& JacobianStructure() const noexcept override { return pattern_; }
  void JacobianValues(std::span<const double> x, std::span<double> v) override {
    v[0] = 1, v[1] = 2, v[2] = x[1], v[3] = x[0];
  }

 private:
  SparsityPattern pattern_{{0, 0, 1, 1}, {0, 1, 0, 1}};
};

// 0 <= x <= 1 and x >= 2: no feasible point.
class InfeasibleProblem : public Nlp {
 public:
  int num_variables() const noexcept override { return 1; }
  int num_constraints() const noexcept override { return 1; }
  void VariableBounds(std::span<double> lo, std::span<double> hi) const override { lo[0] = 0, hi[0] = 1; }
  void ConstraintBounds(std::span<double> lo, std::span<double> hi) const override { lo[0] = 2, hi[0] = kInfinity; }
  void InitialPoint(std::span<double> x) const override { x[0] = 0.5; }
  double Objective(std::span<const double> x) override { return x[0] * x[0]; }
  void ObjectiveGradient(std::span<const double> x, std::span<double> g) override { g[0] = 2 * x[0]; }
  void Constraints(std::span<const double> x, std::span<double> g) override { g[0] = x[0]; }
  const SparsityPattern& JacobianStructure() const noexcept override { return pattern_; }
  void JacobianValues(std::span<const double>, std::span<double> v) override { v[0] = 1; }

 private:
  SparsityPattern pattern_{{0}, {0}};
};

// Throws from its objective after a few calls.
class ThrowingProblem : public MinNormProblem {
 public:
  double Objective(std::span<const double> x) override {
    if (++calls_ > 3) throw std::runtime_error("objective exploded");
    return MinNormProblem::Objective(x);
  }

 private:
  int calls_ = 0;
};

SolverSettings Ipopt(IpoptHessian h = IpoptHessian::kLimitedMemory) {
  SolverSettings s;
  s.backend = Backend::kIpopt;
  s.ipopt.hessian = h;
  return s;
}
SolverSettings IpoptSchur() {
  SolverSettings s = Ipopt();
  s.ipopt.kkt_solver = KktSolver::kSchurComplement;
  return s;
}
SolverSettings Nlopt(NloptAlgorithm a) {
  SolverSettings s;
  s.backend = Backend::kNlopt;
  s.nlopt.algorithm = a;
  return s;
}

// MMA stops a few 1e-9 outside the constraints on these problems: a looser re-check.
SolverSettings MmaSettings() {
  SolverSettings s = Nlopt(NloptAlgorithm::kMma);
  s.nlopt.constraint_tolerance = 1e-7;
  return s;
}

struct Case {
  const char* name;
  SolverSettings settings;
  double tolerance;
};

std::vector<Case> Cases() {
  return {{"ipopt-lbfgs", Ipopt(), 1e-6},
          {"ipopt-lbfgs-schur", IpoptSchur(), 1e-6},
          {"ipopt-fd-hessian", Ipopt(IpoptHessian::kFiniteDifference), 1e-6},
          {"nlopt-slsqp", Nlopt(NloptAlgorithm::kSlsqp), 1e-6},
          // MMA's separable approximations converge slowly along y, which only
          // a constraint's curvature fixes (1.6e-5 off on the max-min problem).
          {"nlopt-mma", MmaSettings(), 1e-4},
          // Derivative-free: a looser optimum for the same evaluation budget.
          {"nlopt-cobyla", Nlopt(NloptAlgorithm::kCobyla), 1e-4}};
}

TEST(Backends, ReachTheKnownMaxMinOptimum) {
  for (const Case& c : Cases()) {
    EpigraphProblem p;
    const SolveReport r = Solve(p, c.settings);
    EXPECT_EQ(r.status, SolveStatus::kSolved) << c.name << ": " << r.raw_message << " " << r.note;
    ASSERT_EQ(r.x.size(), 3u);
    EXPECT_NEAR(r.x[0], EpigraphProblem::XStar(), c.tolerance) << c.name;
    EXPECT_NEAR(r.x[1], 0.1, c.tolerance) << c.name;
    EXPECT_NEAR(r.x[2], 0.5 + EpigraphProblem::XStar(), c.tolerance) << c.name;
    EXPECT_LE(r.max_violation, 1e-8) << c.name;
    EXPECT_GT(r.evaluations, 0) << c.name;
  }
}

TEST(Backends, ReachTheKnownMinNormOptimumWithAnActiveBound) {
  for (const Case& c : Cases()) {
    MinNormProblem p;
    const SolveReport r = Solve(p, c.settings);
    EXPECT_EQ(r.status, SolveStatus::kSolved) << c.name << ": " << r.raw_message << " " << r.note;
    EXPECT_NEAR(r.x[0], 0.3, c.tolerance) << c.name;
    EXPECT_NEAR(r.x[1], 0.35, c.tolerance) << c.name;
    EXPECT_NEAR(r.objective, 0.2125, c.tolerance) << c.name;
  }
}

TEST(Backends, IpoptAndSlsqpAgreeToTheSixthDecimal) {
  EpigraphProblem a, b;
  const SolveReport ri = Solve(a, Ipopt()), rn = Solve(b, Nlopt(NloptAlgorithm::kSlsqp));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ri.x[i], rn.x[i], 1e-6) << "variable " << i;
}

TEST(Backends, AnInfeasibleProblemIsNeverReportedSolved) {
  for (const Case& c : Cases()) {
    InfeasibleProblem p;
    const SolveReport r = Solve(p, c.settings);
    EXPECT_NE(r.status, SolveStatus::kSolved) << c.name << ": " << r.raw_message;
    EXPECT_GT(r.max_violation, 0.5) << c.name;
    EXPECT_FALSE(r.raw_message.empty()) << c.name;
  }
  InfeasibleProblem p;
  EXPECT_EQ(Solve(p, Ipopt()).status, SolveStatus::kInfeasible);
}

TEST(Backends, AnExceptionInTheProblemIsAFailureWithItsMessage) {
  for (const Case& c : Cases()) {
    ThrowingProblem p;
    const SolveReport r = Solve(p, c.settings);
    EXPECT_EQ(r.status, SolveStatus::kFailed) << c.name;
    EXPECT_NE(r.raw_message.find("objective exploded"), std::string::npos) << c.name << ": " << r.raw_message;
  }
}

TEST(Backends, IterationLimitIsReported) {
  SolverSettings s = Ipopt();
  s.ipopt.max_iterations = 2;
  EpigraphProblem a;
  const SolveReport ri = Solve(a, s);
  EXPECT_EQ(ri.status, SolveStatus::kIterationLimit) << ri.raw_message;
  EXPECT_EQ(ri.raw_message, "Maximum_Iterations_Exceeded");
  s = Nlopt(NloptAlgorithm::kSlsqp);
  s.nlopt.max_evaluations = 2;
  EpigraphProblem b;
  const SolveReport rn = Solve(b, s);
  EXPECT_EQ(rn.status, SolveStatus::kIterationLimit) << rn.raw_message;
}

// The progress record: Ipopt's accepted iterates, from the start to the
// point it returns; NLopt's every evaluation, as many as it counted.
TEST(Backends, HistoryRunsFromTheStartToTheResult) {
  for (const Case& c : Cases()) {
    EpigraphProblem p;
    const SolveReport r = Solve(p, c.settings);
    ASSERT_FALSE(r.history.empty()) << c.name;
    std::vector<double> x0(3);
    p.InitialPoint(x0);
    EXPECT_EQ(r.history.front().x, x0) << c.name;
    for (std::size_t k = 1; k < r.history.size(); ++k)
      EXPECT_EQ(r.history[k].index, r.history[k - 1].index + 1) << c.name;
    for (const Iterate& it : r.history) {
      EXPECT_EQ(it.round, 1);
      EXPECT_DOUBLE_EQ(it.objective, p.Objective(it.x)) << c.name << " at " << it.index;
    }
    if (c.settings.backend == Backend::kIpopt) {
      EXPECT_EQ(r.history_unit, HistoryUnit::kIteration);
      EXPECT_EQ(r.history.front().index, 0);
      EXPECT_EQ(static_cast<int>(r.history.size()), r.iterations + 1) << c.name;
      // The last accepted iterate is the solution Ipopt hands back.
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.history.back().x[i], r.x[i], 1e-12) << c.name;
    } else {
      EXPECT_EQ(r.history_unit, HistoryUnit::kEvaluation);
      EXPECT_EQ(static_cast<int>(r.history.size()), r.evaluations) << c.name;
      EXPECT_EQ(r.history.front().index, 1);
    }
  }
}

TEST(NloptRecheck, ToleranceReachedCountsOnlyWithinTheConstraints) {
  std::string note;
  EXPECT_EQ(ClassifyNloptResult(4 /* NLOPT_XTOL_REACHED */, 0.0, 1e-9, &note), SolveStatus::kSolved);
  EXPECT_EQ(ClassifyNloptResult(3 /* NLOPT_FTOL_REACHED */, 5e-10, 1e-9, &note), SolveStatus::kSolved);
  EXPECT_TRUE(note.empty());
  EXPECT_EQ(ClassifyNloptResult(4, 1e-3, 1e-9, &note), SolveStatus::kStalled);
  EXPECT_NE(note.find("violates"), std::string::npos) << note;
  EXPECT_EQ(ClassifyNloptResult(3, 1e-3, 1e-9, nullptr), SolveStatus::kStalled);
  EXPECT_EQ(ClassifyNloptResult(1 /* NLOPT_SUCCESS */, 1e-3, 1e-9, nullptr), SolveStatus::kStalled);
  EXPECT_EQ(ClassifyNloptResult(5 /* NLOPT_MAXEVAL_REACHED */, 0.0, 1e-9, nullptr), SolveStatus::kIterationLimit);
  EXPECT_EQ(ClassifyNloptResult(-4 /* NLOPT_ROUNDOFF_LIMITED */, 0.0, 1e-9, nullptr), SolveStatus::kFailed);
  EXPECT_EQ(ClassifyNloptResult(-1 /* NLOPT_FAILURE */, 0.0, 1e-9, nullptr), SolveStatus::kFailed);
}

TEST(SolveStatus, NamesAreStable) {
  EXPECT_EQ(ToString(SolveStatus::kSolved), "solved");
  EXPECT_EQ(ToString(SolveStatus::kInfeasible), "infeasible");
  EXPECT_EQ(ToString(SolveStatus::kIterationLimit), "iteration_limit");
  EXPECT_EQ(ToString(SolveStatus::kStalled), "stalled");
  EXPECT_EQ(ToString(SolveStatus::kFailed), "failed");
  EXPECT_EQ(ToString(HistoryUnit::kIteration), "iteration");
  EXPECT_EQ(ToString(HistoryUnit::kEvaluation), "evaluation");
}

}  // namespace
}  // namespace bipedgen::optimize
