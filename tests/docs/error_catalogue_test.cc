// docs/errors.md is the catalogue of every error bipedgen reports, message by
// message, with the test that triggers it. This keeps it honest, both ways:
//  - every InputError message raised in model/, runtime/, optimize/, simulate/, app/ and derive/biped/
//    (the `what` of each throw site, placeholders as *) has a row in the
//    "Bad input" section naming the file it is raised in, and every such row's
//    message is raised in the file it names;
//  - every test a row names exists in the test binary it names (from the
//    binary's --gtest_list_tests).
// The messages are read from the sources as written: `what = <expression>`
// (the designated initializer of InputError::Parts, or a variable of that
// name), and the what-argument of the files' own Fail helpers listed below.
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = BIPEDGEN_SOURCE_DIR;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// --- the sources -------------------------------------------------------------------

// The end of the string literal that starts at s[i] (a '"').
std::size_t LiteralEnd(const std::string& s, std::size_t i) {
  for (++i; i < s.size() && s[i] != '"'; ++i)
    if (s[i] == '\\') ++i;
  return i;
}

// The source without comments; string literals kept.
std::string StripComments(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '"') {
      const std::size_t end = LiteralEnd(s, i);
      out += s.substr(i, end - i + 1);
      i = end;
    } else if (s.compare(i, 2, "//") == 0) {
      while (i < s.size() && s[i] != '\n') ++i;
      out += '\n';
    } else if (s.compare(i, 2, "/*") == 0) {
      const std::size_t end = s.find("*/", i + 2);
      i = end == std::string::npos ? s.size() : end + 1;
    } else {
      out += s[i];
    }
  }
  return out;
}

// The expression that starts at s[i], up to a ',', ';' or closing bracket at
// its own depth; `end` is where it stopped.
std::string Expression(const std::string& s, std::size_t i, std::size_t* end = nullptr) {
  int depth = 0;
  std::size_t j = i;
  for (; j < s.size(); ++j) {
    const char c = s[j];
    if (c == '"') {
      j = LiteralEnd(s, j);
    } else if (c == '(' || c == '{' || c == '[') {
      ++depth;
    } else if (c == ')' || c == '}' || c == ']') {
      if (depth-- == 0) break;
    } else if ((c == ',' || c == ';') && depth == 0) {
      break;
    }
  }
  if (end) *end = j;
  return s.substr(i, j - i);
}

// The message patterns an expression can give: a ternary gives both
// branches; fmt::format("...", args) its format string with each {} field as
// *; otherwise its string literals in order, anything else between them as *.
// None if it holds no literal (a helper passing its argument on).
std::vector<std::string> Patterns(const std::string& e) {
  int depth = 0;
  std::size_t question = std::string::npos;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const char c = e[i];
    if (c == '"') {
      i = LiteralEnd(e, i);
    } else if (c == '(' || c == '{' || c == '[') {
      ++depth;
    } else if (c == ')' || c == '}' || c == ']') {
      --depth;
    } else if (depth == 0 && c == '?' && question == std::string::npos) {
      question = i;
    } else if (depth == 0 && c == ':' && question != std::string::npos && e[i + 1] != ':' && e[i - 1] != ':') {
      std::vector<std::string> both = Patterns(e.substr(question + 1, i - question - 1));
      for (std::string& p : Patterns(e.substr(i + 1))) both.push_back(std::move(p));
      return both;
    }
  }
  static const std::regex kFormat(R"(^\s*(fmt::)?format\(\s*")");
  const bool format = std::regex_search(e, kFormat);
  std::string pattern;
  bool literal = false;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] == '"') {
      const std::size_t end = LiteralEnd(e, i);
      for (std::size_t k = i + 1; k < end; ++k) pattern += e[k] == '\\' ? e[++k] : e[k];
      literal = true;
      if (format) break;  // the rest are the format's arguments: its fields stand for them
      i = end;
    } else if (!format && !std::isspace(static_cast<unsigned char>(e[i]))) {
      pattern += '*';
    }
  }
  if (!literal) return {};
  pattern = std::regex_replace(pattern, std::regex(R"(\{[^}]*\})"), "*");
  return {std::regex_replace(pattern, std::regex(R"(\*+)"), "*")};
}

// Helpers that take the what as an argument: file, name, argument index.
struct Helper {
  const char* file;
  const char* name;
  int what_argument;
};
constexpr Helper kHelpers[] = {
    {"model/robot_loader.cc", "Fail", 1},
    {"model/urdf_checks.cc", "Fail", 1},
    {"model/role_map.cc", "Fail", 1},
    {"model/leg_chain.cc", "Fail", 1},
    {"model/link_masses.cc", "Fail", 1},
    {"model/foot_sole.cc", "Fail", 1},
    {"runtime/smoothing_spline.cc", "Fail", 0},
    {"app/output_files.cc", "FailWrite", 1},
    {"app/kernel_cache.cc", "FailCache", 1},
};

