// bipedgen report on the default robot and gait: the page stands alone (no
// network address in any src or href, Chart.js inlined), every figure is there
// with its data, the data are the run's own CSV numbers, and the trajectories
// for replay carry the URDF's joint names.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <set>

#include <bipedgen/app/report/column_table.h>
#include <bipedgen/app/report/report_page.h>
#include <bipedgen/model/input_error.h>
#include "tests/report/report_test_util.h"

namespace bipedgen::report_test {
namespace {

using nlohmann::json;
namespace report = bipedgen::app::report;

class ReportPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(TempDir("bipedgen-report"));
    run_ = new CommandResult(Bipedgen("report -q --amplitude 0.2 --phase 1.5708 --out " + Quote(dir_->string())));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
    delete run_;
  }
  void SetUp() override { ASSERT_EQ(run_->code, 0) << run_->output; }
  static const fs::path& Dir() { return *dir_; }
  static std::string Html() { return ReadText(Dir() / "report.html"); }

  static fs::path* dir_;
  static CommandResult* run_;
};
fs::path* ReportPage::dir_ = nullptr;
CommandResult* ReportPage::run_ = nullptr;

const json& Figure(const json& data, const std::string& id) {
  for (const json& f : data["figures"])
    if (f["id"] == id) return f;
  throw std::runtime_error("no figure " + id);
}

TEST_F(ReportPage, WritesThePageAndTheFilesBesideIt) {
  for (const char* f : {"report.html", "robot_trajectory.csv", "analysis.csv", "analysis.json",
                        "analysis_unbalanced.csv", "inputs.json", "trojnacki2011.urdf"})
    EXPECT_TRUE(fs::is_regular_file(Dir() / f)) << f;
  EXPECT_EQ(ReadText(Dir() / "trojnacki2011.urdf"), ReadText(fs::path(BIPEDGEN_SOURCE_DIR) / "robots/trojnacki2011.urdf"));
}

TEST_F(ReportPage, IsSelfContained) {
  const std::string html = Html();
  // Every src= and href= attribute: nothing from the network.
  const std::regex attr(R"((src|href)\s*=\s*["']([^"']*)["'])", std::regex::icase);
  int attributes = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it) {
    const std::string url = (*it)[2];
    ++attributes;
    EXPECT_EQ(url.find("http://"), std::string::npos) << url;
    EXPECT_EQ(url.find("https://"), std::string::npos) << url;
    EXPECT_NE(url.rfind("//", 0), 0u) << url;
  }
  // No external script or style sheet at all.
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<script[^>]*\ssrc\s*=)", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<link[^>]*stylesheet)", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(@import)", std::regex::icase)));
  (void)attributes;
}

TEST_F(ReportPage, InlinesChartJsAndThreeFromTheirDebianPackages) {
  const std::string html = Html();
  const report::Libraries libs = report::LoadLibraries(report::DefaultJavaScriptDir(), true);
  ASSERT_GT(libs.chart_js.size(), 100000u);
  EXPECT_NE(libs.chart_js.find("Chart.js v3"), std::string::npos) << libs.chart_js_path;
  EXPECT_NE(html.find(report::EscapeScript(libs.chart_js)), std::string::npos) << "Chart.js is not inlined";
  EXPECT_NE(html.find(report::EscapeScript(libs.three_js)), std::string::npos) << "three.js is not inlined";
}

TEST_F(ReportPage, EmbedsTheRunsCsvNumbersExactly) {
  const json data = PageData(Html());
  for (const auto& [table, file] : {std::pair{"run", "analysis.csv"}, std::pair{"unbalanced", "analysis_unbalanced.csv"}}) {
    const Csv csv = ReadCsv(Dir() / file);
    const json& cols = data["tables"][table]["columns"];
    ASSERT_EQ(cols.size(), csv.size()) << table;
    for (const auto& [name, values] : csv) {
      ASSERT_TRUE(cols.contains(name)) << table << " " << name;
      const std::vector<double> page = cols[name].get<std::vector<double>>();
      ASSERT_EQ(page.size(), values.size()) << name;
      for (std::size_t i = 0; i < values.size(); ++i) ASSERT_EQ(page[i], values[i]) << table << " " << name << " row " << i;
    }
  }
}

