// The sway optimization as the command runs it: the chosen problem through
// the chosen backend, the problem-level feasibility verdict, the worst
// samples, and the comparisons the report needs (the solve from the paper's
// phase 0 as a start, and the best margin with delta held at the paper's 0).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "optimize/solve_status.h"
#include "optimize/sway_problem.h"
#include "runtime/analysis.h"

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
  int support = 0;  // 0 left, 1 right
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
};

struct SwayOptimization {
  SwaySolution optimum;
  std::optional<SwaySolution> from_paper_start;  // the same problem started at delta = 0
  std::optional<SwaySolution> paper_phase;       // max lateral margin, delta fixed at 0, A optimised
};

// One problem, solved and checked: max-margin is kInfeasible when its best
// margin is below zero (no sway keeps the ZMP in the polygon); min-amplitude
// when the best reachable margin is below the required one. The solver's raw
// code and message stay in the report; the note says why. working_set: solve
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
