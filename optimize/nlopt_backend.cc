#include <bipedgen/optimize/nlopt_backend.h>

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

namespace bipedgen::optimize {
namespace {

// One NLopt constraint row c(x) = sign * (g_row(x) - bound) (<= 0 or == 0).
struct Row {
  int row = 0;
  double sign = 1.0, bound = 0.0;
};

struct Context {
  Nlp* nlp = nullptr;
  nlopt_opt opt = nullptr;
  std::vector<Row> inequalities, equalities;
  std::vector<double> g, jac;
  std::string error;
  int evaluations = 0;
  std::vector<Iterate> history;  // every evaluation of the objective
};

// An exception must not unwind through NLopt's C frames: stop it instead.
template <class F>
void Guard(Context& c, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    if (c.error.empty()) c.error = e.what();
    nlopt_force_stop(c.opt);
  }
}

double ObjectiveCallback(unsigned n, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  ++c.evaluations;
  double f = HUGE_VAL;
  Guard(c, [&] {
    const std::span<const double> xs(x, n);
    f = c.nlp->Objective(xs);
    if (grad != nullptr) c.nlp->ObjectiveGradient(xs, {grad, n});
    c.history.push_back({.index = c.evaluations, .objective = f, .x = {x, x + n}});
  });
  return f;
}

void RowsCallback(const std::vector<Row>& rows, Context& c, unsigned m, double* result, unsigned n,
                  const double* x, double* grad) {
  Guard(c, [&] {
    const std::span<const double> xs(x, n);
    c.nlp->Constraints(xs, c.g);
    for (unsigned i = 0; i < m; ++i) result[i] = rows[i].sign * (c.g[rows[i].row] - rows[i].bound);
    if (grad == nullptr) return;
    // Dense m x n for NLopt; the problem's Jacobian is sparse. Map each
    // problem row to the NLopt rows built from it (at most two).
    std::fill(grad, grad + std::size_t(m) * n, 0.0);
    const SparsityPattern& p = c.nlp->JacobianStructure();
    c.jac.resize(p.size());
    c.nlp->JacobianValues(xs, c.jac);
    // rows are sorted by problem row (built in order), so find each entry's NLopt rows by binary search.
    for (int k = 0; k < p.size(); ++k) {
      auto it = std::lower_bound(rows.begin(), rows.end(), p.rows[k],
                                 [](const Row& r, int row) { return r.row < row; });
      for (; it != rows.end() && it->row == p.rows[k]; ++it)
        grad[std::size_t(it - rows.begin()) * n + p.cols[k]] += it->sign * c.jac[k];
    }
  });
}

void InequalityCallback(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  RowsCallback(c.inequalities, c, m, result, n, x, grad);
}
void EqualityCallback(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  RowsCallback(c.equalities, c, m, result, n, x, grad);
}

struct AlgorithmInfo {
  nlopt_algorithm id;
  const char* name;
};
AlgorithmInfo Info(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kSlsqp: return {NLOPT_LD_SLSQP, "SLSQP (gradient-based)"};
    case NloptAlgorithm::kMma: return {NLOPT_LD_MMA, "MMA (gradient-based)"};
    case NloptAlgorithm::kCobyla: return {NLOPT_LN_COBYLA, "COBYLA (derivative-free)"};
  }
  return {NLOPT_LD_SLSQP, "SLSQP (gradient-based)"};
}

}  // namespace

SolveStatus ClassifyNloptResult(int code, double max_violation, double tolerance, std::string* note) {
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      if (max_violation <= tolerance) return SolveStatus::kSolved;
      if (note != nullptr)
        *note = fmt::format(
            "NLopt stopped on a tolerance at a point that violates the constraints by {:.3g} (tolerance {:.3g})",
            max_violation, tolerance);
      return SolveStatus::kStalled;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED:
      return SolveStatus::kIterationLimit;
    default:
      return SolveStatus::kFailed;
  }
}

SolveReport SolveWithNlopt(Nlp& nlp, const NloptSettings& settings) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const AlgorithmInfo info = Info(settings.algorithm);
  SolveReport r;
  r.solver = "nlopt";
  r.algorithm = info.name;
  const auto start = std::chrono::steady_clock::now();

  Context c;
  c.nlp = &nlp;
  c.g.resize(m);
  std::vector<double> lo(n), hi(n), glo(m), ghi(m), x(n);
  nlp.VariableBounds(lo, hi);
  nlp.ConstraintBounds(glo, ghi);
  nlp.InitialPoint(x);
  for (int i = 0; i < m; ++i) {
    if (glo[i] == ghi[i]) {
      c.equalities.push_back({i, 1.0, glo[i]});
      continue;
    }
    if (std::isfinite(glo[i])) c.inequalities.push_back({i, -1.0, glo[i]});
    if (std::isfinite(ghi[i])) c.inequalities.push_back({i, 1.0, ghi[i]});
  }

  c.opt = nlopt_create(info.id, static_cast<unsigned>(n));
  nlopt_opt opt = c.opt;
  // NLopt takes +-HUGE_VAL for a missing bound, which is what kInfinity is.
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, ObjectiveCallback, &c);
  const std::vector<double> tol_in(c.inequalities.size(), settings.constraint_tolerance);
  const std::vector<double> tol_eq(c.equalities.size(), settings.constraint_tolerance);
  if (!c.inequalities.empty())
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(c.inequalities.size()), InequalityCallback, &c,
                                     tol_in.data());
  if (!c.equalities.empty())
    nlopt_add_equality_mconstraint(opt, static_cast<unsigned>(c.equalities.size()), EqualityCallback, &c,
                                   tol_eq.data());
  nlopt_set_xtol_rel(opt, settings.xtol_rel);
  nlopt_set_ftol_rel(opt, settings.ftol_rel);
  nlopt_set_maxeval(opt, settings.max_evaluations);
  if (settings.algorithm == NloptAlgorithm::kCobyla) {
    // COBYLA's first simplex: a tenth of each variable's size (or of its
    // bounded range), so the margin in metres and the phase in radians both move.
    std::vector<double> step(n);
    for (int i = 0; i < n; ++i) {
      double s = std::max(1e-3, 0.1 * std::abs(x[i]));
      if (std::isfinite(lo[i]) && std::isfinite(hi[i]) && hi[i] > lo[i]) s = std::min(s, 0.1 * (hi[i] - lo[i]));
      step[i] = s;
    }
    nlopt_set_initial_step(opt, step.data());
  }

  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt, x.data(), &f);
  r.raw_code = static_cast<int>(code);
  r.raw_message = nlopt_result_to_string(code);
  if (const char* msg = nlopt_get_errmsg(opt); msg != nullptr && *msg) r.raw_message += std::string(": ") + msg;
  r.evaluations = c.evaluations;
  r.history_unit = HistoryUnit::kEvaluation;
  r.history = std::move(c.history);
  nlopt_destroy(opt);

  r.x = x;
  EvaluateFinal(nlp, r, c.error);
  if (!c.error.empty()) r.raw_message += ": " + c.error;
  r.status = c.error.empty() ? ClassifyNloptResult(code, r.max_violation, settings.constraint_tolerance, &r.note)
                             : SolveStatus::kFailed;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace bipedgen::optimize
