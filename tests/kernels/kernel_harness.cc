#include "tests/kernels/kernel_harness.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen::kernels_test {

using model::Side;
namespace k = bipedgen::kernels;

std::span<const double> KernelInputs::Argument(const std::string& name) const {
  if (name == "q") return q;
  if (name == "qd") return qd;
  if (name == "qdd") return qdd;
  if (name == "params") return params;
  if (name == "reactions") return reactions;
  if (name == "contacts") return contacts;
  if (name == "dsway") return dsway;
  if (name == "double_support") return double_support;
  if (name == "direction") return direction;
  throw std::invalid_argument("kernel argument '" + name + "' has no input in the test harness");
}

namespace {

// The sensitivity kernels take the sway direction dsway[3] (directional
// derivatives) or not (partial derivatives in th2, th2d, th2dd): either works.
template <auto Fn>
void CallSensitivity(const KernelInputs& in, double* out) {
  using D = const double*;
  if constexpr (std::is_invocable_v<decltype(Fn), D, D, D, D, D, double*>) {
    Fn(in.q.data(), in.qd.data(), in.qdd.data(), in.params.data(), in.dsway.data(), out);
  } else {
    Fn(in.q.data(), in.qd.data(), in.qdd.data(), in.params.data(), out);
  }
}

#define BIPEDGEN_STATE_KERNEL(Name, Fam, Side_)                                                        \
  CompiledKernel {                                                                                     \
    #Name, Family::Fam, Side::Side_, k::Name##Dims::kOut, k::k##Name##OutputNames,                     \
        [](const KernelInputs& in, double* out) {                                                      \
          k::Name(in.q.data(), in.qd.data(), in.qdd.data(), in.params.data(), out);                    \
        }                                                                                              \
  }

// The kernels that take the force distribution: reactions and contact points.
#define BIPEDGEN_REACTION_KERNEL(Name, Fam, Side_)                                                     \
  CompiledKernel {                                                                                     \
    #Name, Family::Fam, Side::Side_, k::Name##Dims::kOut, k::k##Name##OutputNames,                     \
        [](const KernelInputs& in, double* out) {                                                      \
          k::Name(in.q.data(), in.qd.data(), in.qdd.data(), in.params.data(), in.reactions.data(),     \
                  in.contacts.data(), out);                                                            \
        }                                                                                              \
  }

// The torques of the force distribution, along a direction of the state.
#define BIPEDGEN_TORQUE_SENSITIVITY_KERNEL(Name, Side_)                                                \
  CompiledKernel {                                                                                     \
    #Name, Family::kTorqueSensitivity, Side::Side_, k::Name##Dims::kOut, k::k##Name##OutputNames,      \
        [](const KernelInputs& in, double* out) {                                                      \
          k::Name(in.q.data(), in.qd.data(), in.qdd.data(), in.params.data(), in.double_support.data(), \
                  in.direction.data(), out);                                                           \
        }                                                                                              \
  }

const CompiledKernel kKernels[] = {
    BIPEDGEN_STATE_KERNEL(BalanceLeft, kBalance, kLeft),
    BIPEDGEN_REACTION_KERNEL(NewtonEulerLeft, kNewtonEuler, kLeft),
    BIPEDGEN_REACTION_KERNEL(JointTorquesLeft, kJointTorques, kLeft),
    {"ZmpSensitivityLeft", Family::kZmpSensitivity, Side::kLeft, k::ZmpSensitivityLeftDims::kOut,
     k::kZmpSensitivityLeftOutputNames, &CallSensitivity<&k::ZmpSensitivityLeft>},
    BIPEDGEN_STATE_KERNEL(BalanceRight, kBalance, kRight),
    BIPEDGEN_REACTION_KERNEL(NewtonEulerRight, kNewtonEuler, kRight),
    BIPEDGEN_REACTION_KERNEL(JointTorquesRight, kJointTorques, kRight),
    {"ZmpSensitivityRight", Family::kZmpSensitivity, Side::kRight, k::ZmpSensitivityRightDims::kOut,
     k::kZmpSensitivityRightOutputNames, &CallSensitivity<&k::ZmpSensitivityRight>},
    // Positions only: the same for either support; listed under the left.
    {"Skeleton", Family::kSkeleton, Side::kLeft, k::SkeletonDims::kOut, k::kSkeletonOutputNames,
     [](const KernelInputs& in, double* out) { k::Skeleton(in.q.data(), in.params.data(), out); }},
    {"LegKinematics", Family::kLegKinematics, Side::kLeft, k::LegKinematicsDims::kOut, k::kLegKinematicsOutputNames,
     [](const KernelInputs& in, double* out) { k::LegKinematics(in.q.data(), in.params.data(), out); }},
    BIPEDGEN_TORQUE_SENSITIVITY_KERNEL(TorqueSensitivityLeft, kLeft),
    BIPEDGEN_TORQUE_SENSITIVITY_KERNEL(TorqueSensitivityRight, kRight),
};

#undef BIPEDGEN_STATE_KERNEL
#undef BIPEDGEN_REACTION_KERNEL
#undef BIPEDGEN_TORQUE_SENSITIVITY_KERNEL

}  // namespace

