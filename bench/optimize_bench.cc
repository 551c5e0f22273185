// The sway optimization's speed (issue 6): amplitude and phase over the
// default gait with Ipopt (target < 50 ms), one amplitude per step plus phase
// (< 250 ms), and the growth with the number of samples (the recording
// repeated 2 and 4 times). For scale: the same with every row handed to the
// solver (no working set), NLopt SLSQP, one problem evaluation (the
// sensitivity pass), and Ipopt's fixed cost on a one-variable problem.
// The 2-D balance (the body offset too, issue 16) on the main job's plan
// (flat floor, two samples per recorded one): with each backend, and its
// growth with the recording's length, and with its torque rows binding.
// Figures: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <bipedgen/model/robot_loader.h>
#include <bipedgen/optimize/nlp.h>
#include <bipedgen/optimize/sway_optimizer.h>
#include <bipedgen/optimize/sway_problem.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/sensitivity.h>

namespace bipedgen::optimize {
namespace {

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

const model::RobotModel& Robot() {
  static const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  return robot;
}

// The recording repeated `times` times, each copy shifted by the recording's
// length plus one sample interval.
runtime::GaitRecording Repeated(int times) {
  const runtime::GaitRecording g = runtime::ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  runtime::GaitRecording r = g;
  const double period = g.duration() + 1.0 / g.sample_rate_hz;
  for (int k = 1; k < times; ++k)
    for (int i = 0; i < g.size(); ++i) {
      r.time.push_back(g.time[i] + k * period);
      r.hip_flexion_left.push_back(g.hip_flexion_left[i]);
      r.hip_flexion_right.push_back(g.hip_flexion_right[i]);
      r.knee_angle_left.push_back(g.knee_angle_left[i]);
      r.knee_angle_right.push_back(g.knee_angle_right[i]);
    }
  r.sample_rate_hz = (r.size() - 1) / r.duration();
  return r;
}

// One gait cycle of the recording (between two hand-overs to the left leg)
// played `times` times: seams as smooth as its steps, which the flat floor's
// footprints need (Repeated's seams move a foot while it stands).
runtime::GaitRecording Cycles(int times) {
  const runtime::GaitRecording g = runtime::ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  const runtime::GaitPlan plan = runtime::PlanGait(Robot(), g, {});
  std::vector<int> to_left;
  for (const runtime::DoubleSupportWindow& w : plan.phases.windows)
    if (w.next == model::Side::kLeft) to_left.push_back(w.first);
  runtime::GaitRecording r = g;
  r.time.clear(), r.hip_flexion_left.clear(), r.hip_flexion_right.clear(), r.knee_angle_left.clear(),
      r.knee_angle_right.clear();
  for (int k = 0; k < times; ++k)
    for (int i = to_left.at(0); i < to_left.at(1); ++i) {
      r.time.push_back(static_cast<double>(r.time.size()) / g.sample_rate_hz);
      r.hip_flexion_left.push_back(g.hip_flexion_left[i]);
      r.hip_flexion_right.push_back(g.hip_flexion_right[i]);
      r.knee_angle_left.push_back(g.knee_angle_left[i]);
      r.knee_angle_right.push_back(g.knee_angle_right[i]);
    }
  return r;
}

// The main job's plan: the recording itself (times 0) or `times` of its cycles.
const runtime::GaitPlan& FlatPlan(int times) {
  static std::map<int, runtime::GaitPlan> plans;
  auto it = plans.find(times);
  if (it == plans.end()) {
    runtime::PlanOptions o;
    o.floor = runtime::Floor::kFlat;
    o.offset_room = 0.05;
    o.oversample = 2;
    const runtime::GaitRecording g =
        times == 0 ? runtime::ReadGait(Source("data/gait/subject01_walk1_ik.mot")) : Cycles(times);
    it = plans.emplace(times, runtime::PlanGait(Robot(), g, o)).first;
  }
  return it->second;
}

const runtime::GaitPlan& Plan(int times) {
  static std::map<int, runtime::GaitPlan> plans;
  auto it = plans.find(times);
  if (it == plans.end()) it = plans.emplace(times, runtime::PlanGait(Robot(), Repeated(times), {})).first;
  return it->second;
}

struct Case {
  int times = 1;  // repetitions of the recording
  bool per_step = false;
  Backend backend = Backend::kIpopt;
  bool working_set = true;
  IpoptHessian hessian = IpoptHessian::kLimitedMemory;
  bool two_d = false;  // the 2-D balance on FlatPlan(times - 1) (the lateral start solve included)
  bool multi_start = true;  // SwayProblemOptions::multi_start (false: the given start alone)
  double start_phase = SwayProblemOptions{}.start_phase;
  // Ipopt's linear algebra (IpoptSettings): unset, SolveSway's choice. The
  // 2-D balance's before issue 16: AMF (2) and Sherman-Morrison (false).
  std::optional<int> mumps_pivot_order = std::nullopt;
  std::optional<bool> extended_low_rank = std::nullopt;
  std::optional<KktSolver> kkt_solver = std::nullopt;  // unset: SolveSway's (the Schur complement for 2-D)
  std::optional<double> objective_scaling = std::nullopt;  // unset: SolveSway's (100 for 2-D max-margin)
  double knee_effort = 0.0;  // > 0: both knees' drives limited to this [N m] (the torque rows bind)
};

// FlatPlan(times) with both knees' efforts set to `effort`.
const runtime::GaitPlan& WeakKneesPlan(int times, double effort) {
  static std::map<std::pair<int, double>, runtime::GaitPlan> plans;
  auto it = plans.find({times, effort});
  if (it == plans.end()) {
    runtime::GaitPlan plan = FlatPlan(times);
    for (const int knee : {3, 9}) plan.joint_effort[knee] = effort;
    it = plans.emplace(std::make_pair(times, effort), std::move(plan)).first;
  }
  return it->second;
}

// One SolveSway: the max-margin problem, no comparisons.
void Run(benchmark::State& state, const Case& c) {
  const runtime::GaitPlan& plan = !c.two_d               ? Plan(c.times)
                                  : c.knee_effort > 0.0 ? WeakKneesPlan(c.times - 1, c.knee_effort)
                                                        : FlatPlan(c.times - 1);
  SwayProblemOptions problem;
  problem.per_step = c.per_step;
  problem.multi_start = c.multi_start;
  problem.start_phase = c.start_phase;
  if (c.two_d) problem.polygon = SupportPolygon::kFull, problem.offset_spacing = 0.3;
  SolverSettings solver;
  solver.backend = c.backend;
  solver.ipopt.hessian = c.hessian;
  solver.ipopt.mumps_pivot_order = c.mumps_pivot_order;
  solver.ipopt.extended_low_rank = c.extended_low_rank;
  solver.ipopt.kkt_solver = c.kkt_solver;
  solver.ipopt.objective_scaling = c.objective_scaling;
  SwaySolution s;
  for (auto _ : state) {
    s = SolveSway(plan, problem, solver, 5, c.working_set, /*history=*/false);
    benchmark::ClobberMemory();  // not DoNotOptimize(double&): its "+r" constraint garbles doubles in benchmark 1.7
  }
  state.counters["samples"] = static_cast<double>(plan.t.size());
  state.counters["s_per_sample"] =
      benchmark::Counter(static_cast<double>(plan.t.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                                benchmark::Counter::kInvert);
  state.counters["events"] = plan.sway.num_events();
  state.counters["iterations"] = s.report.iterations;
  state.counters["evaluations"] = s.report.evaluations;
  state.counters["rows"] = c.working_set ? s.working_set_rows : s.constraints;
  state.counters["rounds"] = s.working_set_rounds;
  state.counters["margin_mm"] = s.margin * 1e3;
  state.counters["solved"] = s.report.status == SolveStatus::kSolved;
  state.counters["variables"] = s.variables;
  state.counters["starts"] = s.multi_start ? static_cast<double>(s.multi_start->starts.size()) : 1.0;
}

void BM_AmplitudePhaseIpopt(benchmark::State& state) { Run(state, {}); }
void BM_PerStepPhaseIpopt(benchmark::State& state) { Run(state, {.per_step = true}); }
void BM_AmplitudePhaseIpoptAllRows(benchmark::State& state) { Run(state, {.working_set = false}); }
void BM_PerStepPhaseIpoptAllRows(benchmark::State& state) { Run(state, {.per_step = true, .working_set = false}); }
void BM_AmplitudePhaseIpoptFdHessian(benchmark::State& state) {
  Run(state, {.hessian = IpoptHessian::kFiniteDifference});
}
void BM_AmplitudePhaseNlopt(benchmark::State& state) { Run(state, {.backend = Backend::kNlopt}); }
void BM_PerStepPhaseNlopt(benchmark::State& state) { Run(state, {.per_step = true, .backend = Backend::kNlopt}); }
void BM_RepeatedGaitIpopt(benchmark::State& state) { Run(state, {.times = static_cast<int>(state.range(0))}); }
void BM_RepeatedGaitPerStepIpopt(benchmark::State& state) {
  Run(state, {.times = static_cast<int>(state.range(0)), .per_step = true});
}
// The multi-start's cost: the same solves from the given start alone, and
// from phase 0 (where the given start ends below zero and a seed wins).
void BM_AmplitudePhaseIpoptSingleStart(benchmark::State& state) { Run(state, {.multi_start = false}); }
void BM_AmplitudePhaseIpoptFromPhaseZero(benchmark::State& state) { Run(state, {.start_phase = 0.0}); }
void BM_AmplitudePhaseNloptSingleStart(benchmark::State& state) {
  Run(state, {.backend = Backend::kNlopt, .multi_start = false});
}
void BM_AmplitudePhaseNloptFromPhaseZero(benchmark::State& state) {
  Run(state, {.backend = Backend::kNlopt, .start_phase = 0.0});
}
void BM_TwoDIpoptSingleStart(benchmark::State& state) { Run(state, {.two_d = true, .multi_start = false}); }
void BM_TwoDIpopt(benchmark::State& state) { Run(state, {.two_d = true}); }
// The same with Ipopt's settings as before issue 16 (AMF ordering, the objective unscaled,
// Sherman-Morrison low-rank solves), for the ratio in one session.
void BM_TwoDIpoptBefore(benchmark::State& state) {
  Run(state, {.two_d = true,
              .mumps_pivot_order = 2,
              .extended_low_rank = false,
              .kkt_solver = KktSolver::kMumps,
              .objective_scaling = 1.0});
}
// With MUMPS (SCOTCH, the extended low-rank system) instead of the Schur
// complement (schur_kkt_solver.h).
void BM_TwoDIpoptMumps(benchmark::State& state) { Run(state, {.two_d = true, .kkt_solver = KktSolver::kMumps}); }
// With the max-margin objective unscaled (Ipopt's obj_scaling_factor 1).
void BM_TwoDIpoptUnscaled(benchmark::State& state) { Run(state, {.two_d = true, .objective_scaling = 1.0}); }
void BM_TwoDNlopt(benchmark::State& state) { Run(state, {.backend = Backend::kNlopt, .two_d = true}); }
// The knees limited below the free optimum's 0.959 N m peak: the torque rows
// enter the working set and their derivatives are evaluated.
void BM_TwoDIpoptKneeEffort(benchmark::State& state) { Run(state, {.two_d = true, .knee_effort = 0.9}); }
// Over 2 to 32 cycles of the recording.
void BM_CyclesTwoDIpopt(benchmark::State& state) {
  Run(state, {.times = static_cast<int>(state.range(0)) + 1, .two_d = true});
}
void BM_CyclesTwoDIpoptBefore(benchmark::State& state) {
  Run(state, {.times = static_cast<int>(state.range(0)) + 1,
              .two_d = true,
              .mumps_pivot_order = 2,
              .extended_low_rank = false,
              .kkt_solver = KktSolver::kMumps,
              .objective_scaling = 1.0});
}
void BM_CyclesTwoDIpoptMumps(benchmark::State& state) {
  Run(state, {.times = static_cast<int>(state.range(0)) + 1, .two_d = true, .kkt_solver = KktSolver::kMumps});
}
void BM_CyclesTwoDIpoptUnscaled(benchmark::State& state) {
  Run(state, {.times = static_cast<int>(state.range(0)) + 1, .two_d = true, .objective_scaling = 1.0});
}
void BM_RepeatedGaitIpoptAllRows(benchmark::State& state) {
  Run(state, {.times = static_cast<int>(state.range(0)), .working_set = false});
}

// One evaluation of the problem: the sensitivity pass over every sample.
void BM_SensitivityPass(benchmark::State& state) {
  const runtime::GaitPlan& plan = Plan(static_cast<int>(state.range(0)));
  runtime::SensitivityWorkspace ws(plan);
  const runtime::SwayParameters sway{{0.2}, 1.5};
  for (auto _ : state) {
    runtime::AnalyzeSensitivity(plan, sway, runtime::ZmpForm::kPointMasses, ws);
    benchmark::ClobberMemory();
  }
  state.counters["samples"] = static_cast<double>(plan.t.size());
}

// min x^2 s.t. x >= 1: what any Ipopt solve costs before the problem matters
// (options, MUMPS set-up, timing).
class OneVariable final : public Nlp {
 public:
  int num_variables() const noexcept override { return 1; }
  int num_constraints() const noexcept override { return 1; }
  void VariableBounds(std::span<double> lo, std::span<double> hi) const override { lo[0] = -10, hi[0] = 10; }
  void ConstraintBounds(std::span<double> lo, std::span<double> hi) const override { lo[0] = 1, hi[0] = kInfinity; }
  void InitialPoint(std::span<double> x) const override { x[0] = 5; }
  double Objective(std::span<const double> x) override { return x[0] * x[0]; }
  void ObjectiveGradient(std::span<const double> x, std::span<double> g) override { g[0] = 2 * x[0]; }
  void Constraints(std::span<const double> x, std::span<double> g) override { g[0] = x[0]; }
  const SparsityPattern& JacobianStructure() const noexcept override { return pattern_; }
  void JacobianValues(std::span<const double>, std::span<double> v) override { v[0] = 1; }

 private:
  SparsityPattern pattern_{{0}, {0}};
};

void BM_IpoptOneVariable(benchmark::State& state) {
  int iterations = 0;
  for (auto _ : state) {
    OneVariable p;
    iterations = Solve(p, SolverSettings{}).iterations;
  }
  state.counters["iterations"] = iterations;
}

BENCHMARK(BM_AmplitudePhaseIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerStepPhaseIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmplitudePhaseIpoptAllRows)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerStepPhaseIpoptAllRows)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmplitudePhaseIpoptFdHessian)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmplitudePhaseNlopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerStepPhaseNlopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepeatedGaitIpopt)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepeatedGaitPerStepIpopt)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepeatedGaitIpoptAllRows)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmplitudePhaseIpoptSingleStart)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmplitudePhaseIpoptFromPhaseZero)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmplitudePhaseNloptSingleStart)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AmplitudePhaseNloptFromPhaseZero)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoDIpoptSingleStart)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoDIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoDIpoptBefore)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoDIpoptMumps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoDIpoptUnscaled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoDNlopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoDIpoptKneeEffort)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CyclesTwoDIpopt)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_CyclesTwoDIpoptBefore)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_CyclesTwoDIpoptMumps)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_CyclesTwoDIpoptUnscaled)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SensitivityPass)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IpoptOneVariable)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bipedgen::optimize

BENCHMARK_MAIN();
