// The kernels for any robot as a runtime::BipedModel: the shipped ones for the
// paper's layout, another robot's derived, compiled with the system's C++
// compiler and loaded at run time, cached on disk by the digest of what is
// compiled (docs/robot-files.md, "Another robot's kernels at run time").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <bipedgen/model/rigid_inertia.h>
#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/biped_model.h>

namespace bipedgen::app {

struct KernelCacheOptions {
  // Empty: $BIPEDGEN_KERNEL_CACHE, else $XDG_CACHE_HOME/bipedgen/kernels,
  // else $HOME/.cache/bipedgen/kernels.
  std::filesystem::path folder;
  // Empty: $CXX if set, else the C++ compiler bipedgen was built with.
  std::string compiler;
};

struct LoadedKernels {
  runtime::BipedModel set;
  bool compiled = false;  // false: the shipped kernels or a cache hit
  std::filesystem::path folder;  // the cache entry (empty for the shipped kernels)
  double derive_seconds = 0.0;   // derivation and emission of the package
  double compile_seconds = 0.0;  // the compiler's run (0 on a hit)
  std::vector<std::string> warnings;  // segments kept as point masses under kRigid (model::RigidInertias)
};

// The paper's layout with mirror-image legs (model::HasPaperParameters):
// runtime::ShippedKernels(robot), nothing derived or compiled. Any other
// robot: its package derived in-process (as `bipedgen derive --out` writes
// it), and the library in <cache>/<digest>/ loaded; on a miss (or an entry that
// does not load) the package is emitted there and compiled first. The set's
// parameters are the package's defaults (g_Z), its origin the entry's folder.
// Safe to call from several threads and processes at once. Throws InputError
// when no compiler is found, the compile fails, the cache cannot be written
// or the library does not load; nothing half-written is left in the cache.
// kRigid: the kernels with the leg segments' inertia tensors; a robot without
// any (the paper's) gets the same kernels as kPoint.
LoadedKernels LoadRobotKernels(const model::RobotModel& robot, const KernelCacheOptions& options = {},
                               model::InertiaModel inertia = model::InertiaModel::kPoint);

}  // namespace bipedgen::app
