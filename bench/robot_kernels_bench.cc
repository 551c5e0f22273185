// Another robot's kernels at run time (docs/benchmarks.md):
//   robot_kernels_bench [--also=<kernels.so>] [benchmark flags]
// BalanceLeft per sample, three ways in one run: the G1's, compiled and loaded
// by app::LoadRobotKernels, with point masses and with rigid segments (from the
// build tree's kernel cache, compiled there
// first when it is cold); the shipped kernel (the paper's robot, generated/);
// and the G1's derivation run by the engine's interpreter (symbolic::Interpret
// of the kernel's schedule: no compiler). --also adds a library built by hand
// from the same entry (other flags). BM_LoadG1CacheHit: a load from a warm
// cache. Inputs: 1,024 random states within the
// joint limits, cycled; each kernel per sample (/0) and, compiled, its batch
// over all of them (/1). Prints each one's ns per sample against the shipped
// kernel's same form, and each against the paper's CoreLeft (the benchmark
// kernel: CG, ZMP and reactions of the left support), the time a per-sample
// evaluation is held to within 1.5 times of.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/app/kernel_library.h>
#include <bipedgen/app/robot_kernels.h>
#include <bipedgen/bench_kernels/bench_kernels.h>
#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/symbolic/graph.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen {
namespace {

constexpr int kStates = 1024;

model::RobotModel Robot(const std::string& stem) {
  return model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/" + stem + ".urdf");
}

struct State {
  std::vector<double> q, qd, qdd;
};

std::vector<State> RandomStates(const model::RobotModel& robot) {
  std::mt19937 rng(7);
  const auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<State> states(kStates);
  for (State& x : states)
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < 6; ++r) {
        const model::JointModel& j = robot.legs[side].joints[r];
        x.q.push_back(uniform(std::max(j.lower, -1.5), std::min(j.upper, 1.5)));
        x.qd.push_back(uniform(-1.5, 1.5));
        x.qdd.push_back(uniform(-3.0, 3.0));
      }
  return states;
}

