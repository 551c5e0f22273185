// Shared by the report tests: temporary folders, a small CSV reader
// independent of the code under test, and the page's embedded data block
// (running commands and reading files: tests/support/command.h).
#pragma once

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef BIPEDGEN_EXE
#error "BIPEDGEN_EXE must name the bipedgen executable"
#endif

#include "tests/support/command.h"

namespace bipedgen::report_test {

namespace fs = std::filesystem;

using test_support::CommandResult;
using test_support::Bipedgen;
using test_support::Quote;
using test_support::ReadText;
using test_support::Shell;

// A fresh folder under the system's temporary directory.
inline fs::path TempDir(const std::string& stem) {
  const fs::path base = fs::temp_directory_path();
  for (int i = 0;; ++i) {
    fs::path d = base / (stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(i));
    if (fs::create_directory(d)) return d;
  }
}

// Removes a folder when it goes out of scope (also after a failed ASSERT).
struct RemoveOnExit {
  fs::path path;
  ~RemoveOnExit() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

using Csv = std::map<std::string, std::vector<double>>;

inline Csv ReadCsv(const fs::path& p) {
  std::ifstream is(p);
  std::string line;
  std::vector<std::string> names;
  Csv csv;
  if (!std::getline(is, line)) throw std::runtime_error("empty CSV " + p.string());
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) names.push_back(f);
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    std::stringstream r(line);
    std::size_t i = 0;
    for (std::string f; std::getline(r, f, ','); ++i) csv[names.at(i)].push_back(std::stod(f));
  }
  return csv;
}

inline std::vector<std::string> CsvHeader(const fs::path& p) {
  std::ifstream is(p);
  std::string line;
  std::getline(is, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) names.push_back(f);
  return names;
}

// The JSON in <script type="application/json" id="bipedgen-data">…</script>.
inline nlohmann::json PageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"bipedgen-data\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) throw std::runtime_error("no data block in the page");
  const std::size_t b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

// Figure ids the page must carry for the default run (the paper's fig. 4-11,
// the top view, margins, springs, friction).
inline const std::vector<std::string>& ExpectedFigures() {
  static const std::vector<std::string> ids = {"fig4a", "fig4b",  "fig5a",  "fig5b",  "fig6",   "fig7a", "fig7b",
                                               "fig8",  "fig9a",  "fig9b",  "fig10a", "fig10b", "fig11a", "fig11b",
                                               "fig11c", "top",   "margin", "springs", "friction"};
  return ids;
}

}  // namespace bipedgen::report_test
