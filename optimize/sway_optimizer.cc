#include "optimize/sway_optimizer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "optimize/working_set.h"

namespace bipedgen::optimize {
namespace {

// What binds near a worst sample of a problem with the body offset: the rows
// other than the polygon's within two samples that sit on a bound (g, lo, hi:
// the rows' values and bounds at x), and the offset's coefficients there at
// the room's bound.
std::string LimitedBy(const runtime::GaitPlan& plan, const SwayProblem& problem, std::span<const double> x,
                      std::span<const double> g, std::span<const double> lo, std::span<const double> hi, int sample) {
  const int m = problem.num_constraints();
  std::vector<std::string> found;
  const auto add = [&found](std::string s) {
    if (std::find(found.begin(), found.end(), s) == found.end()) found.push_back(std::move(s));
  };
  const auto symbol = [](int j) { return fmt::format("th{}{}", j < 6 ? "L" : "R", j % 6 + 1); };
  for (int r = 0; r < m; ++r) {
    const RowInfo& info = problem.rows()[r];
    if (std::abs(info.sample - sample) > 2) continue;
    const double slack = std::min(g[r] - lo[r], hi[r] - g[r]), tol = 1e-6 * (1.0 + std::abs(g[r]));
    if (slack > tol) continue;
    switch (info.kind) {
      case RowKind::kJointLimit: add(symbol(info.joint) + " at its limit"); break;
      case RowKind::kJointSpeed: add(symbol(info.joint) + " at the drive speed"); break;
      case RowKind::kRollLimit: add("the sway at the roll limit"); break;
      case RowKind::kSpeedLimit: add("the sway at the drive speed"); break;
      default: break;
    }
  }
  const runtime::OffsetSpline b = problem.OffsetAt(x);
  const runtime::OffsetSpline::Basis B = b.BasisAt(plan.t[sample]);
  for (int e = 0; e < 4; ++e)
    if (std::abs(b.coefficients()[B.first + e]) >= plan.offset_room * (1.0 - 1e-6)) add("the body offset at its room");
  if (found.empty()) return "the support polygon";
  std::string s = found.front();
  for (std::size_t i = 1; i < found.size(); ++i) s += ", " + found[i];
  return s;
}

// With the body offset free from the first iterate, the solver can trade the
// sway away for offsets and stall at no sway (seen on the default walk:
// -1.5 mm): the sway starts from the lateral problem's optimum instead.
SwayProblemOptions StartFromLateral(const runtime::GaitPlan& plan, const SwayProblemOptions& options,
                                    const SolverSettings& solver, int worst_count, bool working_set);

SwaySolution SolveOnce(const runtime::GaitPlan& plan, SwayProblem& problem, const SolverSettings& solver,
                       int worst_count, bool working_set, bool history) {
  SwaySolution s;
  SolveReport report;
  if (working_set) {
    std::vector<double> x0(problem.num_variables());
    problem.InitialPoint(x0);
    WorkingSetReport ws;
    report = SolveWithWorkingSet(problem, solver, problem.CandidateRows(x0), &ws);
    s.working_set_rounds = ws.rounds;
    s.working_set_rows = ws.rows;
  } else {
    report = Solve(problem, solver);
  }
  std::vector<double> margins(plan.t.size());
  if (history)
    for (const Iterate& it : report.history) {
      const runtime::SwayParameters sway = problem.SwayAt(it.x);
      problem.SampleMargins(it.x, margins);
      s.history.push_back({it.index, it.round, it.objective, sway.amplitude, sway.phase,
                           *std::min_element(margins.begin(), margins.end())});
    }
  s.sway = problem.SwayAt(report.x);
  s.offset = problem.OffsetAt(report.x);
  problem.SampleMargins(report.x, margins);
  s.margin = *std::min_element(margins.begin(), margins.end());
  s.worst = WorstSamples(plan, margins, worst_count);
  if (problem.num_offsets() > 0) {
    const int m = problem.num_constraints();
    std::vector<double> g(m), lo(m), hi(m);
    problem.Constraints(report.x, g);
    problem.ConstraintBounds(lo, hi);
    for (WorstSample& w : s.worst) w.limited_by = LimitedBy(plan, problem, report.x, g, lo, hi, w.index);
  }
  s.variables = problem.num_variables();
  s.constraints = problem.num_constraints();
  s.jacobian_nonzeros = problem.JacobianStructure().size();
  s.report = std::move(report);
  return s;
}

}  // namespace

std::vector<WorstSample> WorstSamples(const runtime::GaitPlan& plan, std::span<const double> margin, int count) {
  std::vector<WorstSample> w;
  const int n = static_cast<int>(margin.size());
  for (int i = 0; i < n; ++i) {
    // A plateau counts once: its first sample.
    const bool left_ok = i == 0 || margin[i] < margin[i - 1];
    const bool right_ok = i == n - 1 || margin[i] <= margin[i + 1];
    if (!left_ok || !right_ok) continue;
    const runtime::PhaseSample& ph = plan.phases.samples[i];
    w.push_back({i, plan.t[i], margin[i], ph.double_support(), static_cast<int>(ph.support), {}});
  }
  std::stable_sort(w.begin(), w.end(), [](const WorstSample& a, const WorstSample& b) { return a.margin < b.margin; });
  if (static_cast<int>(w.size()) > count) w.resize(std::max(0, count));
  return w;
}

SwaySolution SolveSway(const runtime::GaitPlan& plan, const SwayProblemOptions& options, const SolverSettings& solver,
                       int worst_count, bool working_set, bool history) {
  if (options.objective == SwayObjective::kMinAmplitude && options.offset_spacing > 0.0) {
    // With the body offset the max-margin phase is the slow solve (its
    // epigraph rows all active at once): solve the closest motion directly
    // from the lateral start, and only when that finds nothing ask how large
    // a margin is reachable at all.
    SwayProblem problem(plan, StartFromLateral(plan, options, solver, worst_count, working_set));
    SwaySolution s = SolveOnce(plan, problem, solver, worst_count, working_set, history);
    if (s.report.status == SolveStatus::kSolved) return s;
    SwayProblemOptions first = options;
    first.objective = SwayObjective::kMaxMargin;
    SwaySolution best = SolveSway(plan, first, solver, worst_count, working_set, history);
    best.feasibility = best.report;
    if (best.report.status == SolveStatus::kSolved || best.report.status == SolveStatus::kInfeasible) {
      best.report.status = SolveStatus::kInfeasible;
      best.report.note = fmt::format(
          "the closest motion was not found ({}); the largest margin any sway and offset reach is {:+.2f} mm, "
          "below the required {:.2f} mm or not reached from this start",
          ToString(s.report.status), best.margin * 1e3, options.required_margin * 1e3);
    }
    return best;
  }
  if (options.objective == SwayObjective::kMinAmplitude) {
    // Phase one: the largest margin reachable. Below the required margin the
    // problem has no solution (up to local optimality: the max-margin problem
    // is always feasible, so this verdict does not rest on a solver's
    // infeasibility detection); above it, its optimum is a feasible start.
    SwayProblemOptions first = options;
    first.objective = SwayObjective::kMaxMargin;
    SwaySolution best = SolveSway(plan, first, solver, worst_count, working_set, history);
    if (best.report.status != SolveStatus::kSolved) {
      best.feasibility = best.report;
      return best;
    }
    if (best.margin < options.required_margin - ConstraintTolerance(solver)) {
      best.feasibility = best.report;
      best.report.status = SolveStatus::kInfeasible;
      best.report.note = fmt::format(
          "the largest margin any sway reaches is {:+.2f} mm, below the required {:.2f} mm", best.margin * 1e3,
          options.required_margin * 1e3);
      return best;
    }
    SwayProblemOptions second = options;
    second.start_amplitude = best.sway.amplitude;
    second.start_phase = best.sway.phase;
    second.start_offset.assign(best.offset.coefficients().begin(), best.offset.coefficients().end());
    SwayProblem problem(plan, second);
    SwaySolution s = SolveOnce(plan, problem, solver, worst_count, working_set, history);
    s.feasibility = best.report;
    return s;
  }

  SwayProblem problem(plan, StartFromLateral(plan, options, solver, worst_count, working_set));
  SwaySolution s = SolveOnce(plan, problem, solver, worst_count, working_set, history);
  if (s.report.status == SolveStatus::kSolved && s.margin < 0.0) {
    s.report.status = SolveStatus::kInfeasible;
    s.report.note = fmt::format(
        "the best margin is {:+.2f} mm: no sway keeps the ZMP inside the support polygon at every sample",
        s.margin * 1e3);
  }
  return s;
}

namespace {

SwayProblemOptions StartFromLateral(const runtime::GaitPlan& plan, const SwayProblemOptions& options,
                                    const SolverSettings& solver, int worst_count, bool working_set) {
  SwayProblemOptions start = options;
  if (options.offset_spacing <= 0.0 || !options.start_offset.empty()) return start;
  SwayProblemOptions lateral = options;
  lateral.objective = SwayObjective::kMaxMargin;
  lateral.polygon = SupportPolygon::kLateral;
  lateral.offset_spacing = 0.0;
  const SwaySolution l = SolveSway(plan, lateral, solver, worst_count, working_set, false);
  if (l.report.status == SolveStatus::kSolved || l.report.status == SolveStatus::kInfeasible) {
    start.start_amplitude = l.sway.amplitude;
    start.start_phase = l.sway.phase;
  }
  return start;
}

}  // namespace

SwayOptimization OptimizeSway(const runtime::GaitPlan& plan, const SwayOptimizeOptions& options) {
  SwayOptimization r;
  r.optimum = SolveSway(plan, options.problem, options.solver, options.worst_count, options.working_set, options.history);
  if (options.compare_paper_start && options.problem.start_phase != 0.0 && !options.problem.fix_phase) {
    SwayProblemOptions p = options.problem;
    p.start_phase = 0.0;
    r.from_paper_start = SolveSway(plan, p, options.solver, options.worst_count, options.working_set, options.history);
  }
  if (options.compare_paper_phase) {
    SwayProblemOptions p = options.problem;
    p.objective = SwayObjective::kMaxMargin;
    p.polygon = SupportPolygon::kLateral;
    p.offset_spacing = 0.0;  // the paper's problem: the sway alone
    p.start_offset.clear();
    p.fix_phase = true;
    p.start_phase = 0.0;
    r.paper_phase = SolveSway(plan, p, options.solver, options.worst_count, options.working_set, options.history);
  }
  return r;
}

}  // namespace bipedgen::optimize
