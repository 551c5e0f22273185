// Every kernel (kBatchKernels, each with its own arguments): NameBatch over n
// samples in structure-of-arrays layout equals n calls of Name, bit for bit (memcmp),
// for n = 0, 1, odd sizes, sizes around the 4-sample block, and a large n; and
// at the angles where the blocks' vector sine and cosine could differ from
// the per-sample kernel's scalar routine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <iterator>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/generated/biped_kernels.h>

namespace {

namespace k = bipedgen::kernels;
using Kernel = k::BatchKernel;  // the table of the batch kernels, generated/biped_kernels.h

// n random samples of every argument of one kernel, each argument
// sample-major (AoS, what the kernel reads) and its transpose (SoA, what the
// batch reads).
struct Samples {
  int n = 0;
  std::vector<std::vector<double>> aos, soa;  // per argument
};

std::vector<double> Transpose(const std::vector<double>& aos, int n, int width) {
  std::vector<double> soa(aos.size());
  for (int s = 0; s < n; ++s)
    for (int e = 0; e < width; ++e) soa[static_cast<std::size_t>(e) * n + s] = aos[static_cast<std::size_t>(s) * width + e];
  return soa;
}

// The argument's index by name, or -1.
int Argument(const Kernel& kernel, std::string_view name) {
  for (int a = 0; a < kernel.arguments; ++a)
    if (name == kernel.argument_names[a]) return a;
  return -1;
}

void Retranspose(const Kernel& kernel, Samples& s) {
  for (int a = 0; a < kernel.arguments; ++a) s.soa[a] = Transpose(s.aos[a], s.n, kernel.argument_sizes[a]);
}

// Values by argument: angles, speeds and accelerations of the gait's order,
// the parameters +-10 % about the robot's (gZ keeps its sign), reactions of
// tens of newtons, contact points within a foot's size.
Samples Random(const Kernel& kernel, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), speed(-3.0, 3.0), accel(-15.0, 15.0), scale(0.9, 1.1),
      force(-20.0, 20.0), point(-0.1, 0.1), other(-1.0, 1.0);
  Samples s;
  s.n = n;
  s.aos.resize(static_cast<std::size_t>(kernel.arguments));
  s.soa.resize(static_cast<std::size_t>(kernel.arguments));
  for (int a = 0; a < kernel.arguments; ++a) {
    const std::string_view name = kernel.argument_names[a];
    const int width = kernel.argument_sizes[a];
    for (int i = 0; i < n; ++i) {
      for (int e = 0; e < width; ++e) {
        double v = 0.0;
        if (name == "q") v = angle(rng);
        else if (name == "qd") v = speed(rng);
        else if (name == "qdd") v = accel(rng);
        else if (name == "params") v = k::kDefaultParameters[e] * scale(rng);
        else if (name == "reactions") v = force(rng);
        else if (name == "contacts") v = point(rng);
        else v = other(rng);
        s.aos[a].push_back(v);
      }
    }
  }
  Retranspose(kernel, s);
  return s;
}

// The per-sample kernel's outputs, in SoA layout.
std::vector<double> PerSample(const Kernel& kernel, const Samples& s) {
  std::vector<double> row(static_cast<std::size_t>(kernel.outputs)), aos;
  std::vector<const double*> args(static_cast<std::size_t>(kernel.arguments));
  for (int i = 0; i < s.n; ++i) {
    for (int a = 0; a < kernel.arguments; ++a) args[a] = s.aos[a].data() + static_cast<std::size_t>(i) * kernel.argument_sizes[a];
    kernel.single(args.data(), row.data());
    aos.insert(aos.end(), row.begin(), row.end());
  }
  return Transpose(aos, s.n, kernel.outputs);
}