TEST_F(ReportPage, CarriesEveryFigureWithTitleAxesAndData) {
  const json data = PageData(Html());
  std::set<std::string> ids;
  for (const json& f : data["figures"]) ids.insert(f["id"].get<std::string>());
  for (const std::string& id : ExpectedFigures()) {
    ASSERT_TRUE(ids.count(id)) << "missing figure " << id;
    const json& f = Figure(data, id);
    const std::string title = f["title"];
    if (id.rfind("fig", 0) == 0) {
      const std::string number = std::regex_replace(id.substr(3), std::regex("[a-z]$"), "");
      EXPECT_EQ(title.rfind("Fig. " + number, 0), 0u) << title;
    }
    // Both axes labelled, with a unit in brackets.
    EXPECT_NE(f["x_label"].get<std::string>().find('['), std::string::npos) << id;
    EXPECT_NE(f["y_label"].get<std::string>().find('['), std::string::npos) << id;
    ASSERT_FALSE(f["datasets"].empty()) << id;
    for (const json& d : f["datasets"]) {
      if (d.contains("points")) {
        EXPECT_GT(d["points"].size(), 2u) << id << " " << d["label"];
        continue;
      }
      const json& table = data["tables"][d["table"].get<std::string>()]["columns"];
      ASSERT_TRUE(table.contains(d["x"].get<std::string>())) << id << " " << d["x"];
      ASSERT_TRUE(table.contains(d["y"].get<std::string>())) << id << " " << d["y"];
      EXPECT_GT(table[d["y"].get<std::string>()].size(), 10u);
    }
  }
  // Fig. 5 and 7a come from the unbalanced case, 7b from the run.
  for (const json& d : Figure(data, "fig5a")["datasets"]) EXPECT_EQ(d["table"], "unbalanced");
  EXPECT_EQ(Figure(data, "fig7a")["datasets"][0]["table"], "unbalanced");
  EXPECT_EQ(Figure(data, "fig7b")["datasets"][0]["table"], "run");
  // Fig. 9b shows both ZMP forms.
  std::set<std::string> zmp;
  for (const json& d : Figure(data, "fig9b")["datasets"]) zmp.insert(d["y"].get<std::string>());
  EXPECT_EQ(zmp, (std::set<std::string>{"R_ZMP5_x_m", "R_ZMP5_y_m", "R_ZMP6_x_m", "R_ZMP6_y_m"}));
  // Fig. 11: all three components of both feet.
  std::set<std::string> forces;
  for (const char* id : {"fig11a", "fig11b", "fig11c"})
    for (const json& d : Figure(data, id)["datasets"]) forces.insert(d["y"].get<std::string>());
  EXPECT_EQ(forces.size(), 6u);
  // No solver.json in this run: a note instead of the optimizer's plots.
  EXPECT_FALSE(data["meta"]["has_solver"].get<bool>());
}

TEST_F(ReportPage, UnbalancedFeetStayAtHalfTheHipDistance) {
  // Without balancing y_F = +-d0/2 throughout (the paper, before fig. 8).
  const Csv u = ReadCsv(Dir() / "analysis_unbalanced.csv");
  for (double y : u.at("R_F_L_y_m")) EXPECT_NEAR(y, 0.031, 1e-12);
  for (double y : u.at("R_F_R_y_m")) EXPECT_NEAR(y, -0.031, 1e-12);
  const Csv r = ReadCsv(Dir() / "analysis.csv");
  double spread = 0;
  for (double y : r.at("R_F_L_y_m")) spread = std::max(spread, std::abs(y - 0.031));
  EXPECT_GT(spread, 0.005) << "the balanced run should move the feet sideways in R (fig. 8)";
}

