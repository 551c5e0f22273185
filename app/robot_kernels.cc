#include <bipedgen/app/robot_kernels.h>

#include <chrono>
#include <optional>
#include <system_error>

#include <bipedgen/app/kernel_cache.h>
#include <bipedgen/app/kernel_compiler.h>
#include <bipedgen/app/kernel_library.h>
#include <bipedgen/derive/biped/parameters.h>
#include <bipedgen/derive/generate.h>
#include <bipedgen/derive/package.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/paper_parameters.h>

namespace bipedgen::app {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The package's header as the shim includes it, from the entry's folder.
std::string PackageHeader() { return std::string(kEntryPackage) + "/biped_kernels.h"; }

// What the set takes from the entry and the robot, once its library is open.
LoadedKernels Loaded(const model::RobotModel& robot, runtime::BipedModel set, const fs::path& entry) {
  LoadedKernels out;
  set.origin = entry.string();
  runtime::SetRobotValues(robot, set);
  out.set = std::move(set);
  out.folder = entry;
  return out;
}

[[noreturn]] void FailLoad(const fs::path& library, const std::string& why) {
  throw InputError({.what = "the compiled kernels do not load",
                    .where = library.string(),
                    .expected = "a shared library with this loader's kernel table",
                    .got = why,
                    .hint = "the compiler must build shared libraries for this machine (set CXX); remove the "
                            "cache folder to start afresh (docs/robot-files.md)"});
}

// The package and the shim in a fresh folder beside the entry, compiled there,
// and renamed into place. Nothing of it is left when it fails.
bool BuildEntry(const std::vector<derive::GeneratedFile>& package, const std::string& shim, const fs::path& compiler,
                const fs::path& entry, double& compile_seconds) {
  const fs::path building = BeginEntry(entry);
  try {
    std::vector<fs::path> sources = {building / kEntryShim};
    for (const derive::GeneratedFile& f : package) {
      WriteEntryFile(building, std::string(kEntryPackage) + "/" + f.path, f.content);
      if (f.path.ends_with(".cc")) sources.push_back(building / kEntryPackage / f.path);
    }
    WriteEntryFile(building, kEntryShim, shim);
    const fs::path work = building / "build";
    std::error_code ec;
    fs::create_directory(work, ec);
    const auto t0 = Clock::now();
    CompileSharedLibrary(compiler, sources, building / kEntryLibrary, work);
    compile_seconds = Since(t0);
    fs::remove_all(work, ec);  // objects and logs: the entry keeps the sources and the library
  } catch (...) {
    std::error_code ec;
    fs::remove_all(building, ec);
    throw;
  }
  return CommitEntry(building, entry);
}

}  // namespace

LoadedKernels LoadRobotKernels(const model::RobotModel& robot, const KernelCacheOptions& options,
                               model::InertiaModel inertia) {
  const biped::RobotParameters parameters = biped::ReadParameters(robot, inertia);
  if (parameters.paper_layout) {
    LoadedKernels shipped;
    shipped.set = runtime::ShippedKernels(robot);
    shipped.warnings = parameters.inertia_warnings;
    return shipped;
  }

  const auto t0 = Clock::now();
  const derive::Generated gen =
      derive::GenerateKernels(robot, derive::KernelSet::kProduct, symbolic::ScalarType::kDouble, inertia);
  const std::vector<derive::GeneratedFile> package = derive::PackageFiles(robot, gen);
  const int num_parameters = static_cast<int>(parameters.kernel_params.size());
  const double derive_seconds = Since(t0);

  const std::string shim = KernelTableShim(PackageHeader());
  const fs::path compiler = ChosenCompiler(options.compiler);
  const fs::path cache = KernelCacheFolder(options.folder);
  const fs::path entry = cache / KernelDigest(package, shim, compiler);
  const fs::path library = entry / kEntryLibrary;
  std::string why;
  const auto open = [&]() -> std::optional<runtime::BipedModel> {
    why.clear();
    std::error_code ec;
    if (!fs::exists(library, ec)) return std::nullopt;
    return OpenKernelLibrary(library, num_parameters, why);
  };

  // A hit needs neither the lock nor a compiler.
  if (std::optional<runtime::BipedModel> set = open()) {
    LoadedKernels out = Loaded(robot, std::move(*set), entry);
    out.derive_seconds = derive_seconds;
    out.warnings = parameters.inertia_warnings;
    return out;
  }
  RequireCompiler(compiler);  // before anything is written
  KernelCacheLock lock(cache);
  RemoveDeadTemporaries(cache);
  // Another process may have built it while this one waited for the lock.
  std::optional<runtime::BipedModel> set = open();
  double compile_seconds = 0.0;
  bool compiled = false;
  if (!set) {
    std::error_code ec;
    if (fs::exists(entry, ec)) DiscardEntry(entry);  // half-written or corrupted: rebuilt, not trusted
    compiled = BuildEntry(package, shim, compiler, entry, compile_seconds);
    set = open();
    if (!set) {
      if (compiled) DiscardEntry(entry);
      FailLoad(library, why.empty() ? "no library in the cache entry" : why);
    }
  }
  LoadedKernels out = Loaded(robot, std::move(*set), entry);
  out.compiled = compiled;
  out.derive_seconds = derive_seconds;
  out.compile_seconds = compile_seconds;
  out.warnings = parameters.inertia_warnings;
  return out;
}

}  // namespace bipedgen::app