using Site = std::pair<std::string, std::string>;  // file, pattern

std::set<Site> SourceSites() {
  std::set<Site> sites;
  for (const char* dir : {"model", "runtime", "optimize", "simulate", "app", "derive/biped"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kSource / dir)) {
      if (entry.path().extension() != ".cc") continue;
      const std::string file = fs::relative(entry.path(), kSource).generic_string();
      const std::string s = StripComments(ReadText(entry.path()));
      // what = <expression>, not what == ...
      static const std::regex kWhat(R"((^|[^A-Za-z0-9_])what\s*=(?!=)\s*)");
      for (auto it = std::sregex_iterator(s.begin(), s.end(), kWhat); it != std::sregex_iterator(); ++it) {
        const std::size_t at = static_cast<std::size_t>(it->position() + it->length());
        for (const std::string& p : Patterns(Expression(s, at))) sites.insert({file, p});
      }
      for (const Helper& h : kHelpers) {
        if (file != h.file) continue;
        const std::regex call(std::string(R"((^|[^A-Za-z0-9_]))") + h.name + R"(\()");
        for (auto it = std::sregex_iterator(s.begin(), s.end(), call); it != std::sregex_iterator(); ++it) {
          std::size_t at = static_cast<std::size_t>(it->position() + it->length());
          std::string argument;
          for (int a = 0; a <= h.what_argument && at < s.size(); ++a) {
            std::size_t end = 0;
            argument = Expression(s, at, &end);
            at = end + 1;
          }
          for (const std::string& p : Patterns(argument)) sites.insert({file, p});
        }
      }
    }
  }
  return sites;
}

// --- the catalogue -------------------------------------------------------------------