std::vector<double> Batched(const Kernel& kernel, const Samples& s) {
  std::vector<double> out(static_cast<std::size_t>(kernel.outputs) * s.n, -1.0);
  std::vector<const double*> args(static_cast<std::size_t>(kernel.arguments));
  for (int a = 0; a < kernel.arguments; ++a) args[a] = s.soa[a].data();
  kernel.batch(s.n, args.data(), out.data());
  return out;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Every kernel of the folder has its batch form in the table, with the
// arguments its Dims name.
TEST(KernelBatch, TheTableHoldsEveryKernel) {
  std::set<std::string> table;
  for (const Kernel& kernel : k::kBatchKernels) {
    table.insert(kernel.name);
    EXPECT_GE(Argument(kernel, "q"), 0) << kernel.name;
    EXPECT_EQ(kernel.argument_sizes[Argument(kernel, "q")], k::kNumJoints) << kernel.name;
    EXPECT_EQ(kernel.argument_sizes[Argument(kernel, "params")], k::kNumParameters) << kernel.name;
  }
  for (const char* name : k::kKernelNames) EXPECT_EQ(table.count(name), 1u) << name;
  EXPECT_EQ(table.size(), std::size(k::kKernelNames));
}

TEST(KernelBatch, EqualsThePerSampleKernelBitForBit) {
  for (const Kernel& kernel : k::kBatchKernels) {
    for (int n : {0, 1, 2, 3, 4, 5, 7, 8, 9, 13, 31, 64, 257, 10001}) {
      const Samples s = Random(kernel, n, 1000u + static_cast<unsigned>(n));
      EXPECT_TRUE(SameBits(PerSample(kernel, s), Batched(kernel, s))) << kernel.name << " n=" << n;
    }
  }
}

// The angles where the vector sine and cosine could part from the scalar
// routine: zeros (sin(-0) = -0), subnormal and tiny, next to multiples of
// pi/4 (the octant and quadrant boundaries of the reduction), both sides of
// the fast path's end 2^19 pi/2 (beyond it the C library takes over, lane by
// lane), and large arguments.
std::vector<double> EdgeAngles() {
  std::vector<double> e = {0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, -1e-310, 1e-300, -1e-20, 1e-8,
                           1e5, -1e5, 1e22, -1e22, 1e6, -2e6, 1e300};
  for (int q = -8; q <= 8; ++q) {
    const double x = static_cast<double>(q * (3.14159265358979323846264338327950288L / 4));
    e.push_back(x);
    e.push_back(std::nextafter(x, -INFINITY));
    e.push_back(std::nextafter(x, INFINITY));
  }
  for (double end : {8.23549666335736e+05, -8.23549666335736e+05}) {
    e.push_back(end);
    e.push_back(std::nextafter(end, 0.0));
    e.push_back(std::nextafter(end, 2 * end));
  }
  return e;
}

TEST(KernelBatch, EqualsAtTheSineAndCosineEdgeCases) {
  const std::vector<double> edges = EdgeAngles();
  const int m = static_cast<int>(edges.size());
  const int J = k::kNumJoints;
  for (const Kernel& kernel : k::kBatchKernels) {
    const int q = Argument(kernel, "q");
    ASSERT_GE(q, 0) << kernel.name;
    // Every edge in every joint and every lane of a block, and in the tail.
    Samples s = Random(kernel, 4 * m + 3, 7u);
    for (int i = 0; i < s.n; ++i)
      for (int j = 0; j < J; ++j) s.aos[q][static_cast<std::size_t>(i) * J + j] = edges[(i / 4 + 5 * j + i % 4) % m];
    Retranspose(kernel, s);
    EXPECT_TRUE(SameBits(PerSample(kernel, s), Batched(kernel, s))) << kernel.name;
    // One edge in one joint at a time, the others ordinary: a lane beyond the
    // fast path beside lanes on it.
    for (int e = 0; e < m; ++e) {
      Samples t = Random(kernel, 9, 11u + static_cast<unsigned>(e));
      t.aos[q][static_cast<std::size_t>(e % 9) * J + static_cast<std::size_t>(e % J)] = edges[e];
      Retranspose(kernel, t);
      EXPECT_TRUE(SameBits(PerSample(kernel, t), Batched(kernel, t))) << kernel.name << " angle " << edges[e];
    }
  }
}

// The comparison can fail: one input moved by 1e-9 rad in one sample, in a
// SIMD block and in the scalar tail, changes the batch's outputs.
TEST(KernelBatch, ComparisonFailsOnAPerturbedInput) {
  for (const Kernel& kernel : k::kBatchKernels) {
    const int q = Argument(kernel, "q");
    ASSERT_GE(q, 0) << kernel.name;
    for (int sample : {2, 9}) {  // n = 10: blocks [0, 8), tail 8..9
      Samples s = Random(kernel, 10, 99u);
      const std::vector<double> expected = PerSample(kernel, s);
      s.soa[q][static_cast<std::size_t>(3) * s.n + sample] += 1e-9;  // q[3] (the left knee) of that sample
      EXPECT_FALSE(SameBits(expected, Batched(kernel, s))) << kernel.name << " sample " << sample;
    }
  }
}

}  // namespace
