#include <bipedgen/app/data_dir.h>

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace bipedgen::app {
namespace {

namespace fs = std::filesystem;

// The file this code was loaded from: the executable, or the Python extension.
fs::path CodeFile() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&DataDir), &info) != 0 && info.dli_fname != nullptr && *info.dli_fname)
    return fs::path(info.dli_fname);
  return fs::path("/proc/self/exe");
}

std::string Locate() {
  if (const char* env = std::getenv("BIPEDGEN_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  fs::path code = fs::weakly_canonical(fs::absolute(CodeFile(), ec), ec);
  const fs::path first = code.parent_path().parent_path() / "share" / "bipedgen";
  // The nearest of the code's folder and four above it: <prefix>/bin/bipedgen
  // and <build>/app/bipedgen find it one up, the Python extension in
  // <build>/python/bipedgen two up, in <prefix>/lib/python3.X/dist-packages/bipedgen
  // four up. No further, so an installed tree never borrows another's data.
  fs::path dir = code.parent_path();
  for (int up = 0; up <= 4 && !dir.empty(); ++up, dir = dir.parent_path()) {
    const fs::path candidate = dir / "share" / "bipedgen";
    if (fs::exists(candidate / "robots" / "trojnacki2011.urdf", ec)) return candidate.string();
    if (dir == dir.root_path()) break;
  }
  return first.string();
}

}  // namespace

std::string DataDir() {
  static const std::string dir = Locate();
  return dir;
}

}  // namespace bipedgen::app
