// The kernel loader's cache on disk (app/robot_kernels.h): where it is, the
// digest that names an entry, and the entry written whole into a temporary
// folder beside its place and renamed into it, so an entry is either complete
// or absent (docs/robot-files.md, "Another robot's kernels at run time").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <bipedgen/derive/generate.h>

namespace bipedgen::app {

// Bumped whenever an entry's layout, the shim or the build changes.
inline constexpr int kKernelCacheFormat = 1;

// `requested` if not empty, else $BIPEDGEN_KERNEL_CACHE, else
// $XDG_CACHE_HOME/bipedgen/kernels, else $HOME/.cache/bipedgen/kernels.
// Throws InputError when none of them is set.
std::filesystem::path KernelCacheFolder(const std::filesystem::path& requested);

// 16 hex digits of FNV-1a 64 over each file's path and bytes, the shim, the
// compiler's path, the flags and kKernelCacheFormat.
std::string KernelDigest(const std::vector<derive::GeneratedFile>& package, const std::string& shim,
                         const std::filesystem::path& compiler);

// An entry's files, relative to its folder.
inline constexpr const char* kEntryPackage = "package";  // the package, as `bipedgen derive --out` writes it
inline constexpr const char* kEntryShim = "kernel_table.cc";
inline constexpr const char* kEntryLibrary = "kernels.so";

// The cache's lock (flock on <cache>/.lock), held while an entry is built: a
// second process wanting the same kernels waits, then finds them, rather than
// compiling them again. Creates the cache folder. Throws InputError when the
// folder cannot be written.
class KernelCacheLock {
 public:
  explicit KernelCacheLock(const std::filesystem::path& cache);
  ~KernelCacheLock();
  KernelCacheLock(const KernelCacheLock&) = delete;
  KernelCacheLock& operator=(const KernelCacheLock&) = delete;

 private:
  int fd_ = -1;
};

// Under the lock: the temporary and stale folders that processes now gone
// left in the cache.
void RemoveDeadTemporaries(const std::filesystem::path& cache);

// Moves an entry that does not load out of the way and removes it (a process
// may still have its library open: the rename leaves that one mapped).
void DiscardEntry(const std::filesystem::path& entry);

// The fresh, empty folder an entry is built in, beside `entry`.
std::filesystem::path BeginEntry(const std::filesystem::path& entry);
// Writes a file of the entry being built (relative to its folder).
void WriteEntryFile(const std::filesystem::path& building, const std::string& relative, const std::string& content);
// Renames the built folder into place; false (the built one removed) when
// another process's entry is already there.
bool CommitEntry(const std::filesystem::path& building, const std::filesystem::path& entry);

}  // namespace bipedgen::app
