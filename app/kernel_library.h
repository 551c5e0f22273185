// A compiled kernel package as a runtime::BipedModel: the shim compiled with the
// package (its one exported function returns the kernels' table), and the
// library opened, checked and read through it (app/robot_kernels.h).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <bipedgen/runtime/biped_model.h>

namespace bipedgen::app {

// Bumped whenever the shim's table changes: a library of another format is
// rebuilt, never read.
inline constexpr int kKernelTableFormat = 2;

// The shim's source, compiled beside the package's sources; it includes
// `package_header` (the package's biped_kernels.h, relative to the shim). A
// package whose kernels' signatures differ from generated/'s does not compile.
std::string KernelTableShim(const std::string& package_header);

// The library's kernels with its parameters and domain (origin, robot values
// and everything else the caller's), or nothing with `why` set when it does
// not open (dlopen) or its table is not this format's, with other output
// counts than the shipped kernels' or `num_parameters` parameters. The set's
// library owns the handle.
std::optional<runtime::BipedModel> OpenKernelLibrary(const std::filesystem::path& library, int num_parameters,
                                                    std::string& why);

}  // namespace bipedgen::app
