#include <bipedgen/optimize/ipopt_backend.h>
#include <bipedgen/optimize/schur_kkt_solver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

// Ipopt 3.11's headers are not warning-clean under -Wextra -Wpedantic.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wdeprecated-copy"
#include "IpIpoptApplication.hpp"
#include "IpIpoptCalculatedQuantities.hpp"
#include "IpIpoptData.hpp"
#include "IpOrigIpoptNLP.hpp"
#include "IpSolveStatistics.hpp"
#include "IpTNLP.hpp"
#include "IpTNLPAdapter.hpp"
#pragma GCC diagnostic pop

namespace bipedgen::optimize {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's default nlp_lower/upper_bound_inf: beyond +-1e19 a bound is absent.
constexpr double kIpoptInfinity = 1e20;

double ToIpopt(double bound) { return std::isinf(bound) ? std::copysign(kIpoptInfinity, bound) : bound; }

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

class TnlpAdapter final : public Ipopt::TNLP {
 public:
  TnlpAdapter(Nlp& nlp, bool fd_hessian)
      : nlp_(nlp), fd_hessian_(fd_hessian), n_(nlp.num_variables()), m_(nlp.num_constraints()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    nnz_jac_g = nlp_.JacobianStructure().size();
    nnz_h_lag = fd_hessian_ ? n_ * (n_ + 1) / 2 : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    return Guard([&] {
      nlp_.VariableBounds({x_l, std::size_t(n_)}, {x_u, std::size_t(n_)});
      nlp_.ConstraintBounds({g_l, std::size_t(m_)}, {g_u, std::size_t(m_)});
      for (int i = 0; i < n_; ++i) x_l[i] = ToIpopt(x_l[i]), x_u[i] = ToIpopt(x_u[i]);
      for (int i = 0; i < m_; ++i) g_l[i] = ToIpopt(g_l[i]), g_u[i] = ToIpopt(g_u[i]);
    });
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda) return false;  // no multiplier warm start
    return !init_x || Guard([&] { nlp_.InitialPoint({x, std::size_t(n_)}); });
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    ++evaluations_;
    return Guard([&] { f = nlp_.Objective(X(x)); }) && std::isfinite(f);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    return Guard([&] { nlp_.ObjectiveGradient(X(x), {grad, std::size_t(n_)}); });
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return Guard([&] { nlp_.Constraints(X(x), {g, std::size_t(m_)}); });
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* rows, Index* cols, Number* values) override {
    return Guard([&] {
      if (values == nullptr) {
        const SparsityPattern& p = nlp_.JacobianStructure();
        std::copy(p.rows.begin(), p.rows.end(), rows);
        std::copy(p.cols.begin(), p.cols.end(), cols);
      } else {
        nlp_.JacobianValues(X(x), {values, std::size_t(nele)});
      }
    });
  }

  // Not an exact Hessian: central differences of the exact gradient of the
  // Lagrangian, symmetrised; the lower triangle, dense (n is small).
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    if (!fd_hessian_) return false;
    return Guard([&] {
      if (values == nullptr) {
        int k = 0;
        for (int i = 0; i < n_; ++i)
          for (int j = 0; j <= i; ++j) rows[k] = i, cols[k] = j, ++k;
        return;
      }
      std::vector<double> xp(x, x + n_), gp(n_), gm(n_), h(std::size_t(n_) * n_);
      for (int j = 0; j < n_; ++j) {
        const double step = 1e-5 * std::max(1.0, std::abs(x[j]));
        xp[j] = x[j] + step;
        LagrangianGradient(xp, obj_factor, lambda, gp);
        xp[j] = x[j] - step;
        LagrangianGradient(xp, obj_factor, lambda, gm);
        xp[j] = x[j];
        for (int i = 0; i < n_; ++i) h[std::size_t(i) * n_ + j] = (gp[i] - gm[i]) / (2.0 * step);
      }
      int k = 0;
      for (int i = 0; i < n_; ++i)
        for (int j = 0; j <= i; ++j) values[k++] = 0.5 * (h[std::size_t(i) * n_ + j] + h[std::size_t(j) * n_ + i]);
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number f, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n_);
    f_ = f;
  }

