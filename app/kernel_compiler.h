// Compiling a robot's kernel package into a shared library with the system's
// C++ compiler, run directly (fork and exec with an argument vector, never a
// shell), for the kernel loader (app/robot_kernels.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bipedgen::app {

// The compiler a load uses: `requested` if not empty, else $CXX if set, else
// the compiler bipedgen was built with. A name without '/' is looked up on
// PATH; one not found there is returned as given (a cache hit needs no
// compiler; Compile then reports it missing).
std::filesystem::path ChosenCompiler(const std::string& requested);

// Throws InputError unless the compiler is an executable file (before a
// cache entry is begun: a missing compiler leaves nothing behind).
void RequireCompiler(const std::filesystem::path& compiler);

// The flags of every compile and of the link, in order (the cache's digest
// covers them): C++17, -O2, position-independent, hidden symbols but the
// shim's table, and no floating-point contraction (the kernels are IEEE-exact
// and bit-identical to their batch forms); then, for the compiles, the words
// of $BIPEDGEN_KERNEL_CXXFLAGS if it is set (kKernelFlagsVariable: -O0 for a
// faster compile, -march=native for the machine's vectors).
inline constexpr const char* kKernelFlagsVariable = "BIPEDGEN_KERNEL_CXXFLAGS";
std::vector<std::string> KernelCompileFlags();
const std::vector<std::string>& KernelLinkFlags();

// Compiles each source to an object in work/ (at most as many at once as the
// machine has cores, the largest first) and links them into `library`.
// Throws InputError when a compile or the link fails (naming the command, with the first lines of what the
// compiler wrote). Leaves its objects and logs in work/ for the caller to remove.
void CompileSharedLibrary(const std::filesystem::path& compiler, const std::vector<std::filesystem::path>& sources,
                          const std::filesystem::path& library, const std::filesystem::path& work);

}  // namespace bipedgen::app
