// Shared by the kernel tests: the compiled kernels of generated/ behind one
// calling convention, the symbolic derivation they were emitted from, random
// states, the kernels' valid domain (kernels.h, the manifests' "bounded"
// reasons) and the checks against the derivation that bench_kernels_test.cc
// makes of the benchmark's kernels too.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::kernels_test {

// Indices into params, checked against the emitted layout.
inline constexpr int kParamH6 = 6;
inline constexpr int kParamGZ = 14;
static_assert(std::string_view(kernels::kParameterNames[kParamH6]) == "h6");
static_assert(std::string_view(kernels::kParameterNames[kParamGZ]) == "gZ");

// Every input a kernel can take; each kernel reads the ones it declares.
struct KernelInputs {
  std::array<double, kernels::kNumJoints> q{}, qd{}, qdd{};
  std::array<double, kernels::kNumParameters> params{};
  std::array<double, 6> reactions{}, contacts{};  // NewtonEuler and JointTorques only
  std::array<double, 3> dsway{};                  // ZmpSensitivity, if it takes a sway direction
  std::array<double, 1> double_support{};         // TorqueSensitivity: 1 or 0
  std::array<double, 3 * kernels::kNumJoints> direction{};  // TorqueSensitivity: dq, dqd, dqdd

  // The values of a kernel argument, by its name in the KernelSpec.
  std::span<const double> Argument(const std::string& name) const;
};

// kCore and kFull: the benchmark's (bench_kernels_test.cc), not in CompiledKernels().
enum class Family {
  kCore,
  kFull,
  kBalance,
  kNewtonEuler,
  kJointTorques,
  kZmpSensitivity,
  kSkeleton,
  kLegKinematics,
  kTorqueSensitivity
};

struct CompiledKernel {
  const char* name;
  Family family;
  model::Side s1;
  int outputs;
  const char* const* output_names;
  void (*run)(const KernelInputs& in, double* out);

  std::vector<double> operator()(const KernelInputs& in) const {
    std::vector<double> out(static_cast<std::size_t>(outputs), std::nan(""));
    run(in, out.data());
    return out;
  }
};

// The twelve kernels of generated/ in kernels::kKernelNames order (= BuildKernelSpecs order).
std::span<const CompiledKernel> CompiledKernels();
const CompiledKernel& Kernel(Family family, model::Side s1);  // of CompiledKernels()

// The default robot, its derivation and the specs the kernels were emitted
// from; derived once per process.
struct Derived {
  model::RobotModel robot;
  biped::BipedDerivation derivation;
  std::vector<symbolic::KernelSpec> specs;
};
const Derived& DefaultDerived();

std::string SourcePath(const std::string& relative);  // under BIPEDGEN_SOURCE_DIR

// q in +-0.4 rad, qd +-2 rad/s, qdd +-10 rad/s^2, parameters at their defaults,
// reactions +-20 N, contacts +-0.2 m, dsway +-1, direction +-1, double support 0 or 1.
KernelInputs RandomInputs(std::mt19937_64& rng);
// The same with equal rolls on both legs (th2R = th2L, th6R = th6L, rates
// too), as in the sway of eq. (3). Independent rolls of +-0.4 rad bring the
// feet within kMinFootSeparation of each other (legs crossing) in about 14 %
// of the states; with equal rolls in about 2 %.
KernelInputs RandomInputsEqualRolls(std::mt19937_64& rng);

// The sway of eq. (3) on both legs: th2L = th2R = th2, th6L = th6R = -th2.
void SetSway(KernelInputs& in, double th2, double th2d, double th2dd);

// The valid domain of the kernels with support s1 (kernels.h): zdd_CG - g_Z >=
// kMinVerticalLoadFraction |g_Z| and |y_FL - y_FR| >= kMinFootSeparation, read
// from the Balance kernel's outputs at these inputs.
bool InValidDomain(const KernelInputs& in, model::Side s1);
// Which of the two conditions fail.
struct DomainCheck {
  bool load_ok = false, separation_ok = false;
  bool ok() const { return load_ok && separation_ok; }
};
DomainCheck CheckDomain(const KernelInputs& in, model::Side s1);

// The sway th2 in [-0.6, 0.6] (rates kept) at which the vertical load of leg j
// (Balance of support s1) first crosses `level` from `base`, scanned then
// bisected down to adjacent doubles: load(lo) - level and load(hi) - level
// differ in sign.
struct LoadCrossing {
  bool found = false;
  double lo = 0.0, hi = 0.0;
};
LoadCrossing FindLoadCrossing(const KernelInputs& base, model::Side s1, int j, double level);

// |a - b| / max(1, |b|): relative for large values, absolute below 1.
inline double Deviation(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// The compiled kernel's every output against symbolic::Evaluate of the spec's
// outputs and symbolic::Interpret of its schedule, on `states` random inputs
// from `seed`: gtest failures beyond rel_tol; prints the worst deviations.
void ExpectAgreesWithDerivation(const symbolic::KernelSpec& spec, const CompiledKernel& kernel, std::uint64_t seed,
                                int states, double rel_tol);

// Outputs that two of the kernels share by name are one expression: they
// agree to rel_tol on `states` random inputs (across supports only for the
// points in R: F, S, CG; NewtonEuler's residuals excepted). Returns how many
// pairs were compared.
int ExpectSharedOutputsAgree(std::span<const CompiledKernel> kernels, int states, double rel_tol);

inline bool AllFinite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace bipedgen::kernels_test
