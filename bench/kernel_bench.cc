// Kernels in controllers (issue 8):   kernel_bench [Google Benchmark flags]
// ns per evaluation of the benchmark's core and full kernels (../shared/BENCHMARK.md)
// and of the controller tick, against the hand-written Eigen core kernel and,
// when the build was configured with -DBIPEDGEN_ANCHOR_DIR=<dir> (bench/run_anchors.sh),
// the SymPy and GiNaC kernels emitted by ../shared/anchors and our kernels
// compiled with the same flags as those (BIPEDGEN_ANCHOR_CFLAGS, -O2).
//
// One benchmark iteration is one pass over 10^6 distinct random inputs
// (q within +-0.4 rad, qd +-2 rad/s, qdd +-10 rad/s^2, the default parameters);
// run with --benchmark_repetitions=N --benchmark_enable_random_interleaving=true
// so every kernel's passes are interleaved in one run, and compare medians.
//
//   kernel_bench --instructions NAME N   evaluates NAME on N inputs and exits
//   (for valgrind --tool=callgrind: instructions per evaluation are the
//   difference to the Null kernel, divided by N); --list prints the names;
//   --check compares every kernel with CoreLeft or FullLeft on 10^4 inputs.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bench/eigen_reference.h"
#include <bipedgen/bench_kernels/bench_kernels.h>  // CoreLeft, FullLeft: emitted by the bench build
#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/runtime/controller.h>

using KernelFn = void (*)(const double*, const double*, const double*, const double*, double*);

#ifdef BIPEDGEN_HAVE_O2_COPIES
// bench_kernels/core_left.cc and full_left.cc compiled with BIPEDGEN_ANCHOR_CFLAGS
// into namespace kernels_o2 (bench/CMakeLists.txt).
namespace bipedgen::kernels_o2 {
void CoreLeft(const double* q, const double* qd, const double* qdd, const double* params, double* out) noexcept;
void FullLeft(const double* q, const double* qd, const double* qdd, const double* params, double* out) noexcept;
}  // namespace bipedgen::kernels_o2
#endif
// bench/kernel_sincos.cc: the kernels' own batch of the 12 sines and cosines.
namespace bipedgen::bench {
void KernelSincos12(const double* q, const double* qd, const double* qdd, const double* p, double* out);
}  // namespace bipedgen::bench
extern "C" {
#ifdef BIPEDGEN_HAVE_SYMPY_CORE
void bipedgen_anchor_sympy_core(const double* q, const double* qd, const double* qdd, const double* params,
                                double* out);
#endif
#ifdef BIPEDGEN_HAVE_SYMPY_FULL
void bipedgen_anchor_sympy_full(const double* q, const double* qd, const double* qdd, const double* params,
                                double* out);
#endif
#ifdef BIPEDGEN_HAVE_GINAC_CORE
void bipedgen_anchor_ginac_core(const double* q, const double* qd, const double* qdd, const double* params,
                                double* out);
#endif
}

