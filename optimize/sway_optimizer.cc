#include <bipedgen/optimize/sway_optimizer.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include <bipedgen/optimize/schur_kkt_solver.h>
#include <bipedgen/optimize/working_set.h>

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
      case RowKind::kJointTorque: add(symbol(info.joint) + " at its effort"); break;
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
// lateral: the lateral problem's multi-start, if it had one.
SwayProblemOptions StartFromLateral(const runtime::GaitPlan& plan, const SwayProblemOptions& options,
                                    const SolverSettings& solver, int worst_count, bool working_set,
                                    std::optional<MultiStartReport>* lateral);

// The solver's iterates in the sway's terms (SwaySolution::history).
void FillHistory(SwayProblem& problem, SwaySolution& s) {
  s.history.clear();
  for (const Iterate& it : s.report.history) {
    runtime::SwayParameters sway = problem.SwayAt(it.x);
    s.history.push_back({it.index, it.round, it.objective, std::move(sway.amplitude), ReducePhase(sway.phase),
                         problem.SmallestMargin(it.x)});
  }
}

SwaySolution SolveOnce(const runtime::GaitPlan& plan, SwayProblem& problem, const SolverSettings& given,
                       int worst_count, bool working_set, bool history) {
  SwaySolution s;
  SolverSettings solver = given;
  // Unless the caller chose (IpoptSettings), the 2-D balance takes:
  // - its KKT systems condensed onto the variables (schur_kkt_solver.h), 1.4
  //   times faster than MUMPS in the same iterations, while the variables and
  //   L-BFGS's 2 x 6 low-rank rows (Ipopt's default history) fit its dense
  //   part; past that MUMPS with SCOTCH's ordering;
  // - L-BFGS's low-rank part inside the factorized system;
  // - its max-margin objective scaled by 100 per metre of margin (42 -> 36
  //   iterations on the main job).
  // docs/benchmarks.md has the figures. The sway alone keeps what it had,
  // byte for byte.
  constexpr int kLowRankRows = 12;
  constexpr double kMarginObjectiveScaling = 100.0;
  const bool two_d = problem.num_offsets() > 0;
  const bool condensable = problem.num_variables() + kLowRankRows <= kSchurMaxDense;
  if (!solver.ipopt.mumps_pivot_order) solver.ipopt.mumps_pivot_order = two_d ? 3 : 2;
  if (!solver.ipopt.extended_low_rank) solver.ipopt.extended_low_rank = two_d;
  if (!solver.ipopt.kkt_solver)
    solver.ipopt.kkt_solver = two_d && condensable ? KktSolver::kSchurComplement : KktSolver::kMumps;
  if (!solver.ipopt.objective_scaling)
    solver.ipopt.objective_scaling =
        two_d && problem.options().objective == SwayObjective::kMaxMargin ? kMarginObjectiveScaling : 1.0;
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
  s.sway = problem.SwayAt(report.x);
  s.sway.phase = ReducePhase(s.sway.phase);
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
  if (history) FillHistory(problem, s);
  return s;
}

// Max-margin's verdict: a solved problem whose best margin is below zero.
void CheckMargin(SwaySolution& s) {
  if (s.report.status == SolveStatus::kSolved && s.margin < 0.0) {
    s.report.status = SolveStatus::kInfeasible;
    s.report.note = fmt::format(
        "the best margin is {:+.2f} mm: no sway keeps the ZMP inside the support polygon at every sample",
        s.margin * 1e3);
  }
}

// The multi-start's order of merit: solved (a margin >= 0), then ended below
// zero (converged, infeasible), then stopped without converging.
int Rank(const SwaySolution& s) noexcept {
  switch (s.report.status) {
    case SolveStatus::kSolved: return 2;
    case SolveStatus::kInfeasible: return 1;
    default: return 0;
  }
}

