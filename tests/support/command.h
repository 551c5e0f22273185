// Running shell commands and the bipedgen executable from tests, and reading
// files and CSV columns: shared by the CLI, adversarial, optimize and report tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// One column of CSV text with a header row, by name; empty if there is none.
inline std::vector<double> CsvColumn(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line, field;
  std::getline(in, line);
  std::istringstream header(line);
  int index = -1;
  for (int k = 0; std::getline(header, field, ','); ++k)
    if (field == name) index = k;
  std::vector<double> values;
  if (index < 0) return values;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (int k = 0; std::getline(row, field, ','); ++k)
      if (k == index) values.push_back(std::stod(field));
  }
  return values;
}

}  // namespace bipedgen::test_support
