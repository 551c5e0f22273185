// bipedgen simulate's speed (issue 15: the default walk in under 5 s on one
// core): the optimized default walk replayed until it falls, and a robot
// standing still for the default walk's whole length (a walk that stands is
// simulated to its end), each with the ratio of simulated to wall time. The
// time step is the default, 1e-4 s, and 5e-4 s, the largest allowed.
// Figures: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <bipedgen/model/robot_loader.h>
#include <bipedgen/optimize/sway_optimizer.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/simulate/simulation.h>
#include "tests/simulate/synthetic_plan.h"

namespace bipedgen::simulate {
namespace {

using testing::DefaultRobot;
using testing::Source;

struct DefaultWalk {
  runtime::GaitPlan plan;
  runtime::SwayParameters sway;
  runtime::Workspace ws;
  DefaultWalk()
      : plan(runtime::PlanGait(DefaultRobot(), runtime::ReadGait(Source("data/gait/subject01_walk1_ik.mot")), {})),
        sway(optimize::OptimizeSway(plan, {}).optimum.sway),
        ws(plan) {
    runtime::Analyze(plan, sway, runtime::ZmpForm::kPointMasses, ws);
  }
  PlannedMotion Motion() const {
    PlannedMotion m;
    m.samples = ws.samples;
    m.reference = [this](double t, double* q, double* qd) {
      double qdd[runtime::kJointCount];
      plan.joints.Evaluate(t, q, qd, qdd);
      runtime::AddSway(plan, plan.sway.Evaluate(t, sway), q, qd, qdd);
    };
    return m;
  }
};

const DefaultWalk& Walk() {
  static const DefaultWalk w;
  return w;
}

// Replays m every iteration at the time step state.range(0) x 1e-5 s, and
// reports the last replay's counters.
void Replay(benchmark::State& state, const PlannedMotion& m) {
  SimulationOptions o;
  o.engine.timestep = state.range(0) * 1e-5;
  SimulationResult r;
  for (auto _ : state) {
    r = Simulate(DefaultRobot(), m, o);
    benchmark::DoNotOptimize(r.samples.data());
  }
  state.counters["simulated_s"] = r.simulated_time;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["sim_per_wall"] = r.wall_time > 0 ? r.simulated_time / r.wall_time : 0.0;
  state.counters["us_per_step"] = r.steps > 0 ? 1e6 * r.wall_time / r.steps : 0.0;
  state.counters["stands"] = r.verdict.stands ? 1.0 : 0.0;
}

void BM_SimulateDefaultWalk(benchmark::State& state) { Replay(state, Walk().Motion()); }
BENCHMARK(BM_SimulateDefaultWalk)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

// Standing still, as long as the default walk, sampled as often.
void BM_SimulateStandingForTheWalksLength(benchmark::State& state) {
  const auto& w = Walk().ws.samples;
  const double duration = w.back().t, dt = w[1].t - w[0].t;
  const auto still = [](double, testing::Joints& q, testing::Joints& qd) { q.fill(0.0), qd.fill(0.0); };
  const auto plan = testing::MakePlan(DefaultRobot(), still, bipedgen::model::Side::kRight, true, duration, dt);
  Replay(state, plan.Planned());
}
BENCHMARK(BM_SimulateStandingForTheWalksLength)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bipedgen::simulate

BENCHMARK_MAIN();
