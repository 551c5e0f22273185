// Speed of the runtime pipeline (issue 5):   runtime_bench
// BM_PlanAndAnalyze is what `bipedgen analyze` does after start-up (reading
// the files, retargeting, smoothing, time scaling, phases, one analysis);
// BM_Analyze and BM_Sensitivity are the per-sample loops the optimizer repeats.
#include <benchmark/benchmark.h>

#include <string>

#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/analysis_output.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/sensitivity.h>

namespace bipedgen::runtime {
namespace {

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }
const SwayParameters kSway{{0.2}, 1.5707963267948966};

void BM_PlanAndAnalyze(benchmark::State& state) {
  for (auto _ : state) {
    const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
    const GaitRecording gait = ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
    const GaitPlan plan = PlanGait(robot, gait, PlanOptions{});
    Workspace ws(plan);
    Analyze(plan, kSway, ZmpForm::kPointMasses, ws);
    benchmark::DoNotOptimize(AnalysisCsv(plan, ws).size());
  }
}
BENCHMARK(BM_PlanAndAnalyze)->Unit(benchmark::kMillisecond);

// Arg: the plan's oversampling (1: the default plan's 211 samples; 8: 1,681,
// each leg's samples in several of Analyze's blocks).
void BM_Analyze(benchmark::State& state) {
  PlanOptions o;
  o.oversample = static_cast<int>(state.range(0));
  const GaitPlan plan = PlanGait(model::LoadRobot(Source("robots/trojnacki2011.urdf")),
                                 ReadGait(Source("data/gait/subject01_walk1_ik.mot")), o);
  Workspace ws(plan);
  for (auto _ : state) {
    Analyze(plan, kSway, ZmpForm::kPointMasses, ws);
    benchmark::DoNotOptimize(ws.samples.back().margin);
  }
  state.counters["samples"] = static_cast<double>(plan.t.size());
  state.counters["ns_per_sample"] =
      benchmark::Counter(static_cast<double>(plan.t.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                              benchmark::Counter::kInvert);
}
BENCHMARK(BM_Analyze)->Arg(1)->Arg(8)->Unit(benchmark::kMicrosecond);

void BM_Sensitivity(benchmark::State& state) {
  const GaitPlan plan = PlanGait(model::LoadRobot(Source("robots/trojnacki2011.urdf")),
                                 ReadGait(Source("data/gait/subject01_walk1_ik.mot")), PlanOptions{});
  SensitivityWorkspace ws(plan);
  for (auto _ : state) {
    AnalyzeSensitivity(plan, kSway, ZmpForm::kPointMasses, ws);
    benchmark::DoNotOptimize(ws.samples.back().zmp.y);
  }
}
BENCHMARK(BM_Sensitivity)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace bipedgen::runtime

BENCHMARK_MAIN();
