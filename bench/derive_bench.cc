// Speed of the derivation and emission (docs/benchmarks.md):
//   derive_bench --benchmark_repetitions=5
// The benchmarks that call biped::DeriveBiped build in the thread's default
// graph, which lives as long as the process, so after the first iteration a
// re-derivation finds its nodes already made ("warm"); BM_*Cold runs each
// iteration in a fresh child process to measure a first derivation.
// derive::GenerateKernels makes a graph of its own per call, so
// BM_GenerateAllKernels is a first derivation each iteration.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <string>

#include <bipedgen/derive/biped/chain.h>
#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/biped/dynamics.h>
#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/generate.h>
#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen {
namespace {

using symbolic::Expr;

const model::RobotModel& Robot() {
  static const model::RobotModel robot = model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/trojnacki2011.urdf");
  return robot;
}

// Derivation of everything plus scheduling, CSE and printing of the core kernel.
int DeriveAndEmitCore() {
  const biped::BipedDerivation d = biped::DeriveBiped(Robot());
  const symbolic::EmittedKernel k = symbolic::Emit(biped::CoreKernelSpec(d, model::Side::kLeft));
  return k.ops.total_arithmetic();
}

void BM_DeriveEmitCoreWarm(benchmark::State& state) {
  int ops = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ops = DeriveAndEmitCore());
  state.counters["arith_ops"] = ops;
}
BENCHMARK(BM_DeriveEmitCoreWarm)->Unit(benchmark::kMillisecond);

