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

// |a - b| / max(1, |b|): relative for large values, absolute below 1.
double Deviation(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

symbolic::Environment<double> Bind(const symbolic::KernelSpec& spec, const KernelInputs& in) {
  symbolic::Environment<double> env;
  for (const symbolic::KernelArgument& arg : spec.arguments) {
    const std::span<const double> values = in.Argument(arg.name);
    EXPECT_EQ(values.size(), arg.symbols.size()) << spec.name << " argument " << arg.name;
    for (std::size_t i = 0; i < arg.symbols.size() && i < values.size(); ++i) env[arg.symbols[i]] = values[i];
  }
  return env;
}

std::vector<std::vector<double>> ArgumentValues(const symbolic::KernelSpec& spec, const KernelInputs& in) {
  std::vector<std::vector<double>> args;
  for (const symbolic::KernelArgument& arg : spec.arguments) {
    const std::span<const double> values = in.Argument(arg.name);
    args.emplace_back(values.begin(), values.end());
  }
  return args;
}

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
  for (std::size_t k = 0; k < compiled.size(); ++k) {
    const symbolic::KernelSpec& spec = d.specs[k];
    const CompiledKernel& kernel = compiled[k];
    ASSERT_EQ(static_cast<int>(spec.outputs.size()), kernel.outputs);
    std::vector<symbolic::Expr> exprs;
    for (const symbolic::KernelOutput& o : spec.outputs) exprs.push_back(o.value);
    const symbolic::Program program = symbolic::Schedule(spec);

    std::mt19937_64 rng(20110613 + k);
    double max_eval = 0.0, max_interp = 0.0;
    std::string worst_eval = "-", worst_interp = "-";
    int failures = 0;
    for (int s = 0; s < kStates; ++s) {
      const KernelInputs in = RandomInputs(rng);
      const std::vector<double> got = kernel(in);
      const std::vector<double> eval = symbolic::Evaluate(exprs, Bind(spec, in));
      const std::vector<std::vector<double>> args = ArgumentValues(spec, in);
      const std::vector<double> interp = symbolic::Interpret(program, args);
      ASSERT_EQ(eval.size(), got.size());
      ASSERT_EQ(interp.size(), got.size());
      for (std::size_t o = 0; o < got.size(); ++o) {
        const double de = Deviation(got[o], eval[o]), di = Deviation(got[o], interp[o]);
        if (de > max_eval) max_eval = de, worst_eval = spec.outputs[o].name;
        if (di > max_interp) max_interp = di, worst_interp = spec.outputs[o].name;
        // !(x <= tol) also catches a NaN on either side.
        if (!(de <= kRelTol) || !(di <= kRelTol)) {
          if (++failures <= 10)
            ADD_FAILURE() << spec.name << " output " << spec.outputs[o].name << " state " << s << ": kernel "
                          << got[o] << ", Evaluate " << eval[o] << ", Interpret " << interp[o];
        }
      }
    }
    EXPECT_EQ(failures, 0) << spec.name;
    std::printf("[ kernels ] %-20s %2d outputs x %d states: max deviation vs Evaluate %.2e (%s), vs Interpret %.2e (%s)\n",
                spec.name.c_str(), kernel.outputs, kStates, max_eval, worst_eval.c_str(), max_interp,
                worst_interp.c_str());
  }
}

// An output that two kernels share by name is one expression: Full and Balance
// repeat Core, ZmpSensitivity repeats the ZMP and sole points, and the points
// in R (F, S, CG) do not depend on the support leg.
TEST(KernelsVsInterpreter, SharedOutputsAgreeAcrossKernels) {
  const std::span<const CompiledKernel> compiled = CompiledKernels();
  const auto in_r = [](const std::string& name) {
    return name.starts_with("F_") || name.starts_with("S_") || name.starts_with("CG_");
  };
  std::mt19937_64 rng(5);
  double max_dev = 0.0;
  int compared = 0;
  for (int s = 0; s < kStates; ++s) {
    const KernelInputs in = RandomInputs(rng);
    std::vector<std::vector<double>> out;
    for (const CompiledKernel& kernel : compiled) out.push_back(kernel(in));
    for (std::size_t a = 0; a < compiled.size(); ++a)
      for (std::size_t b = a + 1; b < compiled.size(); ++b)
        for (int i = 0; i < compiled[a].outputs; ++i)
          for (int j = 0; j < compiled[b].outputs; ++j) {
            const std::string name = compiled[a].output_names[i];
            if (name != compiled[b].output_names[j]) continue;
            if (compiled[a].s1 != compiled[b].s1 && !in_r(name)) continue;
            if (compiled[a].family == Family::kNewtonEuler || compiled[b].family == Family::kNewtonEuler) continue;
            const double dev = Deviation(out[a][i], out[b][j]);
            max_dev = std::max(max_dev, dev);
            ++compared;
            EXPECT_LE(dev, kRelTol) << name << ": " << compiled[a].name << " " << out[a][i] << ", " << compiled[b].name
                                    << " " << out[b][j] << " at state " << s;
          }
  }
  EXPECT_GT(compared, 0);
  std::printf("[ kernels ] %d shared outputs compared across kernels: max deviation %.2e\n", compared, max_dev);
}

}  // namespace
}  // namespace bipedgen::kernels_test
