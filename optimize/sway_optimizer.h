// The sway optimization as the command runs it: the chosen problem through
// the chosen backend, the problem-level feasibility verdict, the worst
// samples, and the comparisons the report needs (the solve from the paper's
// phase 0 as a start, and the best margin with delta held at the paper's 0).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <bipedgen/optimize/solve_status.h>
#include <bipedgen/optimize/sway_problem.h>
#include <bipedgen/runtime/analysis.h>

namespace bipedgen::optimize {

struct SwayOptimizeOptions {
  SwayProblemOptions problem;
  SolverSettings solver;
  // Solve by constraint generation (working_set.h) instead of handing the
  // solver every row; the optimum is the same, the solve several times faster.
  bool working_set = true;
  bool compare_paper_start = true;  // also solve from delta = 0 (free), if the start is not 0 already
  bool compare_paper_phase = true;  // also maximise the lateral margin with delta fixed at 0
  int worst_count = 5;              // samples named in the report
  bool history = true;              // SwaySolution::history (an analysis per iterate)
};

// A sample where the margin is smallest (a local minimum over time).
struct WorstSample {
  int index = 0;
  double t = 0, margin = 0;  // [s], [m]
  bool double_support = false;
  model::Side support = model::Side::kLeft;  // the standing leg
  // With the body offset: what holds the margin there besides the feet (a
  // joint limit, a drive speed, the offset's room), or "the support polygon".
  std::string limited_by;
};

// The solver's progress in the sway's terms: the point of each entry of
// SolveReport::history, and the smallest margin over the gait there (whatever
// the solver's own variables claimed; the epigraph margin of an infeasible
// iterate is not a margin the robot has).
struct SwayIterate {
  int index = 0, round = 1;
  double objective = 0.0;
  std::vector<double> amplitude;  // [rad]: one, or one per double-support event
  double phase = 0.0;             // [rad]
  double margin = 0.0;            // [m]
};

// One start of the multi-start: where the solve began and where it ended.
struct SwayStart {
  std::vector<double> start_amplitude;  // [rad]: one (copied to every event with per_step), or one per event
  double start_phase = 0.0;             // [rad]
  bool fallback = false;                // solved only when no earlier start was solved
  SolveStatus status = SolveStatus::kFailed;  // after the problem-level check (below zero: infeasible)
  double margin = 0.0;                  // the smallest margin over the gait where it ended [m]
  std::vector<double> amplitude;        // where it ended [rad]
  double phase = 0.0;                   // [rad], in (-pi, pi]
  int iterations = -1, evaluations = 0;  // of its solve (iterations -1: NLopt)
  double seconds = 0.0;
};

// The multi-start's coarse scan: the smallest margin over the gait (the
// problem's polygon rows, SwayProblem::SampleMargins) with one amplitude at
// kScanPhases phases spread over the period, one analysis each, no solve.
struct PhaseScan {
  double amplitude = 0.0;             // [rad], every event's
  std::vector<double> phase, margin;  // [rad] in (-pi, pi], ascending; [m]
};

// The multi-start of a max-margin problem with a free phase and no body
// offset: every start of MultiStarts solved in its order, the best kept.
struct MultiStartReport {
  // Whose starts these are, as the report names it: "this problem", "the
  // lateral problem (its optimum started this one)" for the 2-D balance,
  // "the largest-margin phase" for min-amplitude.
  std::string problem;
  PhaseScan scan;
  std::vector<SwayStart> starts;  // in the order tried; starts[0] is the given start
  int best = 0;                   // the start whose solution is reported
  double seconds = 0.0;           // the scan and every start's solve together
};

// The scan (docs/optimize.md): the phases -pi + k pi/8, k = 1..16, within the
// phase bounds, at kMultiStartAmplitude (at most half of MaxSwayAmplitude).
inline constexpr int kScanPhases = 16;
inline constexpr double kMultiStartAmplitude = 0.1;  // [rad]
// At most this many of the scan's local maxima seed a solve.
inline constexpr int kMultiStartSeeds = 3;

PhaseScan ScanPhase(const runtime::GaitPlan& plan, const SwayProblemOptions& options);

// The starts in the order solved: the given one (options' start_amplitude and
// start_phase), then the scan's local maxima over the phase (the period's ends
// joined when the bounds span a whole turn; the scan's best if it has none),
// largest margin first, at most kMultiStartSeeds, less any that is the given
// start (the same single amplitude, the same phase modulo 2 pi); then, as
// fallbacks, every other phase of the scan (-3pi/4, -pi/2, ..., pi) at its
// amplitude, less those already listed. Only the start fields are set.
std::vector<SwayStart> MultiStarts(const SwayProblemOptions& options, const PhaseScan& scan);

// A phase reduced into (-pi, pi].
double ReducePhase(double phase) noexcept;

struct SwaySolution {
  SolveReport report;             // status after the problem-level check
  runtime::SwayParameters sway;   // at report.x
  runtime::OffsetSpline offset;   // at report.x; empty without the sagittal balance
  double margin = 0;              // smallest polygon margin over the gait [m] (the problem's polygon)
  std::vector<WorstSample> worst;  // smallest margins first
  int variables = 0, constraints = 0, jacobian_nonzeros = 0;  // the problem's size
  int working_set_rounds = 0, working_set_rows = 0;           // 0 when solved with every row
  // min-amplitude first maximises the margin (is the required one reachable?
  // and a feasible start): that solve's report.
  std::optional<SolveReport> feasibility;
  std::vector<SwayIterate> history;  // of report (its history_unit)
  // The starts tried and the one reported (its report, history and point are
  // this solution's); empty when one start was solved (phase fixed, the
  // multi-start off).
  std::optional<MultiStartReport> multi_start;
};

struct SwayOptimization {
  SwaySolution optimum;
  std::optional<SwaySolution> from_paper_start;  // the same problem started at delta = 0
  std::optional<SwaySolution> paper_phase;       // max lateral margin, delta fixed at 0, A optimised
};

// One problem, solved and checked: max-margin is kInfeasible when its best
// margin is below zero (no sway keeps the ZMP in the polygon); min-amplitude
// when the best reachable margin is below the required one. The solver's raw
// code and message stay in the report; the note says why. Max-margin with a
// free phase and no body offset is solved from every start of MultiStarts
// (unless options.multi_start is false): the best solved start wins (the
// largest margin; margins within the constraint tolerance are a tie, won by
// the earlier start), else the best that ended below zero (then every start
// failed: infeasible), else the best of the unconverged. The 2-D balance
// multi-starts its lateral start; min-amplitude its largest-margin phase.
// The reported phase is reduced into (-pi, pi]. working_set: solve
// through SolveWithWorkingSet from the problem's CandidateRows, else hand the
// solver every row. history: fill SwaySolution::history.
SwaySolution SolveSway(const runtime::GaitPlan& plan, const SwayProblemOptions& problem,
                       const SolverSettings& solver, int worst_count = 5, bool working_set = true,
                       bool history = true);

// SolveSway with the options, plus the comparisons. Throws InputError for
// invalid options (SwayProblem's checks).
SwayOptimization OptimizeSway(const runtime::GaitPlan& plan, const SwayOptimizeOptions& options);

// The local minima of margin over the samples, smallest first, at most count.
std::vector<WorstSample> WorstSamples(const runtime::GaitPlan& plan, std::span<const double> margin, int count);

}  // namespace bipedgen::optimize
