#include <bipedgen/app/kernel_library.h>

#include <dlfcn.h>
#include <fmt/format.h>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::app {
namespace {

using runtime::BipedModel;

// The shim's table, as its source below declares it (the same members in the
// same order). Its symbol carries the format: a library of another format has
// none of this name, so a table of another size is never returned into this one.
struct KernelTable {
  int format;
  int size;  // sizeof(KernelTable) in the shim
  int num_parameters;
  int balance_outputs, zmp_sensitivity_outputs, joint_torques_outputs, skeleton_outputs, leg_kinematics_outputs,
      torque_sensitivity_outputs;
  const double* default_parameters;
  double min_foot_separation;
  double min_vertical_load_fraction;
  BipedModel::Balance balance_left, balance_right;
  BipedModel::BalanceBatch balance_left_batch, balance_right_batch;
  BipedModel::BalanceBatch zmp_sensitivity_left_batch, zmp_sensitivity_right_batch;
  BipedModel::JointTorquesBatch joint_torques_left_batch, joint_torques_right_batch;
  BipedModel::KinematicsBatch skeleton_batch;
  BipedModel::Kinematics leg_kinematics;
  BipedModel::TorqueSensitivityBatch torque_sensitivity_left_batch, torque_sensitivity_right_batch;
};
using TableFunction = KernelTable (*)() noexcept;

std::string TableSymbol() { return fmt::format("bipedgen_kernel_table_v{}", kKernelTableFormat); }

constexpr const char* kShim = R"(// Written by bipedgen's kernel loader (app/kernel_library.cc), not part of the
// package: the package's kernels, parameters and domain in one table, the only
// symbol the library exports (-fvisibility=hidden).
#include "{header}"

namespace {{
namespace k = bipedgen::kernels;
using Balance = void (*)(const double*, const double*, const double*, const double*, double*) noexcept;
using BalanceBatch = void (*)(int, const double*, const double*, const double*, const double*, double*) noexcept;
using JointTorquesBatch = void (*)(int, const double*, const double*, const double*, const double*, const double*,
                                   const double*, double*) noexcept;
using TorqueSensitivityBatch = void (*)(int, const double*, const double*, const double*, const double*,
                                        const double*, const double*, double*) noexcept;
using Kinematics = void (*)(const double*, const double*, double*) noexcept;
using KinematicsBatch = void (*)(int, const double*, const double*, double*) noexcept;
}}  // namespace

extern "C" {{
struct BipedgenKernelTable {{
  int format;
  int size;
  int num_parameters;
  int balance_outputs, zmp_sensitivity_outputs, joint_torques_outputs, skeleton_outputs, leg_kinematics_outputs,
      torque_sensitivity_outputs;
  const double* default_parameters;
  double min_foot_separation;
  double min_vertical_load_fraction;
  Balance balance_left, balance_right;
  BalanceBatch balance_left_batch, balance_right_batch;
  BalanceBatch zmp_sensitivity_left_batch, zmp_sensitivity_right_batch;
  JointTorquesBatch joint_torques_left_batch, joint_torques_right_batch;
  KinematicsBatch skeleton_batch;
  Kinematics leg_kinematics;
  TorqueSensitivityBatch torque_sensitivity_left_batch, torque_sensitivity_right_batch;
}};

__attribute__((visibility("default"))) BipedgenKernelTable {symbol}() noexcept {{
  return {{{format}, static_cast<int>(sizeof(BipedgenKernelTable)), k::kNumParameters,
          k::BalanceOut::kCount, k::ZmpSensitivityOut::kCount, k::JointTorquesOut::kCount, k::SkeletonOut::kCount,
          k::LegKinematicsOut::kCount, k::TorqueSensitivityOut::kCount, k::kDefaultParameters,
          k::kMinFootSeparation, k::kMinVerticalLoadFraction,
          k::BalanceLeft, k::BalanceRight, k::BalanceLeftBatch, k::BalanceRightBatch,
          k::ZmpSensitivityLeftBatch, k::ZmpSensitivityRightBatch, k::JointTorquesLeftBatch,
          k::JointTorquesRightBatch, k::SkeletonBatch, k::LegKinematics, k::TorqueSensitivityLeftBatch,
          k::TorqueSensitivityRightBatch}};
}}
}}
)";

// What keeps the table from being this loader's, or empty.
std::string TableProblem(const KernelTable& t, int num_parameters) {
  namespace k = bipedgen::kernels;
  if (t.format != kKernelTableFormat || t.size != static_cast<int>(sizeof(KernelTable)))
    return fmt::format("table format {} of {} bytes, not {} of {}", t.format, t.size, kKernelTableFormat,
                       sizeof(KernelTable));
  if (t.num_parameters != num_parameters)
    return fmt::format("{} parameters, the derivation's kernels take {}", t.num_parameters, num_parameters);
  if (t.balance_outputs != k::BalanceOut::kCount || t.zmp_sensitivity_outputs != k::ZmpSensitivityOut::kCount ||
      t.joint_torques_outputs != k::JointTorquesOut::kCount || t.skeleton_outputs != k::SkeletonOut::kCount ||
      t.leg_kinematics_outputs != k::LegKinematicsOut::kCount ||
      t.torque_sensitivity_outputs != k::TorqueSensitivityOut::kCount)
    return "output counts other than the shipped kernels' layouts";
  return {};
}

}  // namespace

std::string KernelTableShim(const std::string& package_header) {
  return fmt::format(kShim, fmt::arg("header", package_header), fmt::arg("symbol", TableSymbol()),
                     fmt::arg("format", kKernelTableFormat));
}

std::optional<BipedModel> OpenKernelLibrary(const std::filesystem::path& library, int num_parameters,
                                           std::string& why) {
  // RTLD_NOW: a missing symbol fails here, not at the first call in a loop.
  void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* e = ::dlerror();
    why = e != nullptr ? e : "dlopen failed";
    return std::nullopt;
  }
  std::shared_ptr<const void> owner(handle, [](const void* h) { ::dlclose(const_cast<void*>(h)); });
  const auto table_function = reinterpret_cast<TableFunction>(::dlsym(handle, TableSymbol().c_str()));
  if (table_function == nullptr) {
    why = "no " + TableSymbol() + " in the library (another loader format)";
    return std::nullopt;
  }
  const KernelTable t = table_function();
  why = TableProblem(t, num_parameters);
  if (!why.empty()) return std::nullopt;
  BipedModel set;
  set.balance = {t.balance_left, t.balance_right};
  set.balance_batch = {t.balance_left_batch, t.balance_right_batch};
  set.zmp_sensitivity_batch = {t.zmp_sensitivity_left_batch, t.zmp_sensitivity_right_batch};
  set.joint_torques_batch = {t.joint_torques_left_batch, t.joint_torques_right_batch};
  set.torque_sensitivity_batch = {t.torque_sensitivity_left_batch, t.torque_sensitivity_right_batch};
  set.skeleton_batch = t.skeleton_batch;
  set.leg_kinematics = t.leg_kinematics;
  set.params.assign(t.default_parameters, t.default_parameters + t.num_parameters);
  set.min_foot_separation = t.min_foot_separation;
  set.min_vertical_load_fraction = t.min_vertical_load_fraction;
  set.library = std::move(owner);
  return set;
}

}  // namespace bipedgen::app