TEST_F(ReportPage, FootholdsAreWhereTheStandingFootIs) {
  const json data = PageData(Html());
  const Csv r = ReadCsv(Dir() / "analysis.csv");
  ASSERT_GE(data["footholds"].size(), 4u);
  const auto& t = r.at("t_s");
  int with_support = 0;
  for (const json& h : data["footholds"]) {
    const int leg = h["leg"];
    const std::string L = leg ? "R" : "L";
    // Wherever this foot is the support leg within its interval, O_F does not
    // move, and O_S stays at the foothold within the foot's slight pitch
    // (th5 follows eq. 1 through the smoothed joint paths).
    int checked = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < h["t_begin_s"].get<double>() || t[i] > h["t_end_s"].get<double>()) continue;
      if (std::lround(r.at("support_leg_0L_1R")[i]) != leg) continue;
      const double x = r.at("O_F_" + L + "_x_m")[i] + r.at("R_S_" + L + "_x_m")[i] - r.at("R_F_" + L + "_x_m")[i];
      const double y = r.at("O_F_" + L + "_y_m")[i] + r.at("R_S_" + L + "_y_m")[i] - r.at("R_F_" + L + "_y_m")[i];
      EXPECT_NEAR(x, h["x_m"].get<double>(), 1e-3);
      EXPECT_NEAR(y, h["y_m"].get<double>(), 1e-3);
      ++checked;
    }
    with_support += checked > 0;
  }
  // Only a contact at the very start or end may lack a sample where its leg supports.
  EXPECT_GE(with_support, static_cast<int>(data["footholds"].size()) - 2);
  // The top view draws one sole rectangle (5 corners and a gap) per foothold.
  const json& top = Figure(data, "top");
  std::size_t points = 0;
  for (const json& d : top["datasets"])
    if (d.contains("points")) points += d["points"].size();
  EXPECT_EQ(points, 6 * data["footholds"].size());
  EXPECT_DOUBLE_EQ(data["robot"]["foot"][0]["length_m"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(data["robot"]["foot"][0]["width_m"].get<double>(), 0.06);
}

TEST_F(ReportPage, TrajectoryForReplayUsesTheUrdfJointNames) {
  const std::vector<std::string> header = CsvHeader(Dir() / "robot_trajectory.csv");
  const std::vector<std::string> expected = {
      "t_s",       "L_hip_yaw", "L_hip_roll", "L_hip_pitch", "L_knee",        "L_ankle_pitch", "L_ankle_roll",
      "R_hip_yaw", "R_hip_roll", "R_hip_pitch", "R_knee",    "R_ankle_pitch", "R_ankle_roll",  "base_x_m",
      "base_y_m",  "base_z_m"};
  ASSERT_EQ(header, expected);
  const std::string urdf = ReadText(Dir() / "trojnacki2011.urdf");
  for (std::size_t i = 1; i <= 12; ++i)
    EXPECT_NE(urdf.find("<joint name=\"" + header[i] + "\""), std::string::npos) << header[i];
  const Csv traj = ReadCsv(Dir() / "robot_trajectory.csv");
  const Csv run = ReadCsv(Dir() / "analysis.csv");
  ASSERT_EQ(traj.at("t_s"), run.at("t_s"));
  EXPECT_EQ(traj.at("L_knee"), run.at("thL4_rad"));
  EXPECT_EQ(traj.at("R_hip_roll"), run.at("thR2_rad"));
  EXPECT_EQ(traj.at("R_ankle_roll"), run.at("thR6_rad"));
  EXPECT_EQ(traj.at("base_x_m"), run.at("O_R_x_m"));
}

TEST_F(ReportPage, FromARunsFolderWithASolverHistory) {
  // A run's folder as optimize leaves it: analysis files and a solver.json
  // with a per-iteration history; without the unbalanced case, which the
  // report then computes from inputs.json's robot and gait.
  const fs::path from = TempDir("bipedgen-report-from");
  const RemoveOnExit clean_from{from};
  for (const char* f : {"analysis.csv", "analysis.json", "inputs.json"}) fs::copy_file(Dir() / f, from / f);
  const json solver = {{"status", "solved"},
                       {"solver", "ipopt"},
                       {"amplitude_rad", {0.2}},
                       {"phase_rad", 1.5708},
                       {"history", {{{"iteration", 0}, {"margin_m", -0.01}, {"amplitude_rad", {0.1}}},
                                    {{"iteration", 1}, {"margin_m", 0.004}, {"amplitude_rad", {0.18}}},
                                    {{"iteration", 2}, {"margin_m", 0.0145}, {"amplitude_rad", {0.2}}}}}};
  std::ofstream(from / "solver.json") << solver.dump(2);
  const fs::path out = TempDir("bipedgen-report-out");
  const RemoveOnExit clean_out{out};
  const CommandResult r = Bipedgen("report -q --from " + Quote(from.string()) + " --out " + Quote(out.string()));
  ASSERT_EQ(r.code, 0) << r.output;
  const json data = PageData(ReadText(out / "report.html"));
  EXPECT_TRUE(data["meta"]["has_history"].get<bool>());
  EXPECT_NO_THROW(Figure(data, "opt_margin"));
  EXPECT_NO_THROW(Figure(data, "opt_sway"));
  EXPECT_EQ(Figure(data, "opt_margin")["datasets"][0]["points"][2][1].get<double>(), 0.0145);
  EXPECT_FALSE(data["solver_rows"].is_null());
  // The run's numbers, and the same unbalanced case as computed with the run.
  const Csv run = ReadCsv(Dir() / "analysis.csv");
  EXPECT_EQ(data["tables"]["run"]["columns"]["margin_m"].get<std::vector<double>>(), run.at("margin_m"));
  const Csv u = ReadCsv(Dir() / "analysis_unbalanced.csv");
  EXPECT_EQ(data["tables"]["unbalanced"]["columns"]["R_F_R_x_m"].get<std::vector<double>>(), u.at("R_F_R_x_m"));
  EXPECT_TRUE(fs::is_regular_file(out / "robot_trajectory.csv"));
}

TEST_F(ReportPage, MissingChartJsIsABadInputNamingThePackage) {
  const fs::path empty = TempDir("bipedgen-report-nojs");
  const fs::path out = TempDir("bipedgen-report-nojs-out");
  const RemoveOnExit clean_empty{empty}, clean_out{out};
  const CommandResult r = Bipedgen("report -q --js-dir " + Quote(empty.string()) + " --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("libjs-chart.js"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "report.html"));
}

TEST_F(ReportPage, FromAFolderWithoutARunIsABadInput) {
  const fs::path empty = TempDir("bipedgen-report-empty");
  const RemoveOnExit cleanup{empty};
  const CommandResult r = Bipedgen("report -q --from " + Quote(empty.string()) + " --out " + Quote((empty / "out").string()));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("analysis.csv"), std::string::npos) << r.output;
}

TEST(ReportEscaping, ScriptTextCannotCloseItsElement) {
  EXPECT_EQ(report::EscapeScript("a</script>b<!--c</SCRIPT"), "a<\\/script>b<\\!--c<\\/SCRIPT");
  EXPECT_EQ(report::EscapeJsonForScript(R"({"a":"</script>"})"), R"({"a":"\u003c/script>"})");
  EXPECT_EQ(json::parse(report::EscapeJsonForScript(R"({"a":"</script>"})"))["a"], "</script>");
}

TEST(ReportColumnTable, RejectsMalformedCsvWithItsLine) {
  EXPECT_THROW(report::ParseColumnTable("a,b\n1,2\n3\n", "x.csv"), InputError);
  EXPECT_THROW(report::ParseColumnTable("a,a\n1,2\n", "x.csv"), InputError);
  EXPECT_THROW(report::ParseColumnTable("a,b\n1,nan\n", "x.csv"), InputError);
  EXPECT_THROW(report::ParseColumnTable("a,b\n", "x.csv"), InputError);
  try {
    report::ParseColumnTable("a,b\n1,2\n3,x\n", "x.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.csv:3"), std::string::npos) << e.what();
  }
  const report::ColumnTable t = report::ParseColumnTable("t_s,v\n0,1.5\n0.1,-2e-3\n", "x.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.At("v")[1], -2e-3);
}

}  // namespace
}  // namespace bipedgen::report_test
