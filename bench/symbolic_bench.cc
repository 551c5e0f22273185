// Speed of the expression engine alone (derive/symbolic, docs/symbolic.md):
//   symbolic_bench --benchmark_repetitions=5
// A planar-rotation chain of n joints stands in for a leg: its positions are
// sums of products of rotation entries (texts nest n deep and share long
// prefixes), its velocities and accelerations come from TimeDerivative. Each
// case reports the DAG's nodes and edges, so per-edge cost can be compared
// across n (the cost should grow with the edges, about linearly in n).
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include <bipedgen/derive/symbolic/traversal.h>
#include <bipedgen/derive/symbolic/zero_test.h>

namespace bipedgen::symbolic {
namespace {

struct Chain {
  std::vector<Expr> q, qd, qdd, lengths;
  std::vector<Expr> outputs;  // tip x, y and their accelerations, a ratio
  Expr denominator;
};

// n joints; positions of the tip and of every joint, their second time
// derivatives (chain rule), and a quotient of two sums as a division.
Chain MakeChain(int n) {
  Chain c;
  RateMap rates;
  Expr cx = 1, sx = 0;  // cos and sin of the accumulated angle, as a product chain
  Expr px = 0, py = 0, mass_x = 0;
  for (int k = 0; k < n; ++k) {
    const std::string s = std::to_string(k);
    c.q.push_back(Expr::Symbol("sq" + s));
    c.qd.push_back(Expr::Symbol("sqd" + s));
    c.qdd.push_back(Expr::Symbol("sqdd" + s));
    c.lengths.push_back(Expr::Symbol("sl" + s));
    rates[c.q.back()] = c.qd.back();
    rates[c.qd.back()] = c.qdd.back();
    const Expr ck = cos(c.q.back()), sk = sin(c.q.back());
    const Expr nx = cx * ck - sx * sk, ny = cx * sk + sx * ck;
    cx = nx;
    sx = ny;
    px = px + c.lengths.back() * cx;
    py = py + c.lengths.back() * sx;
    mass_x = mass_x + Expr::Rational(1, 2) * c.lengths.back() * px;
  }
  const std::vector<Expr> pos = {px, py, mass_x};
  const std::vector<Expr> vel = TimeDerivative(pos, rates);
  const std::vector<Expr> acc = TimeDerivative(vel, rates);
  c.denominator = acc[1] + 20;
  c.outputs = {px, py, acc[0], acc[1], mass_x / c.denominator};
  return c;
}

KernelSpec ChainSpec(const Chain& c) {
  KernelSpec spec;
  spec.name = "SymbolicChain";
  spec.arguments = {{"q", c.q, {}, ""}, {"qd", c.qd, {}, ""}, {"qdd", c.qdd, {}, ""}, {"l", c.lengths, {}, ""}};
  for (std::size_t i = 0; i < c.outputs.size(); ++i) spec.outputs.push_back({"out" + std::to_string(i), c.outputs[i], ""});
  spec.denominators[c.denominator] = {DivisionReason::Kind::kBounded, "bench"};
  spec.generator = "symbolic_bench";
  return spec;
}

void DagCounters(benchmark::State& state, std::span<const Expr> roots) {
  std::size_t nodes = 0, edges = 0;
  PostOrder(roots, [&](Expr e) {
    ++nodes;
    edges += e.args().size();
  });
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["edges"] = static_cast<double>(edges);
}

// Building and differentiating in the thread's default graph (after the first
// iteration the nodes exist: this is the hash-consing look-up path).
void BM_BuildChain(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(MakeChain(static_cast<int>(state.range(0))).outputs.size());
  Chain c = MakeChain(static_cast<int>(state.range(0)));
  DagCounters(state, c.outputs);
}
BENCHMARK(BM_BuildChain)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// The same into a graph of its own per iteration, freed after it: every node
// is made, none looked up (what a derivation in its own Graph pays).
void BM_BuildChainOwnGraph(benchmark::State& state) {
  for (auto _ : state) {
    Graph graph;
    GraphScope scope(graph);
    benchmark::DoNotOptimize(MakeChain(static_cast<int>(state.range(0))).outputs.size());
  }
}
BENCHMARK(BM_BuildChainOwnGraph)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_ScheduleChain(benchmark::State& state) {
  const Chain c = MakeChain(static_cast<int>(state.range(0)));
  const KernelSpec spec = ChainSpec(c);
  int ops = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ops = Schedule(spec).ops.total_arithmetic());
  state.counters["arith_ops"] = ops;
  DagCounters(state, c.outputs);
}
BENCHMARK(BM_ScheduleChain)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_EmitChain(benchmark::State& state) {
  const Chain c = MakeChain(static_cast<int>(state.range(0)));
  const KernelSpec spec = ChainSpec(c);
  for (auto _ : state) benchmark::DoNotOptimize(Emit(spec).source.size());
  DagCounters(state, c.outputs);
}
BENCHMARK(BM_EmitChain)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// ToString of a large DAG: every node's text is cut at 8192 characters, the
// sums' terms are sorted by text.
void BM_ToStringChain(benchmark::State& state) {
  const Chain c = MakeChain(static_cast<int>(state.range(0)));
  std::size_t length = 0;
  for (auto _ : state) benchmark::DoNotOptimize(length = c.outputs[3].ToString().size());
  state.counters["chars"] = static_cast<double>(length);
  DagCounters(state, std::span<const Expr>(&c.outputs[3], 1));
}
BENCHMARK(BM_ToStringChain)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// An identity the zero test must confirm by sampling (sin^2 + cos^2 - 1 over
// the chain's angles), and one its structural fast path decides.
void BM_TestZeroSampled(benchmark::State& state) {
  const Chain c = MakeChain(16);
  Expr f = Expr(-16);
  for (const Expr& q : c.q) f += square(sin(q + c.lengths[0])) + square(cos(q + c.lengths[0]));
  for (auto _ : state) benchmark::DoNotOptimize(TestZero(f).identically_zero);
}
BENCHMARK(BM_TestZeroSampled)->Unit(benchmark::kMicrosecond);

void BM_TestZeroDistributed(benchmark::State& state) {
  const Chain c = MakeChain(16);
  const Expr u = c.outputs[0], v = c.outputs[1];
  const Expr f = (u - v) + (v - u);
  for (auto _ : state) benchmark::DoNotOptimize(TestZero(f).identically_zero);
}
BENCHMARK(BM_TestZeroDistributed)->Unit(benchmark::kMicrosecond);

// Build, differentiate and emit in a fresh child process (an empty node pool,
// untouched memory): the first use in a process.
void BM_BuildAndEmitCold(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    int fd[2];
    if (pipe(fd) != 0) state.SkipWithError("pipe failed");
    const pid_t pid = fork();
    if (pid == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      const Chain c = MakeChain(n);
      const std::size_t size = Emit(ChainSpec(c)).source.size();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const ssize_t w = write(fd[1], &s, sizeof s);
      _exit(w == sizeof s && size > 0 ? 0 : 1);
    }
    double seconds = 0.0;
    const ssize_t r = read(fd[0], &seconds, sizeof seconds);
    close(fd[0]);
    close(fd[1]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (r != sizeof seconds || status != 0) state.SkipWithError("child failed");
    state.SetIterationTime(seconds);
  }
}
BENCHMARK(BM_BuildAndEmitCold)->Arg(8)->Arg(32)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
}  // namespace bipedgen::symbolic

BENCHMARK_MAIN();
