// A robot's kernels as a CMake package a controller builds on its own:
// `add_subdirectory(DIR)` or, installed, `find_package(bipedgen_<robot>_kernels)`,
// then one target, bipedgen_<robot>::kernels (the standard library only).
#pragma once

#include <string>
#include <vector>

#include <bipedgen/derive/generate.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::derive {

// bipedgen_<robot>_kernels with the URDF's robot name in lower case, every
// character outside [a-z0-9] as '_'.
std::string PackageName(const model::RobotModel& robot);

// The package's files, sorted by path, in one flat folder (so it is written
// whole, app/output_files.h): the kernels and manifests as in the repository's
// generated/, a CMakeLists.txt in place of the in-tree one that builds and
// installs the one library, and <package>Config.cmake for find_package.
std::vector<GeneratedFile> PackageFiles(const model::RobotModel& robot, const Generated& kernels);
// The same from the kernels' files, moved (a G1's are 4.3 MB).
std::vector<GeneratedFile> PackageFiles(const model::RobotModel& robot, std::vector<GeneratedFile> files);

}  // namespace bipedgen::derive