// Each iteration forks: the child derives with an empty node pool and sends
// its own time back through a pipe.
void BM_DeriveEmitCoreCold(benchmark::State& state) {
  Robot();  // loading the URDF is not part of the derivation
  for (auto _ : state) {
    int fd[2];
    if (pipe(fd) != 0) state.SkipWithError("pipe failed");
    const pid_t pid = fork();
    if (pid == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      DeriveAndEmitCore();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const ssize_t n = write(fd[1], &s, sizeof s);
      _exit(n == sizeof s ? 0 : 1);
    }
    double seconds = 0.0;
    const ssize_t n = read(fd[0], &seconds, sizeof seconds);
    close(fd[0]);
    close(fd[1]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (n != sizeof seconds || status != 0) state.SkipWithError("child failed");
    state.SetIterationTime(seconds);
  }
}
BENCHMARK(BM_DeriveEmitCoreCold)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

void BM_GenerateAllKernels(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(derive::GenerateKernels(Robot()).files.size());
}
BENCHMARK(BM_GenerateAllKernels)->Unit(benchmark::kMillisecond);

// A general robot (docs/derivation.md): the Unitree G1's 12 leg joints, the
// roles in pitch, roll, yaw order, tilted axes, its numbers as constants.
const model::RobotModel& G1() {
  static const model::RobotModel robot =
      model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/unitree_g1_12dof.urdf");
  return robot;
}

// Runs f in a fresh child process (an empty node pool): its wall time and, as
// the counter cpu_ms, its own CPU time (what a shared machine's load does not inflate).
template <typename F>
void RunCold(benchmark::State& state, F f) {
  double cpu = 0.0;
  for (auto _ : state) {
    int fd[2];
    if (pipe(fd) != 0) state.SkipWithError("pipe failed");
    const pid_t pid = fork();
    if (pid == 0) {
      timespec c0{}, c1{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
      const auto t0 = std::chrono::steady_clock::now();
      f();
      const double times[2] = {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                               (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1), (c1.tv_sec - c0.tv_sec) +
                                                                                  1e-9 * (c1.tv_nsec - c0.tv_nsec))};
      const ssize_t n = write(fd[1], times, sizeof times);
      _exit(n == sizeof times ? 0 : 1);
    }
    double times[2] = {0.0, 0.0};
    const ssize_t n = read(fd[0], times, sizeof times);
    close(fd[0]);
    close(fd[1]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (n != sizeof times || status != 0) state.SkipWithError("child failed");
    state.SetIterationTime(times[0]);
    cpu += times[1];
  }
  state.counters["cpu_ms"] = benchmark::Counter(1e3 * cpu / static_cast<double>(state.iterations()));
}

// Every expression of every kernel (biped::DeriveBiped), first time in a process.
void BM_G1DeriveCold(benchmark::State& state) {
  G1();
  RunCold(state, [] { benchmark::DoNotOptimize(biped::DeriveBiped(G1()).r_cg.x); });
}
BENCHMARK(BM_G1DeriveCold)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

// What `bipedgen derive --robot unitree_g1_12dof.urdf` computes before writing:
// the derivation and all 12 kernels emitted, first time in a process.
void BM_G1GenerateAllKernelsCold(benchmark::State& state) {
  G1();
  RunCold(state, [] { benchmark::DoNotOptimize(derive::GenerateKernels(G1()).files.size()); });
}
BENCHMARK(BM_G1GenerateAllKernelsCold)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_G1DeriveWarm(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(biped::DeriveBiped(G1()).r_cg.x);
}
BENCHMARK(BM_G1DeriveWarm)->Unit(benchmark::kMillisecond);

// Scaling: a leg of n joints (axes z, x, y, y, ... repeating), CG and the ZMP
// of eq. (5) and (6) with the chain-rule accelerations, emitted as one kernel.
int DeriveChain(int n) {
  using biped::Vec3;
  std::vector<Expr> q, qd, qdd;
  symbolic::RateMap rates;
  const Expr gZ = Expr::Symbol("gZ");
  std::vector<biped::PointMassState<Expr>> masses;
  std::vector<Expr> flat;
  std::array<Vec3<Expr>, 2> feet;
  for (int leg = 0; leg < 2; ++leg) {
    biped::Rot3<Expr> r = biped::Rot3<Expr>::Identity();
    Vec3<Expr> p{Expr(0.0), Expr(leg == 0 ? 0.031 : -0.031), Expr(-0.025)};
    for (int k = 0; k < n; ++k) {
      const std::string s = std::to_string(leg) + "_" + std::to_string(k);
      q.push_back(Expr::Symbol("q" + s));
      qd.push_back(Expr::Symbol("qd" + s));
      qdd.push_back(Expr::Symbol("qdd" + s));
      rates[q.back()] = qd.back();
      rates[qd.back()] = qdd.back();
      const model::Axis axis = k % 4 == 0 ? model::Axis::kZ : k % 4 == 1 ? model::Axis::kX : model::Axis::kY;
      r = biped::RotateAbout(r, axis, q.back());
      const Expr l = Expr::Symbol("l" + s), m = Expr::Symbol("m" + s);
      const Vec3<Expr> com = p + r * Vec3<Expr>{Expr(0.0), Expr(0.0), Expr(-0.5) * l};
      p = p + r * Vec3<Expr>{Expr(0.0), Expr(0.0), Expr(-1.0) * l};
      masses.push_back({m, com, {}});
      flat.insert(flat.end(), {com.x, com.y, com.z});
    }
    feet[leg] = p;
  }
  flat.insert(flat.end(), {feet[0].x, feet[0].y, feet[0].z});
  const std::vector<Expr> vel = symbolic::TimeDerivative(flat, rates);
  const std::vector<Expr> acc = symbolic::TimeDerivative(vel, rates);
  const std::size_t nf = acc.size() - 3;
  const Vec3<Expr> a_R{-acc[nf], -acc[nf + 1], -acc[nf + 2]};
  Expr mass = 0.0;
  Vec3<Expr> mr, ma;
  for (std::size_t i = 0; i < masses.size(); ++i) {
    masses[i].a = a_R + Vec3<Expr>{acc[3 * i], acc[3 * i + 1], acc[3 * i + 2]};
    mass += masses[i].m;
    mr += masses[i].m * masses[i].p;
    ma += masses[i].m * masses[i].a;
  }
  const Vec3<Expr> cg = (Expr(1.0) / mass) * mr, a_cg = (Expr(1.0) / mass) * ma;
  const Expr Oz_R = Expr(0.039) - feet[0].z, load = a_cg.z - gZ;
  const auto zmp5 = biped::ZmpFromPointMasses(masses, Oz_R, gZ, mass * load);
  const auto zmp6 = biped::ZmpFromCg(cg, a_cg, Oz_R + cg.z, load);
  symbolic::KernelSpec spec;
  spec.name = "Chain";
  std::vector<Expr> params;
  for (const auto& pm : masses) params.push_back(pm.m);
  spec.arguments = {{"q", q, {}, ""}, {"qd", qd, {}, ""}, {"qdd", qdd, {}, ""}};
  std::vector<Expr> other = symbolic::FreeSymbols(std::vector<Expr>{zmp5[0], zmp5[1], zmp6[0], zmp6[1], cg.x});
  std::vector<Expr> rest;
  for (const Expr& e : other)
    if (std::find(q.begin(), q.end(), e) == q.end() && std::find(qd.begin(), qd.end(), e) == qd.end() &&
        std::find(qdd.begin(), qdd.end(), e) == qdd.end())
      rest.push_back(e);
  spec.arguments.push_back({"params", rest, {}, ""});
  spec.outputs = {{"zmp5_x", zmp5[0], ""}, {"zmp5_y", zmp5[1], ""}, {"zmp6_x", zmp6[0], ""},
                  {"zmp6_y", zmp6[1], ""}, {"cg_x", cg.x, ""},      {"cg_y", cg.y, ""}};
  for (const Expr& den : {mass, load}) spec.denominators[den] = {symbolic::DivisionReason::Kind::kBounded, "bench"};
  return symbolic::Emit(spec).ops.total_arithmetic();
}

void BM_ChainScaling(benchmark::State& state) {
  int ops = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ops = DeriveChain(static_cast<int>(state.range(0))));
  state.counters["joints_per_leg"] = static_cast<double>(state.range(0));
  state.counters["arith_ops"] = ops;
}
BENCHMARK(BM_ChainScaling)->Arg(6)->Arg(12)->Arg(24)->Arg(48)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bipedgen

int main(int argc, char** argv) {
  bipedgen::symbolic::KeepLargeBuffersMapped();  // as bipedgen and bipedgen-derive do
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
