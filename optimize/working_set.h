// Constraint generation over any Nlp: solve with a working set of its rows,
// check every row at the solution, add the violated ones, solve again from
// there, until no row outside the set is violated. The answer is then a KKT
// point of the whole problem (the rows left out are inactive: zero
// multipliers). The sway problem has four rows per sample of which a handful
// are ever active; the solvers' per-iteration cost grows with the rows they
// see (Ipopt's linear algebra above all), not with the rows that matter.
#pragma once

#include <span>
#include <vector>

#include <bipedgen/optimize/nlp.h>
#include <bipedgen/optimize/solve_status.h>

namespace bipedgen::optimize {

// The problem restricted to some of its rows, started at x0. base must
// outlive it.
class RowSubset final : public Nlp {
 public:
  RowSubset(Nlp& base, std::vector<int> rows, std::vector<double> x0);

  int num_variables() const noexcept override { return base_.num_variables(); }
  int num_constraints() const noexcept override { return static_cast<int>(rows_.size()); }
  void VariableBounds(std::span<double> lower, std::span<double> upper) const override;
  void ConstraintBounds(std::span<double> lower, std::span<double> upper) const override;
  void InitialPoint(std::span<double> x) const override;
  double Objective(std::span<const double> x) override { return base_.Objective(x); }
  void ObjectiveGradient(std::span<const double> x, std::span<double> g) override { base_.ObjectiveGradient(x, g); }
  void Constraints(std::span<const double> x, std::span<double> g) override;
  const SparsityPattern& JacobianStructure() const noexcept override { return pattern_; }
  void JacobianValues(std::span<const double> x, std::span<double> values) override;
  std::string VariableName(int i) const override { return base_.VariableName(i); }

 private:
  Nlp& base_;
  std::vector<int> rows_;     // base rows, increasing
  std::vector<int> entries_;  // base Jacobian entries kept, in order
  SparsityPattern pattern_;
  std::vector<double> x0_, lower_, upper_;
};

struct WorkingSetReport {
  int rounds = 0;
  int rows = 0;  // in the final working set
};

// Solves nlp through RowSubset rounds, starting from initial_rows (any order;
// duplicates ignored). A row counts as violated beyond ConstraintTolerance.
// The report sums iterations, evaluations and time over the rounds, joins
// their histories (numbered on, each entry with its round), and gives
// the last round's raw code and message; max_violation and objective are the
// whole problem's. A round that does not solve ends the loop with its status;
// max_rounds without settling: kStalled.
SolveReport SolveWithWorkingSet(Nlp& nlp, const SolverSettings& settings, std::span<const int> initial_rows,
                                WorkingSetReport* info = nullptr, int max_rounds = 20);

}  // namespace bipedgen::optimize
