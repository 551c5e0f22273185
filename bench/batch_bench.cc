// Batch kernels (issue 21):   batch_bench [reps]
// Per kernel (kBatchKernels, each with its own arguments; the Right ones
// mirror the Left ones and are left out) and N = 1000, 10000: ns per sample of NameBatch over N samples (structure of arrays) and
// of a loop of N calls of Name (each sample's arguments contiguous), interleaved in one run; prints
// the medians over reps and their ratio, by wall time and by the thread's CPU
// time. Inputs as kernel_bench's (q within
// +-0.4 rad, qd +-2 rad/s, qdd +-10 rad/s^2, the default parameters), the
// reactions within +-20 N and the contact points within +-0.1 m.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string_view>
#include <time.h>
#include <vector>

#include <bipedgen/generated/biped_kernels.h>

namespace {

namespace k = bipedgen::kernels;
using Kernel = k::BatchKernel;  // the table of the batch kernels, generated/biped_kernels.h

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The calling thread's CPU time [ns].
double ThreadCpuNs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

volatile double sink;

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 21;
  std::printf("%-20s %6s %12s %12s %7s %12s %12s %7s\n", "kernel", "N", "loop ns/smp", "batch ns/smp", "ratio",
              "loop cpu ns", "batch cpu ns", "ratio");
  for (const Kernel& kernel : k::kBatchKernels) {
    if (std::string_view(kernel.name).ends_with("Right")) continue;  // the Right ones mirror the Left ones
    for (int n : {1000, 10000}) {
      std::mt19937_64 rng(42);
      std::uniform_real_distribution<double> angle(-0.4, 0.4), speed(-2.0, 2.0), accel(-10.0, 10.0),
          force(-20.0, 20.0), point(-0.1, 0.1);
      const int A = kernel.arguments, O = kernel.outputs;
      // Each argument in SoA (the batch's) and sample-major (the loop's).
      std::vector<std::vector<double>> soa(A), aos(A);
      for (int a = 0; a < A; ++a) {
        const std::string_view name = kernel.argument_names[a];
        const int w = kernel.argument_sizes[a];
        soa[a].resize(static_cast<std::size_t>(w) * n);
        aos[a].resize(soa[a].size());
        for (int e = 0; e < w; ++e) {
          for (int s = 0; s < n; ++s) {
            double v = name == "q" ? angle(rng)
                       : name == "qd" ? speed(rng)
                       : name == "qdd" ? accel(rng)
                       : name == "params" ? k::kDefaultParameters[e]
                       : name == "reactions" ? force(rng)
                                             : point(rng);
            soa[a][static_cast<std::size_t>(e) * n + s] = v;
            aos[a][static_cast<std::size_t>(s) * w + e] = v;
          }
        }
      }
      std::vector<const double*> batch_args(A), args(A);
      for (int a = 0; a < A; ++a) batch_args[a] = soa[a].data();
      std::vector<double> out(static_cast<std::size_t>(O) * n);
      // Wall time, and the thread's CPU time: on a shared host a pass longer
      // than the scheduler's slice (a few ms) is stretched by other
      // processes' turns in wall time, not in CPU time.
      std::vector<double> loop_ns, batch_ns, loop_cpu, batch_cpu;
      using Clock = std::chrono::steady_clock;
      for (int r = 0; r < reps; ++r) {
        const double c0 = ThreadCpuNs();
        auto t0 = Clock::now();
        for (int s = 0; s < n; ++s) {
          for (int a = 0; a < A; ++a) args[a] = &aos[a][static_cast<std::size_t>(s) * kernel.argument_sizes[a]];
          kernel.single(args.data(), &out[static_cast<std::size_t>(s) * O]);
        }
        auto t1 = Clock::now();
        const double c1 = ThreadCpuNs();
        sink = out[0];
        kernel.batch(n, batch_args.data(), out.data());
        auto t2 = Clock::now();
        const double c2 = ThreadCpuNs();
        sink = out[0];
        loop_ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
        batch_ns.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / n);
        loop_cpu.push_back((c1 - c0) / n);
        batch_cpu.push_back((c2 - c1) / n);
      }
      const double l = Median(loop_ns), b = Median(batch_ns), lc = Median(loop_cpu), bc = Median(batch_cpu);
      std::printf("%-20s %6d %12.1f %12.1f %6.2fx %12.1f %12.1f %6.2fx\n", kernel.name, n, l, b, l / b, lc, bc,
                  lc / bc);
    }
  }
  return 0;
}
