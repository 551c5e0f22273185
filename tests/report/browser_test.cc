// bipedgen report in headless Chromium: the page, with the self-test
// (report_selftest.js) appended, renders every figure, plays the animation,
// checks itself and writes the verdict into document.title ("REPORT-OK
// {json}"); this test reads it with
// --dump-dom, compares the points the charts plot with the CSV (sim.csv's
// masked rows as gaps), and saves a screenshot. Chromium is installed by this test's fixture only
// (setup_chromium.sh); without it the test is skipped, never passed.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "tests/report/report_test_util.h"
#include "tests/report/sim_fixture.h"

#ifndef BIPEDGEN_REPORT_ARTIFACT_DIR
#error "BIPEDGEN_REPORT_ARTIFACT_DIR must name the folder for the screenshot"
#endif
#ifndef BIPEDGEN_REPORT_SELFTEST_JS
#error "BIPEDGEN_REPORT_SELFTEST_JS must name the page's self-test script"
#endif

namespace bipedgen::report_test {
namespace {

using nlohmann::json;

std::string FindChromium() {
  std::vector<std::string> names;
  if (const char* e = std::getenv("BIPEDGEN_CHROMIUM"); e && *e) names.push_back(e);
  names.insert(names.end(), {"chromium", "chromium-browser"});
  for (const std::string& n : names) {
    const CommandResult r = Shell("command -v " + Quote(n));
    if (r.code == 0 && !r.output.empty()) return r.output.substr(0, r.output.find('\n'));
  }
  return {};
}

std::string Unescape(std::string s) {
  const std::pair<const char*, const char*> entities[] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""},
                                                          {"&#39;", "'"}, {"&nbsp;", " "}, {"&amp;", "&"}};
  for (const auto& [from, to] : entities)
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + 1))
      s.replace(p, std::string(from).size(), to);
  return s;
}

std::string ChromiumCommand(const std::string& chromium, const fs::path& profile) {
  return Quote(chromium) +
         " --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update"
         " --disable-sync --no-first-run --no-default-browser-check --disable-extensions"
         // Software WebGL for the 3D view (without it the page shows a note instead).
         " --enable-unsafe-swiftshader"
         " --user-data-dir=" + Quote(profile.string()) + " --virtual-time-budget=10000 --window-size=1400,2400";
}

