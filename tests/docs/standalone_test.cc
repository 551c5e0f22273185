// The repository stands alone: nothing in the product, its tests or its docs
// refers to a file outside it (the folder of shared material beside the
// repository, its model, benchmark and design notes) or to an issue number of
// the tracker, which is not part of the repository either. Comments and docs say
// what a thing is and point into docs/ (docs/model.md for the model).
//
// Scanned: every file under the product's, tests' and docs' folders and the files
// at the top of the repository. Not scanned: bench/ (its scripts run the outside
// comparison when the shared folder is present), build folders, .git. The docs
// describe that comparison (docs/benchmarks.md) without pointing into the folder.
//
// BIPEDGEN_STANDALONE_ROOT in the environment scans another tree instead of the
// source tree (e.g. an export of an older commit, to see the test fail there).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path Root() {
  if (const char* r = std::getenv("BIPEDGEN_STANDALONE_ROOT"); r != nullptr && *r != '\0') return r;
  return BIPEDGEN_SOURCE_DIR;
}

// The folders of the product, its tests and its docs, scanned in full.
constexpr std::array<std::string_view, 18> kFolders = {
    "model",   "derive", "runtime", "optimize", "simulate", "app",  "generated", "cmake", "scripts",
    "tests",   "fuzz",   "docs",    "data",     "robots",   "examples", ".ci",   ".github",   "python"};

// Written in pieces so that this file does not match itself.
const std::string kDotDot = std::string("..") + "/";
const std::string kShared = std::string("shared") + "/";
const std::array<std::string, 6> kNeedles = {
    kDotDot + "shared",                  // the shared folder beside the repository
    kShared + "data",                    // its data and robots, by any relative path
    kShared + "robots",
    std::string("MODEL") + ".md",        // its notes (case-sensitive: docs/model.md is ours)
    std::string("BENCHMARK") + ".md",
    std::string("DESIGN") + ".md",
};

// The word for a tracker entry, case-insensitive, then an optional 's', spaces,
// an optional '#' and a digit (the cases are in IssueNumbersAreFound). Returns
// the column or npos.
std::size_t FindIssueNumber(const std::string& line) {
  std::string lower(line);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string word = std::string("iss") + "ue";
  for (std::size_t at = lower.find(word); at != std::string::npos; at = lower.find(word, at + 1)) {
    if (at > 0 && std::isalpha(static_cast<unsigned char>(lower[at - 1]))) continue;  // "tissue 3"
    std::size_t i = at + word.size();
    if (i < lower.size() && lower[i] == 's') ++i;
    if (i >= lower.size() || lower[i] != ' ') continue;
    while (i < lower.size() && lower[i] == ' ') ++i;
    if (i < lower.size() && lower[i] == '#') ++i;
    if (i < lower.size() && std::isdigit(static_cast<unsigned char>(lower[i]))) return at;
  }
  return std::string::npos;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// "file:line: what" for each reference to the outside in one file.
void Scan(const fs::path& root, const fs::path& file, std::vector<std::string>& found) {
  const std::string rel = fs::relative(file, root).generic_string();
  std::istringstream text(ReadBytes(file));
  std::string line;
  for (int n = 1; std::getline(text, line); ++n) {
    std::string what;
    for (const std::string& needle : kNeedles)
      if (line.find(needle) != std::string::npos) what += (what.empty() ? "" : ", ") + ("'" + needle + "'");
    if (FindIssueNumber(line) != std::string::npos) what += std::string(what.empty() ? "" : ", ") + "an issue number";
    if (!what.empty()) {
      const std::string shown = line.size() > 160 ? line.substr(0, 160) + "..." : line;
      found.push_back(rel + ":" + std::to_string(n) + ": " + what + ": " + shown);
    }
  }
}

std::vector<fs::path> FilesToScan(const fs::path& root) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(root))
    if (e.is_regular_file()) files.push_back(e.path());
  for (std::string_view folder : kFolders) {
    const fs::path dir = root / folder;
    if (!fs::is_directory(dir)) continue;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Standalone, IssueNumbersAreFound) {
  EXPECT_NE(FindIssueNumber(std::string("(iss") + "ue 19)"), std::string::npos);
  EXPECT_NE(FindIssueNumber(std::string("ISS") + "UES 6 and 16"), std::string::npos);
  EXPECT_NE(FindIssueNumber(std::string("iss") + "ue #3"), std::string::npos);
  EXPECT_EQ(FindIssueNumber("a known issue with 3 parts"), std::string::npos);
  EXPECT_EQ(FindIssueNumber("tissues 4"), std::string::npos);
}

TEST(Standalone, NoReferenceOutsideTheRepository) {
  const fs::path root = Root();
  ASSERT_TRUE(fs::is_directory(root / "docs")) << root << " is not the repository";
  ASSERT_TRUE(fs::is_regular_file(root / "docs" / "model.md"))
      << "docs/model.md, the model every reference points to, is missing";
  const std::vector<fs::path> files = FilesToScan(root);
  ASSERT_GT(files.size(), 100u) << "too few files under " << root;
  std::vector<std::string> found;
  for (const fs::path& f : files) Scan(root, f, found);
  std::string all;
  for (const std::string& f : found) all += "\n  " + f;
  EXPECT_TRUE(found.empty()) << found.size() << " references to files outside the repository or to issue numbers"
                             << " (say what the thing is; the model is docs/model.md):" << all;
}

}  // namespace
