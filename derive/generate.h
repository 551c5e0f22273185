// The derive tool: from a robot description to the files of generated/, and
// the check that a generated/ folder is what the derivation gives.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::derive {

struct GeneratedFile {
  std::string path;  // relative to the generated folder
  std::string content;
};

struct KernelSummary {
  std::string name;
  int outputs = 0;
  int temporaries = 0;
  symbolic::OpCounts ops;
  int divisions = 0;
};

struct Generated {
  std::vector<GeneratedFile> files;  // sorted by path
  std::vector<KernelSummary> kernels;
  double derive_seconds = 0.0;  // derivation of every expression
  double emit_seconds = 0.0;    // scheduling, CSE and printing of every kernel
};

// Which kernels to emit: the product's (generated/, bipedgen::kernels), or
// the benchmark's Core and Full (bench/ emits them into its build tree).
enum class KernelSet { kProduct, kBench };

// Derives the set's kernels for the robot and renders their folder's files.
// kProduct (generated/): per kernel a header, a source and a manifest; an
// umbrella header biped_kernels.h with the parameter layout, the robot's
// defaults and the table of the batch kernels; kernel_math.h, which every
// source includes; the folder's CMakeLists.txt. kBench: per kernel the same
// three files; bench_kernels.h with their output layouts and names (to be
// included beside biped_kernels.h, which has the parameters); kernel_math.h.
// Deterministic: the same robot gives the same bytes. The derivation builds
// in a symbolic::Graph of its own, freed on return, so calls on two threads
// run independently.
//
// With scalar float every kernel, the umbrella header (its parameters, domain
// constants and batch table) and kernel_math.h are emitted in float, in
// namespace bipedgen::kernels_float (KernelNamespace), and no CMakeLists.txt
// is written: the folder's sources are compiled by the caller's build
// (tests/controller builds them so). The manifests then give float's figures.
// kBench is double only (std::invalid_argument otherwise).
Generated GenerateKernels(const model::RobotModel& robot, KernelSet set = KernelSet::kProduct,
                          symbolic::ScalarType scalar = symbolic::ScalarType::kDouble,
                          model::InertiaModel inertia = model::InertiaModel::kPoint);
// The same from a derivation already made (derive_seconds is then 0), in the
// current graph of the thread (the derivation's).
Generated EmitKernels(const model::RobotModel& robot, const biped::BipedDerivation& derivation,
                      KernelSet set = KernelSet::kProduct, symbolic::ScalarType scalar = symbolic::ScalarType::kDouble);
// "bipedgen::kernels" for double, "bipedgen::kernels_float" for float: the two
// can be linked into one program.
std::string KernelNamespace(symbolic::ScalarType scalar);

struct Staleness {
  std::vector<std::string> missing;    // in the derivation, not on disk
  std::vector<std::string> differing;  // on disk with other content
  std::vector<std::string> extra;      // on disk, not in the derivation
  bool stale() const { return !missing.empty() || !differing.empty() || !extra.empty(); }
};
Staleness CompareWithFolder(const Generated& generated, const std::filesystem::path& folder);

}  // namespace bipedgen::derive