  // The accepted iterate, in the problem's own variables. Ipopt 3.11 has no
  // TNLP::get_curr_iterate: its TNLPAdapter maps the internal vector back
  // (ResortX). In the restoration phase the NLP is a different one and the
  // iterate is not a point of this problem: not recorded.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    if (mode != Ipopt::RegularMode || ip_data == nullptr || ip_cq == nullptr) return true;
    auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(ip_cq->GetIpoptNLP()));
    auto* adapter = orig == nullptr ? nullptr : dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp()));
    if (adapter == nullptr) return true;
    Iterate it{.index = iter, .objective = obj_value, .x = std::vector<double>(n_)};
    adapter->ResortX(*ip_data->curr()->x(), it.x.data());
    history_.push_back(std::move(it));
    return true;
  }

  const std::vector<double>& x() const noexcept { return x_; }
  std::vector<Iterate>& history() noexcept { return history_; }
  double f() const noexcept { return f_; }
  int evaluations() const noexcept { return evaluations_; }
  const std::string& error() const noexcept { return error_; }

 private:
  std::span<const double> X(const Number* x) const { return {x, std::size_t(n_)}; }

  // An exception must not cross Ipopt's C++ frames: report failure instead.
  template <class F>
  bool Guard(F&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      if (error_.empty()) error_ = e.what();
      return false;
    }
  }

  void LagrangianGradient(std::span<const double> x, double obj_factor, const Number* lambda, std::vector<double>& g) {
    nlp_.ObjectiveGradient(x, g);
    for (double& v : g) v *= obj_factor;
    const SparsityPattern& p = nlp_.JacobianStructure();
    jac_.resize(p.size());
    nlp_.JacobianValues(x, jac_);
    for (int k = 0; k < p.size(); ++k) g[p.cols[k]] += lambda[p.rows[k]] * jac_[k];
  }

  Nlp& nlp_;
  bool fd_hessian_;
  int n_, m_;
  int evaluations_ = 0;
  std::vector<double> x_, jac_;
  std::vector<Iterate> history_;
  double f_ = 0.0;
  std::string error_;
};

}  // namespace

SolveReport SolveWithIpopt(Nlp& nlp, const IpoptSettings& settings) {
  const bool fd = settings.hessian == IpoptHessian::kFiniteDifference;
  SolveReport r;
  r.solver = "ipopt";
  const bool schur = settings.kkt_solver.value_or(KktSolver::kMumps) == KktSolver::kSchurComplement;
  r.algorithm = std::string(fd ? "interior point, Hessian by finite differences of the exact gradient (not exact)"
                               : "interior point, limited-memory BFGS Hessian") +
                (schur ? ", KKT systems by their Schur complement on the variables" : ", KKT systems by MUMPS");
  const auto start = std::chrono::steady_clock::now();

  Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(nlp, fd);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");  // no banner
  o.SetStringValue("print_user_options", "no");
  o.SetStringValue("hessian_approximation", fd ? "exact" : "limited-memory");
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetNumericValue("tol", settings.tolerance);
  o.SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
  // Measured on the sway problem (bench/optimize_bench.cc): the adaptive
  // barrier with the probing oracle needs fewer linear solves than the
  // quality-function oracle, and a small MUMPS workspace (Ipopt enlarges it
  // when MUMPS asks) saves most of the per-solve allocation.
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetStringValue("mu_oracle", "probing");
  o.SetIntegerValue("mumps_mem_percent", 5);
  // MUMPS's automatic choice of fill-reducing ordering (7) made the 2-D
  // balance's solve 1.7 times slower than AMF (2): 1.42 s against 0.83 s on
  // the default walk, the same 39 iterations. The lateral problem's results
  // are the same byte for byte (its ordering was AMF already; AMD, 0, changes
  // them in the 16th digit).
  // The 2-D balance's larger system: SCOTCH (3) and the extended low-rank
  // system, which SolveSway sets there (IpoptSettings; docs/benchmarks.md).
  o.SetIntegerValue("mumps_pivot_order", settings.mumps_pivot_order.value_or(2));
  if (settings.extended_low_rank.value_or(false)) o.SetStringValue("limited_memory_aug_solver", "extended");
  o.SetNumericValue("obj_scaling_factor", settings.objective_scaling.value_or(1.0));
  if (schur) {
    RegisterSchurKktSolver();  // as "ma27", through Ipopt's HSL loader
    o.SetStringValue("linear_solver", "ma27");
    o.SetStringValue("linear_system_scaling", "none");  // MC19 is HSL's, not here
  }
  // Ipopt relaxes every bound by this (relative) before solving; keep it below
  // the tolerance the result is checked against.
  o.SetNumericValue("bound_relax_factor", 0.1 * settings.constraint_tolerance);
  // An empty option stream: a stray ipopt.opt in the working folder must not change the solve.
  std::istringstream no_options;
  Ipopt::ApplicationReturnStatus status = app->Initialize(no_options);
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(tnlp);

  r.raw_code = static_cast<int>(status);
  r.raw_message = StatusName(status);
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
    r.iterations = stats->IterationCount();
  r.evaluations = tnlp->evaluations();
  r.history_unit = HistoryUnit::kIteration;
  r.history = std::move(tnlp->history());
  r.x = tnlp->x();
  if (r.x.empty()) {  // Ipopt stopped before finalize_solution: report the start
    r.x.resize(nlp.num_variables());
    nlp.InitialPoint(r.x);
  }
  std::string error = tnlp->error();
  EvaluateFinal(nlp, r, error);
  if (!error.empty()) r.raw_message += ": " + error;
  const bool feasible = r.max_violation <= settings.constraint_tolerance;
  switch (error.empty() ? status : Ipopt::NonIpopt_Exception_Thrown) {
    case Ipopt::Solve_Succeeded:
      r.status = SolveStatus::kSolved;
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      r.status = feasible ? SolveStatus::kSolved : SolveStatus::kStalled;
      if (!feasible) r.note = "acceptable level reached at a point that violates the constraints";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r.status = SolveStatus::kInfeasible;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      r.status = SolveStatus::kIterationLimit;
      break;
    default:
      r.status = SolveStatus::kFailed;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace bipedgen::optimize
