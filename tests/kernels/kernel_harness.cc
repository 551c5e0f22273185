#include "tests/kernels/kernel_harness.h"

#include <stdexcept>
#include <type_traits>

#include <bipedgen/derive/biped/kernels.h>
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

const CompiledKernel kKernels[] = {
    BIPEDGEN_STATE_KERNEL(CoreLeft, kCore, kLeft),
    BIPEDGEN_STATE_KERNEL(FullLeft, kFull, kLeft),
    BIPEDGEN_STATE_KERNEL(BalanceLeft, kBalance, kLeft),
    BIPEDGEN_REACTION_KERNEL(NewtonEulerLeft, kNewtonEuler, kLeft),
    BIPEDGEN_REACTION_KERNEL(JointTorquesLeft, kJointTorques, kLeft),
    {"ZmpSensitivityLeft", Family::kZmpSensitivity, Side::kLeft, k::ZmpSensitivityLeftDims::kOut,
     k::kZmpSensitivityLeftOutputNames, &CallSensitivity<&k::ZmpSensitivityLeft>},
    BIPEDGEN_STATE_KERNEL(CoreRight, kCore, kRight),
    BIPEDGEN_STATE_KERNEL(FullRight, kFull, kRight),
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
};

#undef BIPEDGEN_STATE_KERNEL
#undef BIPEDGEN_REACTION_KERNEL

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
  const std::vector<double> core = Kernel(Family::kCore, s1)(in);
  const double gZ = in.params[kParamGZ];
  DomainCheck c;
  c.load_ok = core[k::CoreOut::kaCG_z] - gZ >= k::kMinVerticalLoadFraction * std::abs(gZ);
  c.separation_ok = std::abs(core[k::CoreOut::kF_L_y] - core[k::CoreOut::kF_R_y]) >= k::kMinFootSeparation;
  return c;
}

bool InValidDomain(const KernelInputs& in, Side s1) { return CheckDomain(in, s1).ok(); }

}  // namespace bipedgen::kernels_test