void RunBalance(benchmark::State& state, runtime::BipedModel::Balance balance, const std::vector<double>& params,
                const model::RobotModel& robot) {
  const std::vector<State> states = RandomStates(robot);
  std::vector<double> out(std::max<int>(kernels::BalanceOut::kCount, kernels::CoreOut::kCount));
  std::size_t i = 0;
  for (auto _ : state) {
    const State& x = states[i++ % kStates];
    balance(x.q.data(), x.qd.data(), x.qdd.data(), params.data(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

// All the states in one call, structure of arrays; counted per sample.
void RunBalanceBatch(benchmark::State& state, runtime::BipedModel::BalanceBatch batch,
                     const std::vector<double>& params, const model::RobotModel& robot) {
  const std::vector<State> states = RandomStates(robot);
  std::vector<double> q(12 * kStates), qd(q.size()), qdd(q.size()), p(params.size() * kStates);
  for (int s = 0; s < kStates; ++s) {
    for (int k = 0; k < 12; ++k) {
      q[k * kStates + s] = states[s].q[k];
      qd[k * kStates + s] = states[s].qd[k];
      qdd[k * kStates + s] = states[s].qdd[k];
    }
    for (std::size_t k = 0; k < params.size(); ++k) p[k * kStates + s] = params[k];
  }
  std::vector<double> out(static_cast<std::size_t>(kernels::BalanceOut::kCount) * kStates);
  for (auto _ : state) {
    batch(kStates, q.data(), qd.data(), qdd.data(), p.data(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kStates);
}

// Arg 0: per sample; 1: the batch over 1,024 samples.
void Run(benchmark::State& state, const runtime::BipedModel& set, const model::RobotModel& robot) {
  if (state.range(0) == 0)
    RunBalance(state, set.balance[0], set.params, robot);
  else
    RunBalanceBatch(state, set.balance_batch[0], set.params, robot);
}

void BM_ShippedBalanceLeft(benchmark::State& state) {
  const model::RobotModel robot = Robot("trojnacki2011");
  Run(state, app::LoadRobotKernels(robot).set, robot);
}

void BM_ShippedCoreLeft(benchmark::State& state) {
  const model::RobotModel robot = Robot("trojnacki2011");
  RunBalance(state, kernels::CoreLeft, app::LoadRobotKernels(robot).set.params, robot);
}

void BM_LoadedG1BalanceLeft(benchmark::State& state) {
  const model::RobotModel robot = Robot("unitree_g1_12dof");
  const app::LoadedKernels k = app::LoadRobotKernels(robot, {.folder = BIPEDGEN_BENCH_KERNEL_CACHE, .compiler = {}});
  state.SetLabel(k.compiled ? "compiled now" : "cache hit");
  state.counters["compile_s"] = k.compile_seconds;
  Run(state, k.set, robot);
}

// The same with its segments' inertia tensors (--inertia rigid).
void BM_LoadedG1RigidBalanceLeft(benchmark::State& state) {
  const model::RobotModel robot = Robot("unitree_g1_12dof");
  const app::LoadedKernels k = app::LoadRobotKernels(robot, {.folder = BIPEDGEN_BENCH_KERNEL_CACHE, .compiler = {}},
                                                     model::InertiaModel::kRigid);
  state.SetLabel(k.compiled ? "compiled now" : "cache hit");
  state.counters["compile_s"] = k.compile_seconds;
  Run(state, k.set, robot);
}

void BM_AlsoG1BalanceLeft(benchmark::State& state, const std::string& library) {
  const model::RobotModel robot = Robot("unitree_g1_12dof");
  std::string why;
  const std::optional<runtime::BipedModel> set = app::OpenKernelLibrary(library, 1, why);
  if (!set) {
    state.SkipWithError(why.c_str());
    return;
  }
  // The same operations in the same order whatever the optimisation level (no
  // contraction): the outputs must be the loaded library's, bit for bit.
  const app::LoadedKernels loaded =
      app::LoadRobotKernels(robot, {.folder = BIPEDGEN_BENCH_KERNEL_CACHE, .compiler = {}});
  std::vector<double> a(kernels::BalanceOut::kCount), b(a.size());
  bool same = true;
  for (const State& x : RandomStates(robot)) {
    set->balance[0](x.q.data(), x.qd.data(), x.qdd.data(), set->params.data(), a.data());
    loaded.set.balance[0](x.q.data(), x.qd.data(), x.qdd.data(), loaded.set.params.data(), b.data());
    same = same && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  }
  state.SetLabel(same ? "outputs bit-identical to the loaded library's" : "OUTPUTS DIFFER from the loaded library's");
  Run(state, *set, robot);
}

// What a warm cache costs a program's start: the derivation and emission (for
// the digest), the digest, dlopen and the table's check.
void BM_LoadG1CacheHit(benchmark::State& state) {
  const model::RobotModel robot = Robot("unitree_g1_12dof");
  const app::KernelCacheOptions options{.folder = BIPEDGEN_BENCH_KERNEL_CACHE, .compiler = {}};
  app::LoadRobotKernels(robot, options);  // compiled here if the cache is cold
  for (auto _ : state) {
    const app::LoadedKernels k = app::LoadRobotKernels(robot, options);
    if (k.compiled) state.SkipWithError("not a cache hit");
    benchmark::DoNotOptimize(k.set.balance[0]);
  }
}

// The in-process path: the derivation's BalanceLeft, scheduled once and interpreted per sample.
void BM_InterpretedG1BalanceLeft(benchmark::State& state) {
  const model::RobotModel robot = Robot("unitree_g1_12dof");
  symbolic::Graph graph;
  symbolic::GraphScope scope(graph);
  const biped::BipedDerivation d = biped::DeriveBiped(robot);
  symbolic::Program program;
  for (const symbolic::KernelSpec& spec : biped::BuildKernelSpecs(d))
    if (spec.name == "BalanceLeft") program = symbolic::Schedule(spec);
  const std::vector<State> states = RandomStates(robot);
  std::vector<std::vector<double>> args(4);
  args[3] = {model::kGravityZ};
  std::size_t i = 0;
  for (auto _ : state) {
    const State& x = states[i++ % kStates];
    args[0] = x.q, args[1] = x.qd, args[2] = x.qdd;
    benchmark::DoNotOptimize(symbolic::Interpret(program, args).data());
  }
  state.counters["instructions"] = static_cast<double>(program.instructions.size());
}

// Each run's ns per iteration, for the ratios printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(OO_Tabular) {}  // no colour: the figures are pasted into docs
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();
      const bool kernel = name.find("BalanceLeft/") != std::string::npos || name == "BM_ShippedCoreLeft";
      if (r.run_type != Run::RT_Iteration || r.error_occurred || !kernel) continue;
      ns_[name] = r.GetAdjustedRealTime() / (name.ends_with("/1") ? kStates : 1);  // the batch: per sample
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto core = ns_.find("BM_ShippedCoreLeft");
    for (const auto& [name, ns] : ns_) {
      // Against the shipped kernel's same form (per sample against per sample).
      const bool batch = name.ends_with("/1");
      const auto shipped = ns_.find(batch ? "BM_ShippedBalanceLeft/1" : "BM_ShippedBalanceLeft/0");
      if (shipped == ns_.end() || name == "BM_ShippedCoreLeft") continue;
      std::printf("%-34s %9.1f ns per sample, %6.2f x the shipped BalanceLeft%s", name.c_str(), ns,
                  ns / shipped->second, batch ? "Batch" : "");
      if (core != ns_.end()) std::printf(", %6.2f x the paper's CoreLeft", ns / core->second);
      std::printf("\n");
    }
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace
}  // namespace bipedgen

int main(int argc, char** argv) {
  std::vector<char*> args;
  std::string also;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--also=", 0) == 0) also = a.substr(7);
    else args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RegisterBenchmark("BM_ShippedCoreLeft", bipedgen::BM_ShippedCoreLeft);
  benchmark::RegisterBenchmark("BM_ShippedBalanceLeft", bipedgen::BM_ShippedBalanceLeft)->Arg(0)->Arg(1);
  benchmark::RegisterBenchmark("BM_LoadedG1BalanceLeft", bipedgen::BM_LoadedG1BalanceLeft)->Arg(0)->Arg(1);
  benchmark::RegisterBenchmark("BM_LoadedG1RigidBalanceLeft", bipedgen::BM_LoadedG1RigidBalanceLeft)->Arg(0)->Arg(1);
  if (!also.empty())
    benchmark::RegisterBenchmark("BM_AlsoG1BalanceLeft", [also](benchmark::State& s) {
      bipedgen::BM_AlsoG1BalanceLeft(s, also);
    })->Arg(0)->Arg(1);
  benchmark::RegisterBenchmark("BM_InterpretedG1BalanceLeft", bipedgen::BM_InterpretedG1BalanceLeft)->Arg(0);
  benchmark::RegisterBenchmark("BM_LoadG1CacheHit", bipedgen::BM_LoadG1CacheHit)->Unit(benchmark::kMillisecond);
  bipedgen::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
