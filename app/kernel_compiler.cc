#include <bipedgen/app/kernel_compiler.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <bipedgen/model/input_error.h>

extern char** environ;

namespace bipedgen::app {
namespace fs = std::filesystem;

namespace {

constexpr int kErrorLines = 12;           // of the compiler's output, in the message
constexpr std::size_t kErrorChars = 2000;

std::string Joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

// The first lines of what a failed command wrote, on one line.
std::string FirstLines(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::string line, s;
  for (int n = 0; n < kErrorLines && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    s += (s.empty() ? "" : " | ") + line;
  }
  if (s.size() > kErrorChars) s = s.substr(0, kErrorChars) + " ...";
  return s;
}

std::string StatusText(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + ::strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

}  // namespace

void RequireCompiler(const fs::path& compiler) {
  std::error_code ec;
  const bool file = fs::is_regular_file(compiler, ec);
  if (file && ::access(compiler.c_str(), X_OK) == 0) return;
  throw InputError({.what = "no C++ compiler to build the robot's kernels",
                    .where = "compiler " + compiler.string(),
                    .expected = "an executable C++17 compiler (KernelCacheOptions::compiler, else $CXX, else " +
                                std::string(BIPEDGEN_CXX_COMPILER) + ")",
                    .got = !fs::exists(compiler, ec) ? "no such file" : file ? "not executable" : "not a file",
                    .hint = "install g++ or set CXX to a C++17 compiler; a kernel cache warmed on another machine "
                            "needs none (docs/robot-files.md)"});
}

namespace {

// One command, run directly with its output in a log; stdin is /dev/null.
pid_t Spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  ::posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::posix_spawn_file_actions_adddup2(&actions, 2, 1);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int err = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  ::posix_spawn_file_actions_destroy(&actions);
  if (err != 0)
    throw InputError({.what = "cannot run the C++ compiler",
                      .where = Joined(argv),
                      .expected = "an executable C++17 compiler",
                      .got = std::strerror(err),
                      .hint = "set CXX to a C++17 compiler (docs/robot-files.md)"});
  return pid;
}

// The exit status of pid when it has ended, or -1 while it runs. Only our own
// children are waited for: an embedding program's others are left alone.
int Ended(pid_t pid) {
  int status = 0;
  pid_t r;
  do r = ::waitpid(pid, &status, WNOHANG);
  while (r < 0 && errno == EINTR);
  if (r == 0) return -1;
  return r == pid ? status : 0x7f00;  // lost (SIGCHLD ignored): reported as exit status 127
}

struct Job {
  std::vector<std::string> argv;
  fs::path log;
  pid_t pid = -1;
};

// Runs the jobs, `parallel` at a time, in order; on the first failure stops
// the others (our own children, by pid) and throws with its output.
void RunAll(std::vector<Job>& jobs, unsigned parallel) {
  std::size_t next = 0, running = 0;
  const auto stop_all = [&] {
    for (Job& j : jobs)
      if (j.pid > 0) {
        ::kill(j.pid, SIGKILL);
        int status;
        while (::waitpid(j.pid, &status, 0) < 0 && errno == EINTR) {
        }
        j.pid = -1;
      }
  };
  try {
    while (next < jobs.size() || running > 0) {
      while (running < parallel && next < jobs.size()) {
        jobs[next].pid = Spawn(jobs[next].argv, jobs[next].log);
        ++next, ++running;
      }
      bool any = false;
      for (Job& j : jobs) {
        if (j.pid <= 0) continue;
        const int status = Ended(j.pid);
        if (status < 0) continue;
        j.pid = -1, --running, any = true;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0) continue;
        const std::string output = FirstLines(j.log);
        stop_all();
        throw InputError({.what = "the robot's kernel package did not compile",
                          .where = Joined(j.argv),
                          .expected = "the compiler to build the derived C++17 kernels",
                          .got = StatusText(status) + (output.empty() ? " and no output" : ": " + output),
                          .hint = "set CXX to a C++17 compiler (g++ or clang++), or build the package by hand: "
                                  "bipedgen derive --robot <urdf> --out DIR (docs/robot-files.md)"});
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } catch (...) {
    stop_all();
    throw;
  }
}

}  // namespace

fs::path ChosenCompiler(const std::string& requested) {
  std::string name = requested;
  if (const char* cxx = std::getenv("CXX"); name.empty() && cxx != nullptr) name = cxx;
  if (name.empty()) name = BIPEDGEN_CXX_COMPILER;
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return name;
}

std::vector<std::string> KernelCompileFlags() {
  std::vector<std::string> flags = {"-std=c++17", "-O2", "-fPIC", "-fvisibility=hidden", "-ffp-contract=off"};
  if (const char* extra = std::getenv(kKernelFlagsVariable); extra != nullptr) {
    std::istringstream words(extra);
    for (std::string w; words >> w;) flags.push_back(w);
  }
  return flags;
}

const std::vector<std::string>& KernelLinkFlags() {
  static const std::vector<std::string> flags = {"-shared", "-Wl,-z,defs"};
  return flags;
}

void CompileSharedLibrary(const fs::path& compiler, const std::vector<fs::path>& sources, const fs::path& library,
                          const fs::path& work) {
  RequireCompiler(compiler);
  // The largest first: the two sensitivity kernels take most of the time.
  std::vector<std::pair<std::uintmax_t, fs::path>> by_size;
  for (const fs::path& s : sources) {
    std::error_code ec;
    by_size.emplace_back(fs::file_size(s, ec), s);
  }
  std::stable_sort(by_size.begin(), by_size.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Job> compiles;
  std::vector<std::string> link = {compiler.string()};
  for (const auto& [size, source] : by_size) {
    const fs::path object = work / (source.stem().string() + ".o");
    Job job{.argv = {compiler.string()}, .log = work / (source.stem().string() + ".log")};
    for (const std::string& f : KernelCompileFlags()) job.argv.push_back(f);
    for (const std::string& a : {std::string("-c"), source.string(), std::string("-o"), object.string()})
      job.argv.push_back(a);
    compiles.push_back(std::move(job));
    link.push_back(object.string());
  }
  RunAll(compiles, std::max(1u, std::thread::hardware_concurrency()));
  for (const std::string& f : KernelLinkFlags()) link.push_back(f);
  for (const std::string& a : {std::string("-o"), library.string()}) link.push_back(a);
  std::vector<Job> linking = {Job{.argv = link, .log = work / "link.log"}};
  RunAll(linking, 1);
}

}  // namespace bipedgen::app
