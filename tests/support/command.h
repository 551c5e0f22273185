// Running shell commands and the bipedgen executable from tests, and reading
// files: shared by the CLI, adversarial, optimize and report tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace bipedgen::test_support {

struct CommandResult {
  int code = -1;       // the exit code; -1 if the command did not exit normally
  std::string output;  // stdout and stderr
};

// s quoted for /bin/sh.
inline std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a shell command, capturing its stdout and stderr together.
inline CommandResult Shell(const std::string& command) {
  CommandResult r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef BIPEDGEN_EXE
// The bipedgen executable the test target names, with args (quoted by the caller).
inline CommandResult Bipedgen(const std::string& args) { return Shell(Quote(BIPEDGEN_EXE) + " " + args); }
#endif

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace bipedgen::test_support