namespace {

namespace k = bipedgen::kernels;
namespace rt = bipedgen::runtime;

constexpr long kInputs = 1000000;

// The inputs, generated once, distinct: q, qd, qdd per evaluation.
const std::vector<rt::JointState>& Inputs(long n = kInputs) {
  static std::vector<rt::JointState> inputs;
  if (static_cast<long>(inputs.size()) < n) {
    inputs.resize(n);
    std::mt19937_64 rng(20110613);
    std::uniform_real_distribution<double> q(-0.4, 0.4), qd(-2.0, 2.0), qdd(-10.0, 10.0);
    for (rt::JointState& js : inputs)
      for (int i = 0; i < rt::kJointCount; ++i) js.q[i] = q(rng), js.qd[i] = qd(rng), js.qdd[i] = qdd(rng);
  }
  return inputs;
}

// The tick: left foot standing in single support (its Balance kernel), the
// controller's margin and reactions around it.
void TickLeft(const double* q, const double* qd, const double* qdd, const double*, double* out) {
  static const rt::ControllerModel model = rt::DefaultControllerModel();
  static rt::ControllerWorkspace ws;
  rt::JointState js;  // a controller reads its joints into one of these
  std::memcpy(js.q.data(), q, sizeof js.q);
  std::memcpy(js.qd.data(), qd, sizeof js.qd);
  std::memcpy(js.qdd.data(), qdd, sizeof js.qdd);
  out[0] = rt::Tick(model, js, {bipedgen::model::Side::kLeft, false}, ws).margin.signed_distance;
}

// Does nothing, out of line: callgrind's baseline for the loop around a kernel.
[[gnu::noinline]] void NullKernel(const double* q, const double*, const double*, const double*, double* out) {
  out[0] = q[0];
  benchmark::ClobberMemory();
}

// The trigonometric floor every core kernel pays: sin and cos of the 12 angles.
[[gnu::noinline]] void Sincos12(const double* q, const double*, const double*, const double*, double* out) {
  for (int i = 0; i < 12; ++i) {
    const double a = q[i];  // in a register, so gcc merges the pair into one sincos as in the kernels
    out[i] = std::sin(a);
    out[12 + i] = std::cos(a);
  }
}

struct Kernel {
  const char* name;
  KernelFn fn;
  int n_out;
};

std::vector<Kernel> Kernels() {
  std::vector<Kernel> ks = {
      {"CoreLeft", k::CoreLeft, k::CoreOut::kCount},
      {"EigenCoreLeft", bipedgen::bench::EigenCoreLeft, k::CoreOut::kCount},
      {"FullLeft", k::FullLeft, k::FullOut::kCount},
      {"BalanceLeft", k::BalanceLeft, k::BalanceOut::kCount},
      {"Tick", TickLeft, 1},
      {"Sincos12", Sincos12, 24},
      {"Sincos12Kernels", bipedgen::bench::KernelSincos12, 24},
  };
#ifdef BIPEDGEN_HAVE_O2_COPIES
  ks.push_back({"CoreLeft_anchorflags", bipedgen::kernels_o2::CoreLeft, k::CoreOut::kCount});
  ks.push_back({"FullLeft_anchorflags", bipedgen::kernels_o2::FullLeft, k::FullOut::kCount});
#endif
#ifdef BIPEDGEN_HAVE_SYMPY_CORE
  ks.push_back({"SymPyCore", bipedgen_anchor_sympy_core, k::CoreOut::kCount});
#endif
#ifdef BIPEDGEN_HAVE_SYMPY_FULL
  ks.push_back({"SymPyFull", bipedgen_anchor_sympy_full, k::FullOut::kCount});
#endif
#ifdef BIPEDGEN_HAVE_GINAC_CORE
  ks.push_back({"GiNaCCore", bipedgen_anchor_ginac_core, k::CoreOut::kCount});
#endif
  return ks;
}

// One pass over n inputs, as ../shared/anchors/sympy/bench.c does.
double Pass(const Kernel& kernel, long n) {
  const std::vector<rt::JointState>& in = Inputs(n);
  double out[64] = {}, acc = 0.0;
  for (long i = 0; i < n; ++i) {
    const rt::JointState& js = in[i];
    kernel.fn(js.q.data(), js.qd.data(), js.qdd.data(), k::kDefaultParameters, out);
    acc += out[i % kernel.n_out];
  }
  return acc;
}

void BM_Kernel(benchmark::State& state, Kernel kernel) {
  Inputs();  // generated before the first timed pass
  for (auto _ : state) benchmark::DoNotOptimize(Pass(kernel, kInputs));
  state.counters["ns_per_eval"] = benchmark::Counter(static_cast<double>(kInputs),
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Kernel> kernels = Kernels();
  if (argc >= 2 && !std::strcmp(argv[1], "--list")) {
    for (const Kernel& kn : kernels) std::printf("%s\n", kn.name);
    return 0;
  }
  if (argc >= 2 && !std::strcmp(argv[1], "--check")) {
    // Every core-shaped and full-shaped kernel against the generated one, on 10^4 inputs.
    const std::vector<rt::JointState>& in = Inputs(10000);
    for (const Kernel& kn : kernels) {
      const Kernel* ref = kn.n_out == k::CoreOut::kCount ? &kernels[0] : kn.n_out == k::FullOut::kCount ? &kernels[2] : nullptr;
      if (ref == nullptr || ref == &kn) continue;
      // Worst relative difference per output, and how many inputs differ by more than 1e-9.
      std::vector<double> worst(kn.n_out, 0.0);
      std::vector<long> off(kn.n_out, 0), off_loaded(kn.n_out, 0);  // ... with that foot's R_Z above the guard
      double a[64], b[64];
      for (const rt::JointState& js : in) {
        kn.fn(js.q.data(), js.qd.data(), js.qdd.data(), k::kDefaultParameters, a);
        ref->fn(js.q.data(), js.qd.data(), js.qdd.data(), k::kDefaultParameters, b);
        for (int i = 0; i < kn.n_out; ++i) {
          const double e = std::abs(a[i] - b[i]) / std::max(1.0, std::abs(b[i]));
          worst[i] = std::max(worst[i], e);
          off[i] += e > 1e-9;
          const bool loaded = i < k::FullOut::kRZ_L || b[k::FullOut::kRZ_L + (i - k::FullOut::kRZ_L) % 2] > k::kContactLoadThreshold;
          off_loaded[i] += e > 1e-9 && loaded;
        }
      }
      const int w = static_cast<int>(std::max_element(worst.begin(), worst.end()) - worst.begin());
      std::printf("%-22s vs %-10s max |diff| / max(1, |ref|) = %.3g (%s)\n", kn.name, ref->name, worst[w],
                  k::kFullLeftOutputNames[w]);
      for (int i = 0; i < kn.n_out; ++i)
        if (off[i] > 0)
          std::printf("    %-8s differs by more than 1e-9 on %ld of %zu inputs (worst %.3g), %ld of them with R_Z above %g N\n",
                      k::kFullLeftOutputNames[i], off[i], in.size(), worst[i], off_loaded[i], k::kContactLoadThreshold);
    }
    return 0;
  }
  if (argc >= 4 && !std::strcmp(argv[1], "--instructions")) {
    const long n = std::atol(argv[3]);
    std::vector<Kernel> all = kernels;
    all.push_back({"Null", NullKernel, 1});  // the baseline: inputs, loop and call
    for (const Kernel& kn : all)
      if (!std::strcmp(kn.name, argv[2])) {
        Inputs(n);
        std::printf("%s: %ld evaluations, checksum %.6e\n", kn.name, n, Pass(kn, n));
        return 0;
      }
    std::fprintf(stderr, "no kernel %s (--list)\n", argv[2]);
    return 2;
  }
  for (const Kernel& kn : kernels)
    benchmark::RegisterBenchmark(kn.name, BM_Kernel, kn)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