std::span<const CompiledKernel> CompiledKernels() { return kKernels; }

const CompiledKernel& Kernel(Family family, Side s1) {
  for (const CompiledKernel& kernel : kKernels)
    if (kernel.family == family && kernel.s1 == s1) return kernel;
  throw std::logic_error("no such kernel");
}

std::string SourcePath(const std::string& relative) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + relative; }

const Derived& DefaultDerived() {
  static const Derived d = [] {
    Derived out;
    out.robot = model::LoadRobot(SourcePath("robots/trojnacki2011.urdf"));
    out.derivation = biped::DeriveBiped(out.robot);
    out.specs = biped::BuildKernelSpecs(out.derivation);
    return out;
  }();
  return d;
}

KernelInputs RandomInputs(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  KernelInputs in;
  for (int i = 0; i < k::kNumJoints; ++i) {
    in.q[i] = 0.4 * u(rng);
    in.qd[i] = 2.0 * u(rng);
    in.qdd[i] = 10.0 * u(rng);
  }
  for (int p = 0; p < k::kNumParameters; ++p) in.params[p] = k::kDefaultParameters[p];
  for (double& r : in.reactions) r = 20.0 * u(rng);
  for (double& c : in.contacts) c = 0.2 * u(rng);
  for (double& s : in.dsway) s = u(rng);
  for (double& d : in.direction) d = u(rng);
  in.double_support[0] = u(rng) < 0.0 ? 1.0 : 0.0;
  return in;
}

void SetSway(KernelInputs& in, double th2, double th2d, double th2dd) {
  for (int leg = 0; leg < 2; ++leg) {
    const int hip = leg * 6 + 1, ankle = leg * 6 + 5;
    in.q[hip] = th2;
    in.qd[hip] = th2d;
    in.qdd[hip] = th2dd;
    in.q[ankle] = -th2;
    in.qd[ankle] = -th2d;
    in.qdd[ankle] = -th2dd;
  }
}

KernelInputs RandomInputsEqualRolls(std::mt19937_64& rng) {
  KernelInputs in = RandomInputs(rng);
  for (int joint : {1, 5}) {
    in.q[6 + joint] = in.q[joint];
    in.qd[6 + joint] = in.qd[joint];
    in.qdd[6 + joint] = in.qdd[joint];
  }
  return in;
}

DomainCheck CheckDomain(const KernelInputs& in, Side s1) {
  const std::vector<double> bal = Kernel(Family::kBalance, s1)(in);
  const double gZ = in.params[kParamGZ];
  DomainCheck c;
  c.load_ok = bal[k::BalanceOut::kaCG_z] - gZ >= k::kMinVerticalLoadFraction * std::abs(gZ);
  c.separation_ok = std::abs(bal[k::BalanceOut::kF_L_y] - bal[k::BalanceOut::kF_R_y]) >= k::kMinFootSeparation;
  return c;
}

