// Every kernel with a batch variant: NameBatch over n samples in
// structure-of-arrays layout equals n calls of Name, bit for bit (memcmp), for
// n = 0, 1, odd sizes, sizes around the 4-sample block, and a large n.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "generated/biped_kernels.h"

namespace {

namespace k = bipedgen::kernels;
using Single = void (*)(const double*, const double*, const double*, const double*, double*) noexcept;
using Batch = void (*)(int, const double*, const double*, const double*, const double*, double*) noexcept;

struct Kernel {
  const char* name;
  Single single;
  Batch batch;
  int outputs;
};

const Kernel kKernels[] = {
    {"BalanceLeft", k::BalanceLeft, k::BalanceLeftBatch, k::BalanceLeftDims::kOut},
    {"BalanceRight", k::BalanceRight, k::BalanceRightBatch, k::BalanceRightDims::kOut},
    {"ZmpSensitivityLeft", k::ZmpSensitivityLeft, k::ZmpSensitivityLeftBatch, k::ZmpSensitivityLeftDims::kOut},
    {"ZmpSensitivityRight", k::ZmpSensitivityRight, k::ZmpSensitivityRightBatch, k::ZmpSensitivityRightDims::kOut},
};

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
  for (const Kernel& kernel : kKernels) {
    for (int n : {0, 1, 2, 3, 4, 5, 7, 8, 9, 13, 31, 64, 257, 10001}) {
      const Samples s = Random(n, 1000u + static_cast<unsigned>(n));
      EXPECT_TRUE(SameBits(PerSample(kernel, s), Batched(kernel, s))) << kernel.name << " n=" << n;
    }
  }
}

// Angles near multiples of pi/2, zero and -0, and beyond the fast sine path:
// the cases where a different sin/cos would show.
TEST(KernelBatch, EqualsAtTheSineAndCosineEdgeCases) {
  const double edges[] = {0.0, -0.0, 1.5707963267948966, -1.5707963267948966, 3.141592653589793, 1e-300, 1e6, -2e6};
  for (const Kernel& kernel : kKernels) {
    Samples s = Random(37, 7u);
    for (int i = 0; i < s.n; ++i)
      for (int j = 0; j < k::kNumJoints; ++j) s.q[i * k::kNumJoints + j] = edges[(i + j) % 8];
    s.sq = Transpose(s.q, s.n, k::kNumJoints);
    EXPECT_TRUE(SameBits(PerSample(kernel, s), Batched(kernel, s))) << kernel.name;
  }
}

// The comparison can fail: one input moved by 1e-9 rad in one sample, in a
// SIMD block and in the scalar tail, changes the batch's outputs.
TEST(KernelBatch, ComparisonFailsOnAPerturbedInput) {
  for (const Kernel& kernel : kKernels) {
    for (int sample : {2, 9}) {  // n = 10: blocks [0, 8), tail 8..9
      Samples s = Random(10, 99u);
      const std::vector<double> expected = PerSample(kernel, s);
      s.sq[static_cast<std::size_t>(3) * s.n + sample] += 1e-9;  // q[3] (a knee) of that sample
      EXPECT_FALSE(SameBits(expected, Batched(kernel, s))) << kernel.name << " sample " << sample;
    }
  }
}

}  // namespace
