#include <bipedgen/optimize/solve_status.h>

#include <exception>

#include <bipedgen/optimize/ipopt_backend.h>
#include <bipedgen/optimize/nlopt_backend.h>

namespace bipedgen::optimize {

std::string_view ToString(SolveStatus s) noexcept {
  switch (s) {
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kIterationLimit: return "iteration_limit";
    case SolveStatus::kStalled: return "stalled";
    case SolveStatus::kFailed: return "failed";
  }
  return "failed";
}

std::string_view ToString(HistoryUnit u) noexcept {
  return u == HistoryUnit::kIteration ? "iteration" : "evaluation";
}

double ConstraintTolerance(const SolverSettings& s) noexcept {
  return s.backend == Backend::kIpopt ? s.ipopt.constraint_tolerance : s.nlopt.constraint_tolerance;
}

bool EvaluateFinal(Nlp& nlp, SolveReport& report, std::string& error) noexcept {
  try {
    report.objective = nlp.Objective(report.x);
    report.max_violation = MaxViolation(nlp, report.x);
    return true;
  } catch (const std::exception& e) {
    report.objective = report.max_violation = kInfinity;
    if (error.empty()) error = e.what();
    return false;
  }
}

SolveReport Solve(Nlp& nlp, const SolverSettings& settings) {
  switch (settings.backend) {
    case Backend::kIpopt: return SolveWithIpopt(nlp, settings.ipopt);
    case Backend::kNlopt: return SolveWithNlopt(nlp, settings.nlopt);
  }
  return SolveWithIpopt(nlp, settings.ipopt);
}

}  // namespace bipedgen::optimize
