// One status for every backend, with the solver's own code and message kept
// beside it (ifopt/TOWR), and the settings each backend accepts.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/optimize/nlp.h>

namespace bipedgen::optimize {

enum class SolveStatus {
  kSolved,          // converged, and the point meets the constraints within the tolerance
  kInfeasible,      // the solver, or the problem's own check, found no feasible point
  kIterationLimit,  // stopped by the iteration, evaluation or time limit
  kStalled,         // stopped on a step or objective tolerance at a point that violates the constraints
  kFailed,          // any other failure (numerical trouble, invalid problem, exception)
};

// "solved", "infeasible", "iteration_limit", "stalled", "failed".
std::string_view ToString(SolveStatus s) noexcept;

// A point the solver reached, for the progress report.
struct Iterate {
  int index = 0;  // the iteration (or evaluation) number, counted on over working-set rounds
  int round = 1;  // the working-set round (working_set.h); 1 without one
  double objective = 0.0;
  std::vector<double> x;
};

// What SolveReport::history holds one entry per.
enum class HistoryUnit {
  kIteration,   // Ipopt: the accepted iterates; the first is the start (iteration 0)
  kEvaluation,  // NLopt: every objective evaluation (NLopt has no iterations to report)
};

// "iteration", "evaluation".
std::string_view ToString(HistoryUnit u) noexcept;

struct SolveReport {
  SolveStatus status = SolveStatus::kFailed;
  std::string solver;     // "ipopt", "nlopt"
  std::string algorithm;  // e.g. "interior point, limited-memory BFGS Hessian", "SLSQP"
  int raw_code = 0;       // the solver's return code, unchanged
  std::string raw_message;  // its name or message for that code
  std::string note;         // why status differs from what the raw code says, if it does
  int iterations = -1;      // -1: the solver does not report iterations (NLopt)
  int evaluations = 0;      // objective evaluations
  double seconds = 0.0;     // wall time of the solve
  std::vector<double> x;    // the final point
  double objective = 0.0;
  double max_violation = 0.0;  // MaxViolation at x
  HistoryUnit history_unit = HistoryUnit::kIteration;
  std::vector<Iterate> history;  // in the order the solver reached them
};

enum class Backend { kIpopt, kNlopt };

enum class IpoptHessian {
  kLimitedMemory,     // L-BFGS from the exact first derivatives (default)
  kFiniteDifference,  // NOT exact: central differences of the exact Lagrangian gradient
};

enum class KktSolver { kMumps, kSchurComplement };

struct IpoptSettings {
  IpoptHessian hessian = IpoptHessian::kLimitedMemory;
  int max_iterations = 1000;
  double tolerance = 1e-10;            // Ipopt's "tol" (scaled NLP error)
  double constraint_tolerance = 1e-8;  // "constr_viol_tol", and the final check [the rows' units]
  // MUMPS's fill-reducing ordering ("mumps_pivot_order"): 2 AMF, 3 SCOTCH;
  // and L-BFGS's low-rank part (extended_low_rank): false, Sherman-Morrison
  // (Ipopt's default: 2 x 6 more solves with the factor per iteration), true,
  // "extended" (limited_memory_aug_solver: the low-rank vectors as extra rows
  // of the factorized system). Unset: SolveSway chooses per problem (AMF and
  // Sherman-Morrison for the sway alone, SCOTCH and extended for the 2-D
  // balance, whose KKT system of thousands of rows over banded offset columns
  // each makes about twice as fast: docs/benchmarks.md); Solve on its own
  // takes 2 and false.
  std::optional<int> mumps_pivot_order = std::nullopt;
  std::optional<bool> extended_low_rank = std::nullopt;
  // The KKT systems' solver: MUMPS, or condensed onto the variables
  // (schur_kkt_solver.h) for problems of few variables and many rows. Unset:
  // SolveSway chooses (the Schur complement for the 2-D balance); Solve on its
  // own takes MUMPS.
  std::optional<KktSolver> kkt_solver = std::nullopt;
  // Ipopt's "obj_scaling_factor". Unset: SolveSway chooses (1, and 100 for
  // the 2-D balance's max-margin objective, a margin in metres of about 0.01:
  // at about 1 the barrier's terms and the objective are of one size, and the
  // main job takes 36 iterations instead of 42, 32 cycles of it 43 instead of
  // 204); Solve on its own takes 1.
  std::optional<double> objective_scaling = std::nullopt;
};

enum class NloptAlgorithm { kSlsqp, kMma, kCobyla };

struct NloptSettings {
  NloptAlgorithm algorithm = NloptAlgorithm::kSlsqp;
  int max_evaluations = 5000;
  double xtol_rel = 1e-12, ftol_rel = 1e-14;
  // Passed to NLopt with each row; a "tolerance reached" is re-checked against it.
  // 10 nm in the polygon rows: far below any margin that matters.
  double constraint_tolerance = 1e-8;
};

struct SolverSettings {
  Backend backend = Backend::kIpopt;
  IpoptSettings ipopt;
  NloptSettings nlopt;
};

// The constraint tolerance of the chosen backend [the constraints' units].
double ConstraintTolerance(const SolverSettings& s) noexcept;

// For the adapters: report.objective and report.max_violation at report.x.
// False (both set to infinity, error set) if the problem throws.
bool EvaluateFinal(Nlp& nlp, SolveReport& report, std::string& error) noexcept;

// Dispatches to SolveWithIpopt or SolveWithNlopt.
SolveReport Solve(Nlp& nlp, const SolverSettings& settings);

}  // namespace bipedgen::optimize
