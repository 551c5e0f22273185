#include <bipedgen/app/kernel_cache.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <system_error>

#include <bipedgen/app/kernel_compiler.h>
#include <bipedgen/derive/symbolic/kernel.h>
#include <bipedgen/model/input_error.h>

namespace bipedgen::app {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kTemporaryMark = ".tmp.", kStaleMark = ".stale.";

[[noreturn]] void FailCache(const fs::path& p, const std::string& what, int err) {
  throw InputError({.what = what,
                    .where = p.string(),
                    .expected = "a writable kernel cache folder",
                    .got = std::strerror(err),
                    .hint = "set BIPEDGEN_KERNEL_CACHE (or KernelCacheOptions::folder) to a writable folder"});
}

std::string NonEmpty(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : "";
}

// The pid a temporary's name ends in (".<digest>.tmp.<pid>.<n>"), or 0.
long OwnerPid(const std::string& name) {
  for (const std::string_view mark : {kTemporaryMark, kStaleMark}) {
    const std::size_t at = name.find(mark);
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    const std::string rest = name.substr(at + mark.size());
    char* end = nullptr;
    const long pid = std::strtol(rest.c_str(), &end, 10);
    if (end != rest.c_str() && (*end == '\0' || *end == '.')) return pid;
  }
  return 0;
}

// A name of its own beside `entry` for each temporary of this process.
fs::path Beside(const fs::path& entry, std::string_view mark) {
  static std::atomic<unsigned> serial{0};
  return entry.parent_path() /
         fmt::format(".{}{}{}.{}", entry.filename().string(), mark, ::getpid(), serial.fetch_add(1));
}

}  // namespace

fs::path KernelCacheFolder(const fs::path& requested) {
  if (!requested.empty()) return requested;
  if (const std::string v = NonEmpty("BIPEDGEN_KERNEL_CACHE"); !v.empty()) return v;
  // The XDG base directory specification ignores a relative XDG_CACHE_HOME.
  if (const fs::path xdg = NonEmpty("XDG_CACHE_HOME"); xdg.is_absolute()) return xdg / "bipedgen" / "kernels";
  if (const std::string home = NonEmpty("HOME"); !home.empty())
    return fs::path(home) / ".cache" / "bipedgen" / "kernels";
  throw InputError({.what = "no folder for the kernel cache",
                    .where = "$BIPEDGEN_KERNEL_CACHE, $XDG_CACHE_HOME, $HOME",
                    .expected = "one of them set (or KernelCacheOptions::folder)",
                    .got = "none set",
                    .hint = "set BIPEDGEN_KERNEL_CACHE to a writable folder"});
}

std::string KernelDigest(const std::vector<derive::GeneratedFile>& package, const std::string& shim,
                         const fs::path& compiler) {
  // Each part with its length, so that no two inputs give the same text.
  std::string text;
  const auto add = [&text](std::string_view part) { (text += std::to_string(part.size())) += ':', text += part; };
  add(fmt::format("bipedgen kernel cache format {}", kKernelCacheFormat));
  for (const derive::GeneratedFile& f : package) add(f.path), add(f.content);
  add(shim);
  add(compiler.string());
  for (const std::string& flag : KernelCompileFlags()) add(flag);
  add("link");
  for (const std::string& flag : KernelLinkFlags()) add(flag);
  return fmt::format("{:016x}", symbolic::Fnv1a64(text));
}

KernelCacheLock::KernelCacheLock(const fs::path& cache) {
  std::error_code ec;
  fs::create_directories(cache, ec);
  if (ec) FailCache(cache, "cannot create the kernel cache folder", ec.value());
  const fs::path lock = cache / ".lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) FailCache(lock, "cannot create the kernel cache's lock file", errno);
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno == EINTR) continue;
    const int err = errno;
    ::close(fd_);
    FailCache(lock, "cannot lock the kernel cache", err);
  }
}

KernelCacheLock::~KernelCacheLock() { ::close(fd_); }

void RemoveDeadTemporaries(const fs::path& cache) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(cache, ec)) {
    const long pid = OwnerPid(e.path().filename().string());
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

void DiscardEntry(const fs::path& entry) {
  const fs::path aside = Beside(entry, kStaleMark);
  std::error_code ec;
  fs::rename(entry, aside, ec);
  fs::remove_all(ec ? entry : aside, ec);
}

fs::path BeginEntry(const fs::path& entry) {
  const fs::path building = Beside(entry, kTemporaryMark);
  std::error_code ec;
  fs::remove_all(building, ec);
  if (!fs::create_directories(building / kEntryPackage, ec) || ec)
    FailCache(building, "cannot create a folder in the kernel cache", ec ? ec.value() : EEXIST);
  return building;
}

void WriteEntryFile(const fs::path& building, const std::string& relative, const std::string& content) {
  const fs::path path = building / relative;
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  if (!os) FailCache(path, "cannot write the kernel cache", errno);
  os.write(content.data(), static_cast<std::streamsize>(content.size()));
  os.flush();
  if (!os) FailCache(path, "cannot write the kernel cache", errno);
}

bool CommitEntry(const fs::path& building, const fs::path& entry) {
  std::error_code ec;
  fs::rename(building, entry, ec);
  if (!ec) return true;
  const int err = ec.value();
  fs::remove_all(building, ec);
  // Renaming onto a folder that is not empty fails: another process's entry.
  if (err == ENOTEMPTY || err == EEXIST) return false;
  FailCache(entry, "cannot move the built kernels into the cache", err);
}

}  // namespace bipedgen::app
