// Each compiled kernel of generated/ against the symbolic expressions it was
// emitted from: symbolic::Evaluate of the KernelSpec outputs (the DAG, node by
// node) and symbolic::Interpret of the scheduled instruction list.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include "tests/kernels/kernel_harness.h"

namespace bipedgen::kernels_test {
namespace {

constexpr int kStates = 200;
constexpr double kRelTol = 1e-12;

TEST(KernelsVsInterpreter, SpecsMatchTheCompiledKernels) {
  const Derived& d = DefaultDerived();
  const std::span<const CompiledKernel> compiled = CompiledKernels();
  ASSERT_EQ(d.specs.size(), compiled.size());
  ASSERT_EQ(std::size(kernels::kKernelNames), compiled.size());
  for (std::size_t k = 0; k < compiled.size(); ++k) {
    const symbolic::KernelSpec& spec = d.specs[k];
    EXPECT_EQ(spec.name, compiled[k].name);
    EXPECT_EQ(std::string(kernels::kKernelNames[k]), compiled[k].name);
    ASSERT_EQ(static_cast<int>(spec.outputs.size()), compiled[k].outputs) << spec.name;
    for (std::size_t o = 0; o < spec.outputs.size(); ++o)
      EXPECT_EQ(spec.outputs[o].name, compiled[k].output_names[o]) << spec.name << " output " << o;
    for (int p = 0; p < kernels::kNumParameters; ++p)
      EXPECT_EQ(d.derivation.parameters.defaults[p], kernels::kDefaultParameters[p]) << kernels::kParameterNames[p];
  }
}

TEST(KernelsVsInterpreter, EveryOutputAgreesWithEvaluateAndInterpret) {
  const Derived& d = DefaultDerived();
  const std::span<const CompiledKernel> compiled = CompiledKernels();
  ASSERT_EQ(d.specs.size(), compiled.size());
  for (std::size_t k = 0; k < compiled.size(); ++k)
    ExpectAgreesWithDerivation(d.specs[k], compiled[k], 20110613 + k, kStates, kRelTol);
}

// An output that two kernels share by name is one expression: ZmpSensitivity
// repeats Balance's ZMP and sole points, and the points in R (F, S, CG) do
// not depend on the support leg. (The benchmark's Core and Full repeat
// Balance's first outputs: bench_kernels_test.cc.)
TEST(KernelsVsInterpreter, SharedOutputsAgreeAcrossKernels) {
  EXPECT_GT(ExpectSharedOutputsAgree(CompiledKernels(), kStates, kRelTol), 0);
}

}  // namespace
}  // namespace bipedgen::kernels_test
