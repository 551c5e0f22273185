// Every kernel with a batch variant (kBatchKernels): NameBatch over n samples
// in structure-of-arrays layout equals n calls of Name, bit for bit (memcmp),
// for n = 0, 1, odd sizes, sizes around the 4-sample block, and a large n; and
// at the angles where the blocks' vector sine and cosine could differ from
// the per-sample kernel's scalar routine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <bipedgen/generated/biped_kernels.h>

namespace {

namespace k = bipedgen::kernels;
using Kernel = k::BatchKernel;  // the table of the batch kernels, generated/biped_kernels.h

// n random samples, each argument sample-major (AoS, what the kernel reads)
// and its transpose (SoA, what the batch reads).
struct Samples {
  int n;
  std::vector<double> q, qd, qdd, p;  // AoS
  std::vector<double> sq, sqd, sqdd, sp;  // SoA
};

std::vector<double> Transpose(const std::vector<double>& aos, int n, int width) {
  std::vector<double> soa(aos.size());
  for (int s = 0; s < n; ++s)
    for (int e = 0; e < width; ++e) soa[static_cast<std::size_t>(e) * n + s] = aos[static_cast<std::size_t>(s) * width + e];
  return soa;
}

Samples Random(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), speed(-3.0, 3.0), accel(-15.0, 15.0), scale(0.9, 1.1);
  Samples s{n, {}, {}, {}, {}, {}, {}, {}, {}};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < k::kNumJoints; ++j) {
      s.q.push_back(angle(rng));
      s.qd.push_back(speed(rng));
      s.qdd.push_back(accel(rng));
    }
    for (int j = 0; j < k::kNumParameters; ++j) {
      // gZ keeps its sign; the lengths and masses vary by +-10%.
      s.p.push_back(k::kDefaultParameters[j] * scale(rng));
    }
  }
  s.sq = Transpose(s.q, n, k::kNumJoints);
  s.sqd = Transpose(s.qd, n, k::kNumJoints);
  s.sqdd = Transpose(s.qdd, n, k::kNumJoints);
  s.sp = Transpose(s.p, n, k::kNumParameters);
  return s;
}

// The per-sample kernel's outputs, in SoA layout.
std::vector<double> PerSample(const Kernel& kernel, const Samples& s) {
  std::vector<double> row(static_cast<std::size_t>(kernel.outputs)), aos;
  for (int i = 0; i < s.n; ++i) {
    kernel.single(&s.q[i * k::kNumJoints], &s.qd[i * k::kNumJoints], &s.qdd[i * k::kNumJoints],
                  &s.p[i * k::kNumParameters], row.data());
    aos.insert(aos.end(), row.begin(), row.end());
  }
  return Transpose(aos, s.n, kernel.outputs);
}

std::vector<double> Batched(const Kernel& kernel, const Samples& s) {
  std::vector<double> out(static_cast<std::size_t>(kernel.outputs) * s.n, -1.0);
  kernel.batch(s.n, s.sq.data(), s.sqd.data(), s.sqdd.data(), s.sp.data(), out.data());
  return out;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

TEST(KernelBatch, EqualsThePerSampleKernelBitForBit) {
  for (const Kernel& kernel : k::kBatchKernels) {
    for (int n : {0, 1, 2, 3, 4, 5, 7, 8, 9, 13, 31, 64, 257, 10001}) {
      const Samples s = Random(n, 1000u + static_cast<unsigned>(n));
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
  for (const Kernel& kernel : k::kBatchKernels) {
    // Every edge in every joint and every lane of a block, and in the tail.
    Samples s = Random(4 * m + 3, 7u);
    for (int i = 0; i < s.n; ++i)
      for (int j = 0; j < k::kNumJoints; ++j) s.q[i * k::kNumJoints + j] = edges[(i / 4 + 5 * j + i % 4) % m];
    s.sq = Transpose(s.q, s.n, k::kNumJoints);
    EXPECT_TRUE(SameBits(PerSample(kernel, s), Batched(kernel, s))) << kernel.name;
    // One edge in one joint at a time, the others ordinary: a lane beyond the
    // fast path beside lanes on it.
    for (int e = 0; e < m; ++e) {
      Samples t = Random(9, 11u + static_cast<unsigned>(e));
      t.q[static_cast<std::size_t>(e % 9) * k::kNumJoints + static_cast<std::size_t>(e % k::kNumJoints)] = edges[e];
      t.sq = Transpose(t.q, t.n, k::kNumJoints);
      EXPECT_TRUE(SameBits(PerSample(kernel, t), Batched(kernel, t))) << kernel.name << " angle " << edges[e];
    }
  }
}

// The comparison can fail: one input moved by 1e-9 rad in one sample, in a
// SIMD block and in the scalar tail, changes the batch's outputs.
TEST(KernelBatch, ComparisonFailsOnAPerturbedInput) {
  for (const Kernel& kernel : k::kBatchKernels) {
    for (int sample : {2, 9}) {  // n = 10: blocks [0, 8), tail 8..9
      Samples s = Random(10, 99u);
      const std::vector<double> expected = PerSample(kernel, s);
      s.sq[static_cast<std::size_t>(3) * s.n + sample] += 1e-9;  // q[3] (a knee) of that sample
      EXPECT_FALSE(SameBits(expected, Batched(kernel, s))) << kernel.name << " sample " << sample;
    }
  }
}

}  // namespace