// Max-margin without the body offset, phase free: solved from every start of
// MultiStarts, the best kept (SolveSway's header says which).
SwaySolution SolveMultiStart(const runtime::GaitPlan& plan, const SwayProblemOptions& options,
                             const SolverSettings& solver, int worst_count, bool working_set, bool history) {
  const auto t0 = std::chrono::steady_clock::now();
  MultiStartReport r;
  r.problem = "this problem";
  r.scan = ScanPhase(plan, options);
  r.starts = MultiStarts(options, r.scan);
  const double tie = ConstraintTolerance(solver);
  std::optional<SwaySolution> best;
  std::unique_ptr<SwayProblem> best_problem;  // the winner's, for its history
  std::size_t tried = 0;
  for (std::size_t i = 0; i < r.starts.size(); ++i, ++tried) {
    SwayStart& start = r.starts[i];
    if (start.fallback && best && Rank(*best) == 2) break;
    SwayProblemOptions o = options;
    o.start_amplitude = start.start_amplitude;
    o.start_phase = start.start_phase;
    // The history of the winner only: the losers' would cost an analysis per iterate.
    auto problem = std::make_unique<SwayProblem>(plan, o);
    SwaySolution s = SolveOnce(plan, *problem, solver, worst_count, working_set, false);
    CheckMargin(s);
    start.status = s.report.status;
    start.margin = s.margin;
    start.amplitude = s.sway.amplitude;
    start.phase = s.sway.phase;
    start.iterations = s.report.iterations;
    start.evaluations = s.report.evaluations;
    start.seconds = s.report.seconds;
    if (!best || Rank(s) > Rank(*best) || (Rank(s) == Rank(*best) && s.margin > best->margin + tie)) {
      best = std::move(s);
      best_problem = std::move(problem);
      r.best = static_cast<int>(i);
    }
  }
  r.starts.resize(tried);
  SwaySolution s = std::move(*best);
  if (history) FillHistory(*best_problem, s);
  const int n = static_cast<int>(r.starts.size());
  if (s.report.status == SolveStatus::kInfeasible) {
    const int unconverged = static_cast<int>(std::count_if(r.starts.begin(), r.starts.end(), [](const SwayStart& t) {
      return t.status != SolveStatus::kSolved && t.status != SolveStatus::kInfeasible;
    }));
    s.report.note = fmt::format(
        "the best margin is {:+.2f} mm, from start {} of {}: no sway keeps the ZMP inside the support polygon at "
        "every sample (none of the starts over the phase's period found one{})",
        s.margin * 1e3, r.best + 1, n,
        unconverged > 0 ? fmt::format("; {} of them stopped without converging", unconverged) : std::string());
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.multi_start = std::move(r);
  return s;
}

}  // namespace

double ReducePhase(double phase) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (phase > -std::numbers::pi && phase <= std::numbers::pi) return phase;
  double r = std::remainder(phase, kTwoPi);  // [-pi, pi]
  if (r <= -std::numbers::pi) r += kTwoPi;
  return r;
}

PhaseScan ScanPhase(const runtime::GaitPlan& plan, const SwayProblemOptions& options) {
  PhaseScan scan;
  scan.amplitude = std::min(kMultiStartAmplitude, 0.5 * MaxSwayAmplitude(plan));
  SwayProblemOptions o = options;
  o.start_amplitude = {scan.amplitude};
  o.start_phase = std::clamp(0.0, o.phase_lower, o.phase_upper);
  SwayProblem problem(plan, o);
  std::vector<double> x(problem.num_variables()), margins(plan.t.size());
  problem.InitialPoint(x);
  for (int k = 1; k <= kScanPhases; ++k) {
    const double phase = -std::numbers::pi + k * (2.0 * std::numbers::pi / kScanPhases);
    if (phase < options.phase_lower || phase > options.phase_upper) continue;
    if (problem.phase_index() >= 0) x[problem.phase_index()] = phase;
    problem.SampleMargins(x, margins);
    scan.phase.push_back(phase);
    scan.margin.push_back(*std::min_element(margins.begin(), margins.end()));
  }
  return scan;
}

