// The benchmark's kernels (Core and Full, docs/benchmarks.md), which the bench
// build emits into its build tree (bipedgen derive --bench-kernels): against
// the derivation they come from, against the product's Balance (whose first
// outputs are theirs), finite with Full's contact offsets exactly 0 where a
// foot carries no load, and their batch entry points bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <bipedgen/bench_kernels/bench_kernels.h>
#include <bipedgen/derive/biped/kernels.h>
#include "tests/kernels/kernel_harness.h"

namespace bipedgen::kernels_test {
namespace {

using model::Side;
namespace k = bipedgen::kernels;

using StateFn = void (*)(const double*, const double*, const double*, const double*, double*) noexcept;
using BatchFn = void (*)(int, const double*, const double*, const double*, const double*, double*) noexcept;

template <StateFn Fn>
void Run(const KernelInputs& in, double* out) {
  Fn(in.q.data(), in.qd.data(), in.qdd.data(), in.params.data(), out);
}

// In kBenchKernelNames order (= BuildBenchKernelSpecs order).
const CompiledKernel kBench[] = {
    {"CoreLeft", Family::kCore, Side::kLeft, k::CoreLeftDims::kOut, k::kCoreLeftOutputNames, &Run<&k::CoreLeft>},
    {"FullLeft", Family::kFull, Side::kLeft, k::FullLeftDims::kOut, k::kFullLeftOutputNames, &Run<&k::FullLeft>},
    {"CoreRight", Family::kCore, Side::kRight, k::CoreRightDims::kOut, k::kCoreRightOutputNames, &Run<&k::CoreRight>},
    {"FullRight", Family::kFull, Side::kRight, k::FullRightDims::kOut, k::kFullRightOutputNames, &Run<&k::FullRight>},
};
const BatchFn kBatch[] = {&k::CoreLeftBatch, &k::FullLeftBatch, &k::CoreRightBatch, &k::FullRightBatch};

const CompiledKernel& Bench(Family family, Side s1) {
  for (const CompiledKernel& kernel : kBench)
    if (kernel.family == family && kernel.s1 == s1) return kernel;
  throw std::logic_error("no such kernel");
}

constexpr int kStates = 200;
constexpr double kRelTol = 1e-12;

const std::vector<symbolic::KernelSpec>& BenchSpecs() {
  static const std::vector<symbolic::KernelSpec> specs = biped::BuildBenchKernelSpecs(DefaultDerived().derivation);
  return specs;
}

TEST(BenchKernels, SpecsMatchTheCompiledKernels) {
  const std::vector<symbolic::KernelSpec>& specs = BenchSpecs();
  ASSERT_EQ(specs.size(), std::size(kBench));
  ASSERT_EQ(std::size(k::kBenchKernelNames), std::size(kBench));
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(specs[i].name, kBench[i].name);
    EXPECT_EQ(std::string(k::kBenchKernelNames[i]), kBench[i].name);
    ASSERT_EQ(static_cast<int>(specs[i].outputs.size()), kBench[i].outputs) << specs[i].name;
    for (std::size_t o = 0; o < specs[i].outputs.size(); ++o)
      EXPECT_EQ(specs[i].outputs[o].name, kBench[i].output_names[o]) << specs[i].name << " output " << o;
  }
}

TEST(BenchKernels, EveryOutputAgreesWithEvaluateAndInterpret) {
  const std::vector<symbolic::KernelSpec>& specs = BenchSpecs();
  ASSERT_EQ(specs.size(), std::size(kBench));
  for (std::size_t i = 0; i < specs.size(); ++i)
    ExpectAgreesWithDerivation(specs[i], kBench[i], 20110613 + 100 + i, kStates, kRelTol);
}

// Core's outputs are Balance's first 25 and Full's its first 37, in the same
// order: one expression each, so they agree; and the points in R across supports.
TEST(BenchKernels, OutputsAgreeWithBalance) {
  static_assert(int{k::CoreOut::kZMP5_y} == int{k::BalanceOut::kZMP5_y} &&
                int{k::FullOut::kRZ_L} == int{k::BalanceOut::kRZ_L} &&
                int{k::FullOut::kmu_R} == int{k::BalanceOut::kmu_R});
  for (const CompiledKernel& kernel : kBench)
    for (int o = 0; o < kernel.outputs; ++o)
      EXPECT_STREQ(kernel.output_names[o], k::kBalanceLeftOutputNames[o]) << kernel.name << " output " << o;
  std::vector<CompiledKernel> set(std::begin(kBench), std::end(kBench));
  for (Side s1 : {Side::kLeft, Side::kRight}) set.push_back(Kernel(Family::kBalance, s1));
  // Every Core and Full output has its twin in Balance (25 + 37 per support),
  // besides the pairs among themselves and across supports.
  EXPECT_GE(ExpectSharedOutputsAgree(set, kStates, kRelTol), kStates * 2 * (25 + 37));
}

// Where Balance's contact flag is 0 (a foot's load below the threshold, at
// random states and on both sides of bisected load crossings), Full's contact
// offsets are exactly 0 too, and every Full and Core output is finite.
void CheckAt(const KernelInputs& in, Side s1, const std::string& where, int& zero_flags) {
  const std::vector<double> bal = Kernel(Family::kBalance, s1)(in);
  for (Family f : {Family::kCore, Family::kFull}) {
    const CompiledKernel& kernel = Bench(f, s1);
    const std::vector<double> out = kernel(in);
    for (int o = 0; o < kernel.outputs; ++o)
      EXPECT_TRUE(std::isfinite(out[o])) << kernel.name << " " << kernel.output_names[o] << " = " << out[o] << " at "
                                         << where;
  }
  const std::vector<double> full = Bench(Family::kFull, s1)(in);
  const int flag[2] = {k::BalanceOut::kcontact_ok_L, k::BalanceOut::kcontact_ok_R};
  const int dx[2] = {k::FullOut::kdx_L, k::FullOut::kdx_R}, dy[2] = {k::FullOut::kdy_L, k::FullOut::kdy_R};
  for (int j = 0; j < 2; ++j)
    if (bal[flag[j]] == 0.0) {
      ++zero_flags;
      EXPECT_EQ(full[dx[j]], 0.0) << "Full dx_" << "LR"[j] << " at " << where;
      EXPECT_EQ(full[dy[j]], 0.0) << "Full dy_" << "LR"[j] << " at " << where;
    }
}

TEST(BenchKernels, FullContactOffsetsVanishWithTheLoad) {
  std::mt19937_64 rng(4242);
  int crossings = 0, zero_flags = 0;
  for (int s = 0; s < 60; ++s) {
    const KernelInputs base = RandomInputsEqualRolls(rng);
    for (Side s1 : {Side::kLeft, Side::kRight}) {
      if (InValidDomain(base, s1)) CheckAt(base, s1, "state " + std::to_string(s), zero_flags);
      for (int j = 0; j < 2; ++j)
        for (double level : {0.0, k::kContactLoadThreshold}) {
          const LoadCrossing b = FindLoadCrossing(base, s1, j, level);
          if (!b.found) continue;
          for (double th2 : {b.lo, b.hi}) {
            KernelInputs at = base;
            SetSway(at, th2, base.qd[1], base.qdd[1]);
            if (!InValidDomain(at, s1)) continue;
            ++crossings;
            CheckAt(at, s1, "state " + std::to_string(s) + " at th2 = " + std::to_string(th2), zero_flags);
          }
        }
    }
  }
  std::printf("[ kernels ] Core and Full at %d states beside a load crossing and at the random states: %d feet "
              "without contact\n",
              crossings, zero_flags);
  EXPECT_GE(crossings, 40);
  EXPECT_GE(zero_flags, 20);
}

// NameBatch over n samples (element e of sample s at [e * n + s]) equals n
// calls of Name, bit for bit, for sizes around the 4-sample block.
TEST(BenchKernels, BatchEqualsPerSampleCalls) {
  std::mt19937_64 rng(21);
  for (std::size_t i = 0; i < std::size(kBench); ++i)
    for (int n : {0, 1, 3, 4, 5, 7, 8, 9, 17, 1001}) {
      std::vector<KernelInputs> in;
      for (int s = 0; s < n; ++s) in.push_back(RandomInputs(rng));
      const int m = kBench[i].outputs;
      std::vector<double> q(12 * n), qd(12 * n), qdd(12 * n), p(k::kNumParameters * n), batch(m * n), single(m * n);
      for (int s = 0; s < n; ++s) {
        for (int e = 0; e < 12; ++e) q[e * n + s] = in[s].q[e], qd[e * n + s] = in[s].qd[e], qdd[e * n + s] = in[s].qdd[e];
        for (int e = 0; e < k::kNumParameters; ++e) p[e * n + s] = in[s].params[e];
        const std::vector<double> out = kBench[i](in[s]);
        for (int o = 0; o < m; ++o) single[o * n + s] = out[o];
      }
      kBatch[i](n, q.data(), qd.data(), qdd.data(), p.data(), batch.data());
      EXPECT_EQ(std::memcmp(batch.data(), single.data(), batch.size() * sizeof(double)), 0)
          << kBench[i].name << "Batch, n = " << n;
    }
}

}  // namespace
}  // namespace bipedgen::kernels_test