TEST(ReportBrowser, PageRendersPlaysAndPlotsTheCsvNumbers) {
  const std::string chromium = FindChromium();
  if (chromium.empty())
    GTEST_SKIP() << "Chromium is not installed: the fixture tests/report/setup_chromium.sh could not install Debian's "
                    "'chromium' (no network, no root or no apt?); set BIPEDGEN_CHROMIUM to a browser to run this test";

  const fs::path dir = TempDir("bipedgen-report-browser");
  const RemoveOnExit cleanup{dir};
  // What scripts/run does: an optimize run, then its report (with the
  // optimizer's progress figures from solver.json's history); and a
  // simulation of it for the physics figures, the hand-made one, which has
  // samples without a loaded sole (its CoP is masked).
  const CommandResult optimize = Bipedgen("optimize -q --out " + Quote(dir.string()));
  ASSERT_EQ(optimize.code, 0) << optimize.output;
  MakeSimFixture(dir).Write(dir);
  const CommandResult report = Bipedgen("report -q --from " + Quote(dir.string()) + " --out " + Quote(dir.string()));
  ASSERT_EQ(report.code, 0) << report.output;
  // The page as shipped, with the self-test after its own script.
  std::string tested = ReadText(dir / "report.html");
  const std::size_t body_end = tested.rfind("</body>");
  ASSERT_NE(body_end, std::string::npos);
  tested.insert(body_end, "<script>\n" + ReadText(BIPEDGEN_REPORT_SELFTEST_JS) + "</script>\n");
  std::ofstream(dir / "report_selftest.html", std::ios::binary) << tested;
  const std::string url = "file://" + (dir / "report_selftest.html").string();

  // The verdict, from the DOM after the page has run its self-test.
  const fs::path dom = dir / "dom.html";
  const CommandResult dump = Shell("timeout 180 " + ChromiumCommand(chromium, dir / "profile-dom") +
                         " --enable-logging=stderr --v=0 --dump-dom " + Quote(url) + " > " + Quote(dom.string()));
  ASSERT_EQ(dump.code, 0) << dump.output;
  // The browser's own log of the page's console: no uncaught exception.
  EXPECT_EQ(dump.output.find("Uncaught"), std::string::npos) << dump.output;
  const std::string html = ReadText(dom);
  const std::size_t a = html.find("<title>"), b = html.find("</title>");
  ASSERT_NE(a, std::string::npos) << html.substr(0, 2000);
  const std::string title = Unescape(html.substr(a + 7, b - a - 7));
  ASSERT_TRUE(title.rfind("REPORT-OK ", 0) == 0 || title.rfind("REPORT-FAIL ", 0) == 0)
      << "the page did not finish its self-test; title: " << title.substr(0, 500) << "\nchromium: " << dump.output;
  const json v = json::parse(title.substr(title.find(' ') + 1));
  EXPECT_EQ(title.rfind("REPORT-OK ", 0), 0u) << v.dump(1).substr(0, 4000);

  EXPECT_TRUE(v["errors"].empty()) << "console errors: " << v["errors"].dump(1);
  EXPECT_EQ(v["charts"].get<int>(), v["rendered"].get<int>()) << "empty: " << v["empty"].dump();
  EXPECT_GE(v["charts"].get<int>(), static_cast<int>(ExpectedFigures().size()));
  for (const json& view : v["views"]) EXPECT_GT(view["painted"].get<int>(), 0) << view["id"];
  EXPECT_TRUE(v["animation"]["advanced"].get<bool>()) << v["animation"].dump();
  EXPECT_TRUE(v["animation"]["view_changed"].get<bool>()) << v["animation"].dump();
  EXPECT_GT(v["animation"]["t1"].get<double>(), v["animation"]["t0"].get<double>());
  std::printf("animation: %s; 3D view: %s\n", v["animation"].dump().c_str(), v["view3d"].dump().c_str());

  // Every figure expected, and the points each chart plots are the CSV's.
  std::set<std::string> ids;
  for (const json& f : v["figures"]) ids.insert(f["id"].get<std::string>());
  for (const std::string& id : ExpectedFigures()) EXPECT_TRUE(ids.count(id)) << "figure " << id << " not rendered";
  for (const char* id : {"opt_margin", "opt_sway", "sim_zmp_x", "sim_zmp_y", "sim_top", "sim_tilt", "sim_torque_L",
                         "sim_torque_R"})
    EXPECT_TRUE(ids.count(id)) << "figure " << id << " not rendered";
  // The progress figure plots solver.json's history: the margin per iteration.
  const json solver = json::parse(ReadText(dir / "solver.json"));
  const json page = PageData(ReadText(dir / "report.html"));
  const json* margins = nullptr;
  for (const json& f : page["figures"])
    if (f["id"] == "opt_margin") margins = &f["datasets"][0]["points"];
  ASSERT_NE(margins, nullptr);
  ASSERT_EQ(margins->size(), solver["history"].size());
  for (std::size_t k = 0; k < margins->size(); ++k) {
    EXPECT_EQ((*margins)[k][0].get<double>(), solver["history"][k]["iteration"].get<double>());
    EXPECT_EQ((*margins)[k][1].get<double>(), solver["history"][k]["margin_m"].get<double>());
  }
  const Csv run = ReadCsv(dir / "analysis.csv");
  const Csv unbalanced = ReadCsv(dir / "analysis_unbalanced.csv");
  const Csv sim = ReadCsv(dir / "sim.csv");
  int compared = 0, masked = 0;
  for (const json& f : v["figures"]) {
    EXPECT_TRUE(f["ok"].get<bool>()) << f["id"];
    EXPECT_GT(f["painted"].get<int>(), 0) << f["id"];
    for (const json& d : f["datasets"]) {
      if (d["source"].is_null()) continue;
      const json& s = d["source"];
      const Csv& csv = s["table"] == "unbalanced" ? unbalanced : s["table"] == "sim" ? sim : run;
      const auto& xs = csv.at(s["x"].get<std::string>());
      const auto& ys = csv.at(s["y"].get<std::string>());
      EXPECT_EQ(d["n"].get<std::size_t>(), xs.size()) << f["id"] << " " << d["label"];
      for (const json& p : d["samples"]) {
        const std::size_t i = p["i"];
        if (!s["mask"].is_null() && csv.at(s["mask"].get<std::string>()).at(i) == 0) {
          EXPECT_TRUE(p["x"].is_null() && p["y"].is_null()) << f["id"] << " " << d["label"] << " plots masked row " << i;
          ++masked;
          continue;
        }
        const double x = s["sx"].get<double>() * xs.at(i);
        const double y = s["oy"].get<double>() + s["sy"].get<double>() * ys.at(i);
        EXPECT_NEAR(p["x"].get<double>(), x, 1e-12 * std::max(1.0, std::abs(x))) << f["id"] << " " << d["label"] << " i=" << i;
        EXPECT_NEAR(p["y"].get<double>(), y, 1e-12 * std::max(1.0, std::abs(y))) << f["id"] << " " << d["label"] << " i=" << i;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(masked, 0) << "no masked CoP row among the points compared";

  // A screenshot to look at (kept in the build tree).
  const fs::path shot = fs::path(BIPEDGEN_REPORT_ARTIFACT_DIR) / "report_screenshot.png";
  std::error_code ec;
  fs::remove(shot, ec);
  const CommandResult screenshot = Shell("timeout 180 " + ChromiumCommand(chromium, dir / "profile-shot") +
                               " --hide-scrollbars --screenshot=" + Quote(shot.string()) + " " + Quote(url));
  EXPECT_EQ(screenshot.code, 0) << screenshot.output;
  ASSERT_TRUE(fs::is_regular_file(shot)) << screenshot.output;
  EXPECT_GT(fs::file_size(shot), 50000u);
  std::printf("screenshot: %s\n", shot.string().c_str());
}

}  // namespace
}  // namespace bipedgen::report_test