struct Row {
  int line = 0;
  std::string section;
  std::string file, message, exit;
  std::vector<std::pair<std::string, std::string>> tests;  // binary, Suite.Name
  bool untested = false;                                    // "none: <why>"
  std::string why;
};

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool code = false;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '`') code = !code;
    if (line[i] == '|' && !code) {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

std::vector<std::string> CodeSpans(const std::string& cell) {
  std::vector<std::string> spans;
  for (std::size_t i = cell.find('`'); i != std::string::npos; i = cell.find('`', i + 1)) {
    const std::size_t end = cell.find('`', i + 1);
    if (end == std::string::npos) break;
    spans.push_back(cell.substr(i + 1, end - i - 1));
    i = end;
  }
  return spans;
}

// Rows of the catalogue tables: | raised in | message | exit | test(s) |.
std::vector<Row> CatalogueRows() {
  std::vector<Row> rows;
  std::istringstream doc(ReadText(kSource / "docs/errors.md"));
  std::string line, section;
  int number = 0;
  while (std::getline(doc, line)) {
    ++number;
    if (line.rfind("## ", 0) == 0) section = line.substr(3);
    if (line.rfind("| `", 0) != 0) continue;
    const std::vector<std::string> c = Cells(line);
    if (c.size() != 4) continue;
    Row r;
    r.line = number;
    r.section = section;
    const std::vector<std::string> file = CodeSpans(c[0]), message = CodeSpans(c[1]);
    r.file = file.empty() ? "" : file.front();
    r.message = message.empty() ? "" : message.front();
    r.exit = c[2];
    r.untested = c[3].rfind("none: ", 0) == 0;
    if (r.untested) r.why = c[3].substr(6);
    for (const std::string& t : r.untested ? std::vector<std::string>() : CodeSpans(c[3])) {
      const std::size_t space = t.find(' ');
      if (space != std::string::npos) r.tests.emplace_back(t.substr(0, space), t.substr(space + 1));
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

bool IsBadInputSection(const std::string& section) { return section.rfind("Bad input", 0) == 0; }

// Whether a row's message (placeholders as <...>) is what the source's pattern
// (fields as *) says: the literal parts equal, and each * standing for text
// that holds a placeholder, so "invalid *" is not "invalid smoothing target"
// but is "invalid <seconds_per_sample or speed_limit>".
bool Describes(const std::string& message, const std::string& pattern) {
  std::string rx;
  for (const char c : pattern) {
    if (c == '*') rx += "(.*<.*>.*)";
    else if (std::string_view("\\^$.|?+()[]{}").find(c) != std::string_view::npos) rx += std::string("\\") + c;
    else rx += c;
  }
  return std::regex_match(message, std::regex(rx));
}

bool Documented(const std::vector<Row>& rows, const Site& site) {
  for (const Row& r : rows)
    if (IsBadInputSection(r.section) && r.file == site.first && Describes(r.message, site.second)) return true;
  return false;
}

// "name=path,name=path" from the build.
std::map<std::string, std::string> Binaries() {
  std::map<std::string, std::string> m;
  std::istringstream s(BIPEDGEN_TEST_BINARIES);
  for (std::string item; std::getline(s, item, ',');) {
    const std::size_t eq = item.find('=');
    if (eq != std::string::npos) m[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return m;
}

// Suite.Name of every test in a binary, parameterised ones as listed
// (Malformed/LoadRobotRejects.Case/MissingRoleKey).
std::set<std::string> ListTests(const std::string& binary) {
  std::set<std::string> names;
  FILE* p = popen((binary + " --gtest_list_tests").c_str(), "r");
  std::array<char, 4096> buf;
  std::string suite;
  while (p && fgets(buf.data(), buf.size(), p)) {
    std::string line(buf.data());
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (line.empty()) continue;
    const std::string name = line.substr(0, line.find("  #", 1));
    if (line[0] != ' ') {
      suite = name.substr(0, name.find(' '));
    } else {
      const std::string test = name.substr(name.find_first_not_of(' '));
      names.insert(suite + test.substr(0, test.find(' ')));
    }
  }
  if (p) pclose(p);
  return names;
}

// --- the checks ----------------------------------------------------------------------

TEST(ErrorCatalogue, ReadsTheSourcesAndTheDocument) {
  // The readers find what there is: a broken reader would pass every check.
  const std::set<Site> sites = SourceSites();
  EXPECT_TRUE(sites.contains({"runtime/gait_io.cc", "missing column *"}));
  EXPECT_TRUE(sites.contains({"runtime/gait_io.cc", "time repeated"}));  // a ternary's branch
  EXPECT_TRUE(sites.contains({"model/robot_loader.cc", "cannot read the * file"}));  // a variable
  EXPECT_TRUE(sites.contains({"model/link_masses.cc", "zero mass"}));  // a Fail helper
  EXPECT_TRUE(sites.contains({"app/report/report_page.cc", "* is not installed"}));
  EXPECT_GT(sites.size(), 100u);
  EXPECT_GT(CatalogueRows().size(), 100u);
}

TEST(ErrorCatalogue, DescribesOnlyPlaceholdersAsFields) {
  EXPECT_TRUE(Describes("missing column <name>", "missing column *"));
  EXPECT_TRUE(Describes("non-numeric field in column <n> (<name>)", "non-numeric field in *"));
  EXPECT_TRUE(Describes("zero mass", "zero mass"));
  EXPECT_FALSE(Describes("invalid smoothing target", "invalid *"));
  EXPECT_FALSE(Describes("zero mass", "negative mass"));
  EXPECT_FALSE(Describes("missing column <name> twice", "missing column *s"));
}

TEST(ErrorCatalogue, EveryInputErrorHasARowAndEveryRowIsRaised) {
  const std::set<Site> sites = SourceSites();
  const std::vector<Row> rows = CatalogueRows();
  for (const Row& r : rows) {
    if (!IsBadInputSection(r.section)) continue;
    bool raised = false;
    for (const auto& [file, pattern] : sites) raised = raised || (file == r.file && Describes(r.message, pattern));
    EXPECT_TRUE(raised) << "docs/errors.md:" << r.line << ": no InputError \"" << r.message << "\" is raised in "
                        << r.file;
    EXPECT_TRUE(r.exit == "2" || r.exit == "-") << "docs/errors.md:" << r.line << ": an InputError exits 2";
  }
  for (const Site& site : sites)
    EXPECT_TRUE(Documented(rows, site)) << site.first << " raises \"" << site.second
                                        << "\" (fields as *), which docs/errors.md does not list";
}

TEST(ErrorCatalogue, EveryNamedTestExists) {
  const std::map<std::string, std::string> binaries = Binaries();
  std::map<std::string, std::set<std::string>> listed;
  int rows = 0, untested = 0;
  for (const Row& r : CatalogueRows()) {
    ++rows;
    if (r.untested) {
      ++untested;
      EXPECT_GE(r.why.size(), 20u) << "docs/errors.md:" << r.line << ": say why no test can trigger it";
      continue;
    }
    EXPECT_FALSE(r.tests.empty()) << "docs/errors.md:" << r.line << ": name a test, or say none: and why";
    for (const auto& [binary, test] : r.tests) {
      const auto b = binaries.find(binary);
      if (b == binaries.end()) {
        ADD_FAILURE() << "docs/errors.md:" << r.line << ": unknown test binary " << binary;
        continue;
      }
      if (!listed.contains(binary)) listed[binary] = ListTests(b->second);
      EXPECT_TRUE(listed[binary].contains(test)) << "docs/errors.md:" << r.line << ": " << binary << " has no test "
                                                 << test;
    }
  }
  std::printf("[ catalogue ] %d errors listed, %d with a test, %d untestable (said why)\n", rows, rows - untested,
              untested);
}

}  // namespace