std::vector<SwayStart> MultiStarts(const SwayProblemOptions& options, const PhaseScan& scan) {
  std::vector<SwayStart> starts(1);
  starts[0].start_amplitude = options.start_amplitude;
  starts[0].start_phase = options.start_phase;
  const int n = static_cast<int>(scan.phase.size());
  if (n == 0) return starts;
  // The period's ends meet when the scan covers the whole turn.
  const bool circular = n == kScanPhases;
  std::vector<int> peaks;
  for (int i = 0; i < n; ++i) {
    const int prev = i > 0 ? i - 1 : (circular ? n - 1 : -1);
    const int next = i + 1 < n ? i + 1 : (circular ? 0 : -1);
    // A plateau counts once: its last sample.
    const bool left = prev < 0 || scan.margin[i] >= scan.margin[prev];
    const bool right = next < 0 || scan.margin[i] > scan.margin[next];
    if (left && right) peaks.push_back(i);
  }
  if (peaks.empty())
    peaks.push_back(static_cast<int>(std::max_element(scan.margin.begin(), scan.margin.end()) - scan.margin.begin()));
  std::stable_sort(peaks.begin(), peaks.end(), [&](int a, int b) { return scan.margin[a] > scan.margin[b]; });
  if (static_cast<int>(peaks.size()) > kMultiStartSeeds) peaks.resize(kMultiStartSeeds);
  const auto listed = [&](double phase) {
    return std::any_of(starts.begin(), starts.end(), [&](const SwayStart& t) {
      return t.start_amplitude.size() == 1 && std::abs(t.start_amplitude[0] - scan.amplitude) <= 1e-12 &&
             std::abs(std::remainder(t.start_phase - phase, 2.0 * std::numbers::pi)) <= 1e-12;
    });
  };
  const auto add = [&](double phase, bool fallback) {
    if (listed(phase)) return;
    SwayStart s;
    s.start_amplitude = {scan.amplitude};
    s.start_phase = phase;
    s.fallback = fallback;
    starts.push_back(std::move(s));
  };
  for (const int i : peaks) add(scan.phase[i], false);
  // The fallbacks: the scan's phases -pi + k pi/4.
  for (int i = 0; i < n; ++i) {
    const double k = (scan.phase[i] + std::numbers::pi) / (std::numbers::pi / 4);
    if (std::abs(k - std::round(k)) < 1e-9) add(scan.phase[i], true);
  }
  return starts;
}

std::vector<WorstSample> WorstSamples(const runtime::GaitPlan& plan, std::span<const double> margin, int count) {
  std::vector<WorstSample> w;
  const int n = static_cast<int>(margin.size());
  for (int i = 0; i < n; ++i) {
    // A plateau counts once: its first sample.
    const bool left_ok = i == 0 || margin[i] < margin[i - 1];
    const bool right_ok = i == n - 1 || margin[i] <= margin[i + 1];
    if (!left_ok || !right_ok) continue;
    const runtime::PhaseSample& ph = plan.phases.samples[i];
    w.push_back({i, plan.t[i], margin[i], ph.double_support(), ph.support, {}});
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
    std::optional<MultiStartReport> lateral;
    SwayProblem problem(plan, StartFromLateral(plan, options, solver, worst_count, working_set, &lateral));
    SwaySolution s = SolveOnce(plan, problem, solver, worst_count, working_set, history);
    s.multi_start = std::move(lateral);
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
    s.multi_start = std::move(best.multi_start);
    if (s.multi_start) s.multi_start->problem = "the largest-margin phase";
    return s;
  }

  if (options.offset_spacing <= 0.0 && options.multi_start && !options.fix_phase)
    return SolveMultiStart(plan, options, solver, worst_count, working_set, history);
  std::optional<MultiStartReport> lateral;
  SwayProblem problem(plan, StartFromLateral(plan, options, solver, worst_count, working_set, &lateral));
  SwaySolution s = SolveOnce(plan, problem, solver, worst_count, working_set, history);
  s.multi_start = std::move(lateral);
  CheckMargin(s);
  return s;
}

namespace {

SwayProblemOptions StartFromLateral(const runtime::GaitPlan& plan, const SwayProblemOptions& options,
                                    const SolverSettings& solver, int worst_count, bool working_set,
                                    std::optional<MultiStartReport>* lateral_starts) {
  SwayProblemOptions start = options;
  if (options.offset_spacing <= 0.0 || !options.start_offset.empty()) return start;
  SwayProblemOptions lateral = options;
  lateral.objective = SwayObjective::kMaxMargin;
  lateral.polygon = SupportPolygon::kLateral;
  lateral.offset_spacing = 0.0;
  SwaySolution l = SolveSway(plan, lateral, solver, worst_count, working_set, false);
  if (l.report.status == SolveStatus::kSolved || l.report.status == SolveStatus::kInfeasible) {
    start.start_amplitude = l.sway.amplitude;
    start.start_phase = l.sway.phase;
  }
  if (l.multi_start) {
    l.multi_start->problem = "the lateral problem (its optimum started this one)";
    *lateral_starts = std::move(l.multi_start);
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
    p.multi_start = false;  // the comparison: what a local solve from there finds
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
