#include <bipedgen/optimize/working_set.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace bipedgen::optimize {

RowSubset::RowSubset(Nlp& base, std::vector<int> rows, std::vector<double> x0)
    : base_(base), rows_(std::move(rows)), x0_(std::move(x0)) {
  std::sort(rows_.begin(), rows_.end());
  rows_.erase(std::unique(rows_.begin(), rows_.end()), rows_.end());
  const int m = base.num_constraints();
  std::vector<int> index(m, -1);
  for (std::size_t i = 0; i < rows_.size(); ++i) index[rows_[i]] = static_cast<int>(i);
  const SparsityPattern& p = base.JacobianStructure();
  for (int k = 0; k < p.size(); ++k)
    if (const int r = index[p.rows[k]]; r >= 0) {
      entries_.push_back(k);
      pattern_.rows.push_back(r);
      pattern_.cols.push_back(p.cols[k]);
    }
  lower_.resize(m);
  upper_.resize(m);
  base.ConstraintBounds(lower_, upper_);
}

void RowSubset::VariableBounds(std::span<double> lower, std::span<double> upper) const {
  base_.VariableBounds(lower, upper);
}

void RowSubset::ConstraintBounds(std::span<double> lower, std::span<double> upper) const {
  for (std::size_t i = 0; i < rows_.size(); ++i) lower[i] = lower_[rows_[i]], upper[i] = upper_[rows_[i]];
}

void RowSubset::InitialPoint(std::span<double> x) const { std::copy(x0_.begin(), x0_.end(), x.begin()); }

void RowSubset::Constraints(std::span<const double> x, std::span<double> g) { base_.ConstraintsOfRows(x, rows_, g); }

void RowSubset::JacobianValues(std::span<const double> x, std::span<double> values) {
  // The kept entries are the base's entries of rows_, in the base's order.
  base_.JacobianValuesOfRows(x, rows_, values);
}

namespace {

// A round's history after the earlier rounds': numbered on from them. A
// later round starts where the last one ended (Ipopt's iteration 0 of it is
// the same point, with more rows): that repeat is left out.
void AppendRound(SolveReport& r, int round, std::vector<Iterate>& history) {
  const int offset = history.empty() ? 0 : history.back().index;
  for (Iterate& it : r.history) {
    if (round > 1 && r.history_unit == HistoryUnit::kIteration && it.index == 0) continue;
    it.index += offset;
    it.round = round;
    history.push_back(std::move(it));
  }
}

}  // namespace

SolveReport SolveWithWorkingSet(Nlp& nlp, const SolverSettings& settings, std::span<const int> initial_rows,
                                WorkingSetReport* info, int max_rounds) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const double tol = ConstraintTolerance(settings);
  std::vector<int> rows(initial_rows.begin(), initial_rows.end());
  std::vector<char> in(m, 0);
  for (int r : rows) in[r] = 1;
  std::vector<double> x(n), g(m), lo(m), hi(m);
  nlp.InitialPoint(x);
  nlp.ConstraintBounds(lo, hi);

  SolveReport total;
  std::vector<Iterate> history;
  int iterations = 0, evaluations = 0, round = 0;
  double seconds = 0;
  bool settled = false;
  while (round < max_rounds) {
    ++round;
    RowSubset sub(nlp, rows, x);
    SolveReport r = Solve(sub, settings);
    AppendRound(r, round, history);
    if (r.iterations >= 0) iterations += r.iterations;
    evaluations += r.evaluations;
    seconds += r.seconds;
    x = r.x;
    total = std::move(r);
    if (total.status != SolveStatus::kSolved) break;
    nlp.Constraints(x, g);
    int added = 0;
    for (int i = 0; i < m; ++i)
      if (!in[i] && (!(g[i] >= lo[i] - tol) || !(g[i] <= hi[i] + tol))) {
        in[i] = 1;
        rows.push_back(i);
        ++added;
      }
    if (added == 0) {
      settled = true;
      break;
    }
  }
  if (total.iterations >= 0) total.iterations = iterations;
  total.evaluations = evaluations;
  total.seconds = seconds;
  total.history = std::move(history);
  std::string error;
  EvaluateFinal(nlp, total, error);
  if (!error.empty()) {
    total.status = SolveStatus::kFailed;
    total.raw_message += ": " + error;
  } else if (total.status == SolveStatus::kSolved && !settled) {
    total.status = SolveStatus::kStalled;
    total.note = fmt::format("the working set did not settle in {} rounds", max_rounds);
  }
  if (info != nullptr) *info = {round, static_cast<int>(rows.size())};
  return total;
}

}  // namespace bipedgen::optimize