bool InValidDomain(const KernelInputs& in, Side s1) { return CheckDomain(in, s1).ok(); }

namespace {

// The state `base` with the sway th2 (rates kept) and the vertical load of leg j.
double LoadAtSway(const KernelInputs& base, Side s1, int j, double th2) {
  KernelInputs in = base;
  SetSway(in, th2, base.qd[1], base.qdd[1]);
  return Kernel(Family::kBalance, s1)(in)[j == 0 ? k::BalanceOut::kRZ_L : k::BalanceOut::kRZ_R];
}

}  // namespace

LoadCrossing FindLoadCrossing(const KernelInputs& base, Side s1, int j, double level) {
  LoadCrossing b;
  constexpr int kSteps = 120;
  double prev_th = -0.6, prev_f = LoadAtSway(base, s1, j, prev_th) - level;
  for (int i = 1; i <= kSteps && !b.found; ++i) {
    const double th = -0.6 + 1.2 * i / kSteps;
    const double f = LoadAtSway(base, s1, j, th) - level;
    if ((prev_f <= 0.0) != (f <= 0.0)) b = {true, prev_th, th};
    prev_th = th;
    prev_f = f;
  }
  if (!b.found) return b;
  const bool lo_below = LoadAtSway(base, s1, j, b.lo) - level <= 0.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (b.lo + b.hi);
    if (mid == b.lo || mid == b.hi) break;
    ((LoadAtSway(base, s1, j, mid) - level <= 0.0) == lo_below ? b.lo : b.hi) = mid;
  }
  return b;
}

namespace {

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

}  // namespace

void ExpectAgreesWithDerivation(const symbolic::KernelSpec& spec, const CompiledKernel& kernel, std::uint64_t seed,
                                int states, double rel_tol) {
  ASSERT_EQ(static_cast<int>(spec.outputs.size()), kernel.outputs) << spec.name;
  std::vector<symbolic::Expr> exprs;
  for (const symbolic::KernelOutput& o : spec.outputs) exprs.push_back(o.value);
  const symbolic::Program program = symbolic::Schedule(spec);

  std::mt19937_64 rng(seed);
  double max_eval = 0.0, max_interp = 0.0;
  std::string worst_eval = "-", worst_interp = "-";
  int failures = 0;
  for (int s = 0; s < states; ++s) {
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
      if (!(de <= rel_tol) || !(di <= rel_tol)) {
        if (++failures <= 10)
          ADD_FAILURE() << spec.name << " output " << spec.outputs[o].name << " state " << s << ": kernel " << got[o]
                        << ", Evaluate " << eval[o] << ", Interpret " << interp[o];
      }
    }
  }
  EXPECT_EQ(failures, 0) << spec.name;
  std::printf("[ kernels ] %-20s %2d outputs x %d states: max deviation vs Evaluate %.2e (%s), vs Interpret %.2e (%s)\n",
              spec.name.c_str(), kernel.outputs, states, max_eval, worst_eval.c_str(), max_interp,
              worst_interp.c_str());
}

int ExpectSharedOutputsAgree(std::span<const CompiledKernel> compiled, int states, double rel_tol) {
  const auto in_r = [](const std::string& name) {
    return name.starts_with("F_") || name.starts_with("S_") || name.starts_with("CG_");
  };
  std::mt19937_64 rng(5);
  double max_dev = 0.0;
  int compared = 0;
  for (int s = 0; s < states; ++s) {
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
            EXPECT_LE(dev, rel_tol) << name << ": " << compiled[a].name << " " << out[a][i] << ", " << compiled[b].name
                                    << " " << out[b][j] << " at state " << s;
          }
  }
  std::printf("[ kernels ] %d shared outputs compared across %zu kernels: max deviation %.2e\n", compared,
              compiled.size(), max_dev);
  return compared;
}

}  // namespace bipedgen::kernels_test
