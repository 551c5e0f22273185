// Every kernel of a runtime::BipedModel run at given states, and the same
// kernels' derivation run by the symbolic engine's reference interpreter
// (symbolic::Interpret of each kernel's schedule, no compiler): the
// independent evaluation the loaded kernels are checked against
// (robot_kernels_test.cc).
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/symbolic/graph.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/biped_model.h>

namespace bipedgen::test_support {

// One sample's arguments by name (q, qd, qdd, params, reactions, contacts).
using Sample = std::map<std::string, std::vector<double>>;
// Each kernel's outputs over the samples, sample after sample, by kernel name.
using KernelOutputs = std::map<std::string, std::vector<double>>;

// Random states within the joint limits (moderate rates, reactions and
// contact points), with the given parameters.
inline std::vector<Sample> RandomSamples(const model::RobotModel& robot, const std::vector<double>& params, int n,
                                         unsigned seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<Sample> samples;
  for (int s = 0; s < n; ++s) {
    Sample x;
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < 6; ++r) {
        const model::JointModel& j = robot.legs[side].joints[r];
        x["q"].push_back(uniform(std::max(j.lower, -1.5), std::min(j.upper, 1.5)));
        x["qd"].push_back(uniform(-1.5, 1.5));
        x["qdd"].push_back(uniform(-3.0, 3.0));
      }
    for (int i = 0; i < 6; ++i) x["reactions"].push_back(uniform(-60.0, 60.0));
    for (int i = 0; i < 6; ++i) x["contacts"].push_back(uniform(-0.3, 0.3));
    x["params"] = params;
    samples.push_back(std::move(x));
  }
  return samples;
}

// The derivation's kernels as the interpreter runs them; the graph lives as long.
class InterpretedKernels {
 public:
  explicit InterpretedKernels(const model::RobotModel& robot) : graph_(std::make_unique<symbolic::Graph>()) {
    symbolic::GraphScope scope(*graph_);
    const biped::BipedDerivation d = biped::DeriveBiped(robot);
    for (const symbolic::KernelSpec& spec : biped::BuildKernelSpecs(d)) {
      Kernel& k = kernels_[spec.name];
      k.program = symbolic::Schedule(spec);
      for (const symbolic::KernelArgument& a : spec.arguments) k.arguments.push_back(a.name);
      k.outputs = static_cast<int>(spec.outputs.size());
    }
  }

  int Outputs(const std::string& kernel) const { return kernels_.at(kernel).outputs; }

  // The kernel's outputs at each sample, sample after sample.
  std::vector<double> Run(const std::string& kernel, const std::vector<Sample>& samples) const {
    const Kernel& k = kernels_.at(kernel);
    std::vector<double> out;
    for (const Sample& x : samples) {
      std::vector<std::vector<double>> args;
      for (const std::string& a : k.arguments) args.push_back(x.at(a));
      const std::vector<double> o = symbolic::Interpret(k.program, args);
      out.insert(out.end(), o.begin(), o.end());
    }
    return out;
  }

 private:
  struct Kernel {
    symbolic::Program program;
    std::vector<std::string> arguments;
    int outputs = 0;
  };
  std::unique_ptr<symbolic::Graph> graph_;
  std::map<std::string, Kernel> kernels_;
};

// Argument `arg` of every sample in structure of arrays: element k of sample s at [k * n + s].
inline std::vector<double> Soa(const std::vector<Sample>& samples, const std::string& arg) {
  const std::size_t n = samples.size(), size = samples[0].at(arg).size();
  std::vector<double> v(size * n);
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t k = 0; k < size; ++k) v[k * n + s] = samples[s].at(arg)[k];
  return v;
}

// Sample after sample, from output k of sample s at [k * n + s].
inline std::vector<double> FromSoa(const std::vector<double>& soa, std::size_t n) {
  const std::size_t outputs = soa.size() / n;
  std::vector<double> v(soa.size());
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t k = 0; k < outputs; ++k) v[s * outputs + k] = soa[k * n + s];
  return v;
}

// Each kernel of the set at the samples, by the derivation's kernel names:
// Balance per sample, and in a batch as "<name>Batch"; the others through the
// entry the set has for them (a batch, or LegKinematics per sample).
inline KernelOutputs RunKernelSet(const runtime::BipedModel& set, const std::vector<Sample>& samples,
                                  const InterpretedKernels& layout) {
  const std::size_t n = samples.size();
  const int batch_n = static_cast<int>(n);
  std::map<std::string, std::vector<double>> a;
  for (const char* arg : {"q", "qd", "qdd", "params", "reactions", "contacts"}) a[arg] = Soa(samples, arg);
  const auto space = [&](const std::string& kernel) { return std::vector<double>(layout.Outputs(kernel) * n); };
  const auto arg = [&samples](std::size_t s, const char* name) { return samples[s].at(name).data(); };
  KernelOutputs out;
  for (int side = 0; side < 2; ++side) {
    const std::string leg = side == 0 ? "Left" : "Right";
    const std::string balance = "Balance" + leg, zmp = "ZmpSensitivity" + leg, torques = "JointTorques" + leg;
    std::vector<double> v = space(balance);
    const std::size_t outputs = v.size() / n;
    for (std::size_t s = 0; s < n; ++s)
      set.balance[side](arg(s, "q"), arg(s, "qd"), arg(s, "qdd"), arg(s, "params"), v.data() + s * outputs);
    out[balance] = v;
    set.balance_batch[side](batch_n, a["q"].data(), a["qd"].data(), a["qdd"].data(), a["params"].data(), v.data());
    out[balance + "Batch"] = FromSoa(v, n);
    v = space(zmp);
    set.zmp_sensitivity_batch[side](batch_n, a["q"].data(), a["qd"].data(), a["qdd"].data(), a["params"].data(),
                                    v.data());
    out[zmp] = FromSoa(v, n);
    v = space(torques);
    set.joint_torques_batch[side](batch_n, a["q"].data(), a["qd"].data(), a["qdd"].data(), a["params"].data(),
                                  a["reactions"].data(), a["contacts"].data(), v.data());
    out[torques] = FromSoa(v, n);
  }
  std::vector<double> v = space("Skeleton");
  set.skeleton_batch(batch_n, a["q"].data(), a["params"].data(), v.data());
  out["Skeleton"] = FromSoa(v, n);
  v = space("LegKinematics");
  const std::size_t outputs = v.size() / n;
  for (std::size_t s = 0; s < n; ++s) set.leg_kinematics(arg(s, "q"), arg(s, "params"), v.data() + s * outputs);
  out["LegKinematics"] = v;
  return out;
}

}  // namespace bipedgen::test_support
