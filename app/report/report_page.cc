#include <bipedgen/app/report/report_page.h>

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <bipedgen/app/report/report_assets.h>
#include <bipedgen/model/input_error.h>

namespace bipedgen::app::report {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

// The first of the candidates that exists, or throws naming the package.
fs::path Find(const fs::path& dir, std::initializer_list<const char*> candidates, const std::string& package,
              const std::string& what) {
  for (const char* c : candidates)
    if (fs::is_regular_file(dir / c)) return dir / c;
  std::string tried;
  for (const char* c : candidates) tried += (tried.empty() ? "" : ", ") + (dir / c).string();
  throw InputError({.what = what + " is not installed",
                    .where = tried,
                    .expected = "the file of the Debian package " + package,
                    .got = "no such file",
                    .hint = "install it: sudo apt-get install " + package +
                            " (scripts/bootstrap does), or point BIPEDGEN_JS_DIR at its javascript folder"});
}

std::string_view Token(std::string_view s, std::size_t at, std::size_t& length) {
  // "@@NAME@@" at s[at]; length is the token's size, 0 if none.
  length = 0;
  if (s.substr(at, 2) != "@@") return {};
  const std::size_t end = s.find("@@", at + 2);
  if (end == std::string_view::npos || end - at > 40) return {};
  const std::string_view name = s.substr(at + 2, end - at - 2);
  for (char c : name)
    if (!((c >= 'A' && c <= 'Z') || c == '_' || (c >= '0' && c <= '9'))) return {};
  length = end + 2 - at;
  return name;
}

std::string ReplaceAll(std::string s, std::string_view from, std::string_view to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

std::string EscapeHtml(std::string_view s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

std::string DefaultJavaScriptDir() {
  const char* env = std::getenv("BIPEDGEN_JS_DIR");
  return env && *env ? env : "/usr/share/javascript";
}

Libraries LoadLibraries(const std::string& dir, bool with_3d) {
  Libraries l;
  const fs::path chart = Find(dir, {"chart.js/chart.min.js", "chart.js/chart.js", "chart.js/Chart.min.js"},
                              "libjs-chart.js", "Chart.js");
  l.chart_js_path = chart.string();
  l.chart_js = ReadText(chart);
  if (with_3d) {
    const fs::path three = Find(dir, {"three/three.min.js", "three/build/three.min.js", "three/three.js"}, "libjs-three",
                                "three.js (for the 3D view; --no-3d leaves it out)");
    l.three_js_path = three.string();
    l.three_js = ReadText(three);
    const fs::path orbit = fs::path(dir) / "three/examples/js/controls/OrbitControls.js";
    if (fs::is_regular_file(orbit)) l.orbit_controls_js = ReadText(orbit);
  }
  return l;
}

std::string EscapeScript(std::string_view js) {
  std::string s(js);
  // Case-insensitive for "</script": HTML ends the element on any case.
  std::string lower = s;
  for (char& c : lower) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && (lower.compare(i, 8, "</script") == 0 || lower.compare(i, 4, "<!--") == 0)) {
      out += '<';
      out += '\\';
      continue;
    }
    out += s[i];
  }
  return out;
}

std::string EscapeJsonForScript(std::string_view json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string RenderPage(const ReportInputs& in, const Libraries& libs) {
  const std::string title = EscapeHtml(fmt::format("bipedgen report: {}", in.robot.name));
  const std::string data = EscapeJsonForScript(PageData(in).dump());
  std::string three = libs.three_js;
  if (!three.empty() && !libs.orbit_controls_js.empty()) three += "\n;\n" + libs.orbit_controls_js;
  const auto note = [](const std::string& path, const char* package) {
    // Inside a JS comment: no "*/" can come from a path.
    return path.empty() ? std::string("not included") : ReplaceAll(fmt::format("{} from {}", package, path), "*/", "* /");
  };
  const std::string_view t = assets::kPageHtml;
  std::string page;
  page.reserve(t.size() + data.size() + libs.chart_js.size() + three.size() + 100000);
  // One pass over the template: the inlined texts are never scanned for tokens.
  for (std::size_t i = 0; i < t.size();) {
    std::size_t length = 0;
    const std::string_view name = Token(t, i, length);
    if (length == 0) {
      page += t[i++];
      continue;
    }
    if (name == "TITLE") page += title;
    else if (name == "GENERATOR") page += EscapeHtml(in.generator);
    else if (name == "CSS") page += assets::kReportCss;
    else if (name == "CHART_JS") page += EscapeScript(libs.chart_js);
    else if (name == "CHART_JS_NOTE") page += note(libs.chart_js_path, "Chart.js (Debian libjs-chart.js)");
    else if (name == "THREE_JS") page += EscapeScript(three);
    else if (name == "THREE_JS_NOTE") page += note(libs.three_js_path, "three.js (Debian libjs-three)");
    else if (name == "DATA") page += data;
    else if (name == "APP_JS")
      for (const std::string_view js : {assets::kCommonJs, assets::kRobotJs, assets::kFiguresJs, assets::kViewsJs,
                                        assets::kView3dJs, assets::kReportJs})
        page += EscapeScript(js);
    else {
      page += t.substr(i, length);  // not ours: keep it
    }
    i += length;
  }
  return page;
}

std::string RobotTrajectoryCsv(const ColumnTable& run, const RobotInfo& robot) {
  std::array<const std::vector<double>*, kJoints> q{};
  for (int i = 0; i < kJoints; ++i) q[i] = &run.At(fmt::format("th{}{}_rad", i < 6 ? "L" : "R", i % 6 + 1));
  const std::vector<double>& t = run.At("t_s");
  const std::vector<double>* base[3] = {&run.At("O_R_x_m"), &run.At("O_R_y_m"), &run.At("O_R_z_m")};
  std::string s = "t_s";
  for (const std::string& n : robot.joint_names) s += "," + n;
  s += ",base_x_m,base_y_m,base_z_m\n";
  for (std::size_t r = 0; r < t.size(); ++r) {
    s += fmt::format("{}", t[r]);
    for (const auto* c : q) s += fmt::format(",{}", (*c)[r]);
    for (const auto* c : base) s += fmt::format(",{}", (*c)[r]);
    s += '\n';
  }
  return s;
}

}  // namespace bipedgen::app::report
