// bipedgen report with bipedgen simulate's files in the run's folder: the
// physics group's figures plot sim.csv's numbers (masked CoP rows left out),
// the verdict card states sim.json's verdict; a folder without them gives the
// page data it always did; broken ones are bad inputs naming the file, and a
// simulation of another run is left out with a note.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include <bipedgen/app/report/column_table.h>
#include <bipedgen/app/report/report_data.h>
#include <bipedgen/model/input_error.h>
#include "tests/report/report_test_util.h"
#include "tests/report/sim_fixture.h"

namespace bipedgen::report_test {
namespace {

using nlohmann::json;
namespace report = bipedgen::app::report;

const std::set<std::string> kPhysicsFigures = {"sim_zmp_x", "sim_zmp_y", "sim_top",
                                               "sim_tilt",  "sim_torque_L", "sim_torque_R"};

std::string Fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

class ReportPhysics : public ::testing::Test {
 protected:
  // One run (as report leaves it: analysis files, inputs.json and the
  // unbalanced case, so --from computes nothing), and its page with the
  // hand-made simulation.
  static void SetUpTestSuite() {
    base_ = new fs::path(TempDir("bipedgen-physics-run"));
    const CommandResult run = Bipedgen("report -q --amplitude 0.2 --phase 1.5708 --out " + Quote(base_->string()));
    ASSERT_EQ(run.code, 0) << run.output;
    with_sim_ = new fs::path(RunFolder("bipedgen-physics-sim"));
    fixture_ = new SimFixture(MakeSimFixture(*base_));
    fixture_->Write(*with_sim_);
    const CommandResult r = Report(*with_sim_, *with_sim_ / "out");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*base_, ec);
    fs::remove_all(*with_sim_, ec);
    delete base_;
    delete with_sim_;
    delete fixture_;
  }
  void SetUp() override { ASSERT_TRUE(fs::is_regular_file(*with_sim_ / "out" / "report.html")); }

  // A fresh folder with the run's files and nothing else.
  static fs::path RunFolder(const std::string& stem) {
    const fs::path d = TempDir(stem);
    for (const char* f : {"analysis.csv", "analysis.json", "inputs.json", "analysis_unbalanced.csv"})
      fs::copy_file(*base_ / f, d / f);
    return d;
  }
  static CommandResult Report(const fs::path& from, const fs::path& out, bool quiet = true) {
    return Bipedgen(std::string("report ") + (quiet ? "-q " : "") + "--from " + Quote(from.string()) + " --out " +
                    Quote(out.string()));
  }
  static json SimPage() { return PageData(ReadText(*with_sim_ / "out" / "report.html")); }

  static fs::path* base_;
  static fs::path* with_sim_;
  static SimFixture* fixture_;
};
fs::path* ReportPhysics::base_ = nullptr;
fs::path* ReportPhysics::with_sim_ = nullptr;
SimFixture* ReportPhysics::fixture_ = nullptr;

std::vector<const json*> PhysicsFigures(const json& data) {
  std::vector<const json*> f;
  for (const json& fig : data["figures"])
    if (fig["group"] == report::kSimGroup) f.push_back(&fig);
  return f;
}

using Point = std::optional<std::pair<double, double>>;

// The points a column dataset plots, as js/figures.js's dataset() makes them from
// the embedded tables: row i at (sx * x[i], oy + sy * y[i]), none where the
// mask column is 0.
std::vector<Point> Plotted(const json& data, const json& d) {
  const json& table = data["tables"][d["table"].get<std::string>()]["columns"];
  const std::vector<double> x = table[d["x"].get<std::string>()].get<std::vector<double>>();
  const std::vector<double> y = table[d["y"].get<std::string>()].get<std::vector<double>>();
  std::vector<double> mask;
  if (d.contains("mask")) mask = table[d["mask"].get<std::string>()].get<std::vector<double>>();
  std::vector<Point> p;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!mask.empty() && mask[i] == 0) p.emplace_back();
    else p.emplace_back(std::pair{d["sx"].get<double>() * x[i], d["oy"].get<double>() + d["sy"].get<double>() * y[i]});
  }
  return p;
}

TEST_F(ReportPhysics, EmbedsSimCsvExactly) {
  const json data = SimPage();
  const Csv csv = ReadCsv(*with_sim_ / "sim.csv");
  ASSERT_EQ(csv, fixture_->columns) << "the fixture's text does not round-trip";
  const json& cols = data["tables"]["sim"]["columns"];
  ASSERT_EQ(cols.size(), csv.size());
  for (const auto& [name, values] : csv) {
    ASSERT_TRUE(cols.contains(name)) << name;
    EXPECT_EQ(cols[name].get<std::vector<double>>(), values) << name;
  }
}

TEST_F(ReportPhysics, FiguresPlotTheSimCsvNumbersWithoutTheMaskedCop) {
  const json data = SimPage();
  const Csv& csv = fixture_->columns;
  const std::size_t rows = fixture_->rows();
  // What each physics figure plots from sim.csv: x and y column, scales, mask.
  struct Expected {
    std::string figure, x, y;
    double sx, sy;
    std::string mask;
  };
  std::vector<Expected> expected;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (const char* a : {"x", "y"}) {
    const std::string figure = std::string("sim_zmp_") + a;
    expected.push_back({figure, "t_s", std::string("zmp_plan_") + a + "_m", 1, 1000, ""});
    expected.push_back({figure, "t_s", std::string("cop_") + a + "_m", 1, 1000, "cop_valid"});
  }
  expected.push_back({"sim_top", "zmp_plan_x_m", "zmp_plan_y_m", 1, 1, ""});
  expected.push_back({"sim_top", "cop_x_m", "cop_y_m", 1, 1, "cop_valid"});
  for (const char* leg : {"L", "R"}) {
    expected.push_back({"sim_top", std::string("sole_") + leg + "_x_m", std::string("sole_") + leg + "_y_m", 1, 1, ""});
    for (const char* a : {"x", "y"})
      expected.push_back({"sim_tilt", "t_s", std::string("foot_tilt_") + leg + "_" + a + "_rad", 1, kDeg, ""});
  }
  expected.push_back({"sim_tilt", "t_s", "trunk_tilt_rad", 1, kDeg, ""});
  for (std::size_t k = 0; k < 12; ++k) {
    const std::string& joint = DefaultJointNames()[k];
    // Share of the effort limit in %; R_ankle_roll has none: N m, on the right axis.
    expected.push_back({k < 6 ? "sim_torque_L" : "sim_torque_R", "t_s", joint + "_torque_Nm", 1,
                        joint == "R_ankle_roll" ? 1.0 : 100.0 / 1.5, ""});
  }

  std::set<std::string> ids;
  std::size_t matched = 0, masked_rows = 0;
  for (const json* f : PhysicsFigures(data)) {
    const std::string id = (*f)["id"];
    ids.insert(id);
    EXPECT_NE((*f)["x_label"].get<std::string>().find('['), std::string::npos) << id;
    EXPECT_NE((*f)["y_label"].get<std::string>().find('['), std::string::npos) << id;
    for (const json& d : (*f)["datasets"]) {
      if (d.contains("points")) continue;  // footholds, effort-limit lines: below
      EXPECT_EQ(d["table"], "sim") << id << " " << d["label"];
      const auto e = std::find_if(expected.begin(), expected.end(), [&](const Expected& e) {
        return e.figure == id && e.x == d["x"] && e.y == d["y"];
      });
      ASSERT_NE(e, expected.end()) << "unexpected dataset " << id << " " << d.dump();
      ++matched;
      EXPECT_EQ(d.value("mask", ""), e->mask) << id << " " << e->y;
      EXPECT_EQ(d["oy"].get<double>(), 0.0);
      const std::vector<Point> points = Plotted(data, d);
      ASSERT_EQ(points.size(), rows) << id << " " << e->y;
      for (std::size_t i = 0; i < rows; ++i) {
        if (!e->mask.empty() && csv.at(e->mask)[i] == 0) {
          EXPECT_FALSE(points[i].has_value()) << id << " " << e->y << " row " << i << " has no loaded sole";
          ++masked_rows;
          continue;
        }
        ASSERT_TRUE(points[i].has_value()) << id << " " << e->y << " row " << i;
        EXPECT_DOUBLE_EQ(points[i]->first, e->sx * csv.at(e->x)[i]) << id << " " << e->x << " row " << i;
        EXPECT_DOUBLE_EQ(points[i]->second, e->sy * csv.at(e->y)[i]) << id << " " << e->y << " row " << i;
      }
    }
  }
  EXPECT_EQ(ids, kPhysicsFigures);
  EXPECT_EQ(matched, expected.size()) << "a dataset the physics figures should have is missing";
  std::size_t masked_in_csv = 0;
  for (std::size_t i = 0; i < rows; ++i) masked_in_csv += SimFixture::Masked(i);
  ASSERT_GT(masked_in_csv, 2u);
  EXPECT_EQ(masked_rows, 3 * masked_in_csv) << "the CoP of sim_zmp_x, sim_zmp_y and sim_top";

  for (const json* f : PhysicsFigures(data)) {
    const std::string id = (*f)["id"];
    // The time plots mark the fall and end their axis a little after it.
    if ((*f)["kind"] == "time") {
      EXPECT_EQ((*f)["fall_s"].get<double>(), fixture_->summary["fall"]["time_s"].get<double>()) << id;
      EXPECT_GT((*f)["x_max"].get<double>(), (*f)["fall_s"].get<double>()) << id;
    }
    // The torque plots' limit lines at +-100 % of the effort.
    if (id.rfind("sim_torque_", 0) == 0) {
      std::size_t lines = 0;
      for (const json& d : (*f)["datasets"])
        if (d.contains("points"))
          for (const json& p : d["points"])
            if (!p.is_null()) {
              EXPECT_EQ(std::abs(p[1].get<double>()), 100.0) << id;
              ++lines;
            }
      EXPECT_EQ(lines, 4u) << id;
    }
  }
  // The top view outlines only the footholds the simulation reached.
  const json* top = nullptr;
  for (const json* f : PhysicsFigures(data))
    if ((*f)["id"] == "sim_top") top = f;
  ASSERT_NE(top, nullptr);
  std::size_t reached = 0, outline_points = 0;
  for (const json& h : data["footholds"]) reached += h["t_begin_s"].get<double>() <= csv.at("t_s").back();
  for (const json& d : (*top)["datasets"])
    if (d.contains("points")) outline_points += d["points"].size();
  EXPECT_GT(reached, 0u);
  EXPECT_LT(reached, data["footholds"].size());
  EXPECT_EQ(outline_points, 6 * reached);
}

TEST_F(ReportPhysics, VerdictCardStatesTheFallItsCauseAndTheEvidence) {
  const json data = SimPage();
  ASSERT_TRUE(data.contains("sim"));
  const json& card = data["sim"];
  const json& s = fixture_->summary;
  EXPECT_EQ(card["group"], report::kSimGroup);
  EXPECT_EQ(card["verdict"], "falls");
  const std::string headline = card["headline"];
  EXPECT_EQ(headline, "Falls backward at t = " + Fixed(s["fall"]["time_s"].get<double>(), 3) + " s of " +
                          Fixed(s["plan"]["duration_s"].get<double>(), 2) + " s, over the left heel");
  std::map<std::string, std::string> rows;
  for (const json& r : card["rows"]) rows[r[0].get<std::string>()] = r[1].get<std::string>();
  EXPECT_EQ(rows["first cause"], "tipping of the left foot at t = 0.068 s: tilted 2.0 deg, over the left heel");
  EXPECT_EQ(rows["CoP − planned ZMP, single support"], "RMS x 25.5 mm, y 15.1 mm; max x 59.7 mm, y 22.7 mm (13 samples)");
  EXPECT_EQ(rows["CoP − planned ZMP, double support"], "RMS x 49.6 mm, y 34.7 mm; max x 98.4 mm, y 47.7 mm (9 samples)");
  EXPECT_EQ(rows["saturated joints (torque at the effort limit)"], "L_knee (25.0 % of the steps)");
  EXPECT_EQ(rows["largest torque"], "L_knee: 1.5 N m, 100 % of its 1.5 N m effort limit");
  EXPECT_EQ(rows["trunk drift from the plan"], "xy max 145.8 mm, at the end 140.2 mm; z max 17.4 mm");
  EXPECT_EQ(rows["largest tilt of a loaded sole"], "29.13°");
  EXPECT_EQ(rows["events (tipping, slipping, early strike)"], "2: 1 slipping, 1 tipping");
  EXPECT_EQ(rows["simulated"].rfind("30 of ", 0), 0u) << rows["simulated"];
}

TEST_F(ReportPhysics, AWalkThatStandsHasNoFallMarks) {
  // In process: the library's page data for the run with a simulation that stands.
  report::ReportInputs in;
  in.run = report::ReadColumnTable((*base_ / "analysis.csv").string());
  in.summary = nlohmann::ordered_json::parse(ReadText(*base_ / "analysis.json"));
  for (std::size_t k = 0; k < 12; ++k) in.robot.joint_names[k] = DefaultJointNames()[k];
  in.robot.foot = {report::FootSize{0.1, 0.06}, report::FootSize{0.1, 0.06}};
  SimFixture f = *fixture_;
  f.summary["verdict"] = "stands";
  f.summary["fall"] = nullptr;
  in.sim = report::SimulationRun{report::ParseColumnTable(f.CsvText(), "sim.csv"), f.summary, "sim.json"};
  ASSERT_NO_THROW(report::CheckSimulation(*in.sim, in.robot));
  EXPECT_EQ(report::SimulationMismatch(*in.sim, in.run, in.summary), "");
  const nlohmann::ordered_json data = report::PageData(in);
  EXPECT_EQ(data["sim"]["verdict"], "stands");
  EXPECT_EQ(data["sim"]["headline"].get<std::string>().rfind("Stands", 0), 0u) << data["sim"]["headline"];
  std::size_t physics = 0;
  for (const auto& fig : data["figures"]) {
    if (fig["group"] != report::kSimGroup) continue;
    ++physics;
    EXPECT_FALSE(fig.contains("fall_s")) << fig["id"];
    EXPECT_FALSE(fig.contains("x_max")) << fig["id"];
  }
  EXPECT_EQ(physics, kPhysicsFigures.size());
}

TEST_F(ReportPhysics, WithoutSimFilesThePageDataAreAsBefore) {
  const fs::path plain = RunFolder("bipedgen-physics-plain");
  const RemoveOnExit clean{plain};
  const CommandResult r = Report(plain, plain / "out");
  ASSERT_EQ(r.code, 0) << r.output;
  json without = PageData(ReadText(plain / "out" / "report.html"));
  json with = SimPage();
  // Nothing of the simulation, not even the spec keys it adds.
  EXPECT_FALSE(without.contains("sim"));
  EXPECT_FALSE(without["tables"].contains("sim"));
  EXPECT_TRUE(PhysicsFigures(without).empty());
  for (const json& f : without["figures"]) {
    for (const char* k : {"fall_s", "x_max"}) EXPECT_FALSE(f.contains(k)) << f["id"] << " " << k;
    for (const json& d : f["datasets"]) EXPECT_FALSE(d.contains("mask")) << f["id"];
  }
  EXPECT_NE(with["meta"]["origin"].get<std::string>().find("sim.csv, sim.json"), std::string::npos);
  // The page with the simulation is that page plus its physics, and only that.
  with.erase("sim");
  with["tables"].erase("sim");
  json figures = json::array();
  for (const json& f : with["figures"])
    if (f["group"] != report::kSimGroup) figures.push_back(f);
  with["figures"] = figures;
  for (json* d : {&with, &without}) (*d)["meta"].erase("origin");
  // The folders' names are in the sources and notes.
  with = json::parse(ReplaceAll(with.dump(), with_sim_->string(), plain.string()));
  EXPECT_EQ(with, without);
  // The default page (no --from) has no physics either.
  EXPECT_TRUE(PhysicsFigures(PageData(ReadText(*base_ / "report.html"))).empty());
}

TEST_F(ReportPhysics, BrokenSimFilesAreBadInputsNamingTheFile) {
  struct Case {
    std::string name;
    std::function<void(const fs::path&)> write;
    std::vector<std::string> said;  // in the message
  };
  const SimFixture& good = *fixture_;
  const auto with_csv = [&](const std::function<void(SimFixture&)>& edit) {
    return [&good, edit](const fs::path& dir) {
      SimFixture f = good;
      edit(f);
      f.Write(dir);
    };
  };
  const std::vector<Case> cases = {
      {"a missing column", with_csv([](SimFixture& f) {
         f.names.erase(std::find(f.names.begin(), f.names.end(), "cop_valid"));
       }),
       {"sim.csv", "cop_valid", "columns are missing"}},
      {"a torque column of another robot", with_csv([](SimFixture& f) {
         *std::find(f.names.begin(), f.names.end(), "L_knee_torque_Nm") = "knee_L_torque_Nm";
         f.columns["knee_L_torque_Nm"] = f.columns["L_knee_torque_Nm"];
       }),
       {"sim.csv", "L_knee_torque_Nm"}},
      {"a cop_valid flag that is not 0 or 1", with_csv([](SimFixture& f) { f.columns["cop_valid"][3] = 0.5; }),
       {"sim.csv", "cop_valid", "row 4"}},
      {"a row cut short",
       [&good](const fs::path& dir) {
         good.Write(dir);
         std::string text = good.CsvText();
         text.erase(text.rfind(','));
         std::ofstream(dir / "sim.csv") << text << "\n";
       },
       {"sim.csv", "wrong number of fields"}},
      {"sim.json without a key the card shows", with_csv([](SimFixture& f) { f.summary.erase("drift_m"); }),
       {"sim.json", "drift_m"}},
      {"sim.json's row count not sim.csv's",
       with_csv([](SimFixture& f) { f.summary["plan"]["simulated_samples"] = 31; }),
       {"sim.json", "plan.simulated_samples"}},
      {"sim.json that is not JSON",
       [&good](const fs::path& dir) {
         good.Write(dir);
         std::ofstream(dir / "sim.json") << "{\"verdict\": ";
       },
       {"sim.json", "not valid JSON"}},
      {"sim.csv without sim.json",
       [&good](const fs::path& dir) {
         good.Write(dir);
         fs::remove(dir / "sim.json");
       },
       {"sim.json", "cannot read the file"}},
      {"sim.json without sim.csv",
       [&good](const fs::path& dir) {
         good.Write(dir);
         fs::remove(dir / "sim.csv");
       },
       {"sim.csv", "cannot read the file"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = RunFolder("bipedgen-physics-broken");
    const RemoveOnExit clean{dir};
    c.write(dir);
    const CommandResult r = Report(dir, dir / "out");
    EXPECT_EQ(r.code, 2) << r.output;
    for (const std::string& s : c.said) EXPECT_NE(r.output.find(s), std::string::npos) << s << " in: " << r.output;
    EXPECT_FALSE(fs::exists(dir / "out" / "report.html"));
  }
}

TEST_F(ReportPhysics, ASimulationOfAnotherRunIsLeftOutWithANote) {
  const fs::path dir = RunFolder("bipedgen-physics-stale");
  const RemoveOnExit clean{dir};
  SimFixture f = *fixture_;
  f.columns["zmp_plan_y_m"][7] += 1e-3;  // another sway's ZMP
  f.Write(dir);
  const CommandResult r = Report(dir, dir / "out", false);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("bipedgen: warning: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("row 8: zmp_plan_y_m"), std::string::npos) << r.output;
  const json data = PageData(ReadText(dir / "out" / "report.html"));
  EXPECT_TRUE(PhysicsFigures(data).empty());
  EXPECT_FALSE(data.contains("sim"));
  EXPECT_FALSE(data["tables"].contains("sim"));
  bool noted = false;
  for (const json& n : data["notes"]) noted |= n.get<std::string>().find("sim.csv is not of this run") != std::string::npos;
  EXPECT_TRUE(noted) << data["notes"].dump(1);
}

TEST(ReportSimulationCheck, RejectsWhatSimulateDoesNotWrite) {
  const fs::path run = TempDir("bipedgen-physics-check");
  const RemoveOnExit clean{run};
  // A run of 40 samples is all the fixture needs: times and the planned ZMP.
  {
    std::ofstream csv(run / "analysis.csv");
    csv << "t_s,O_ZMP5_x_m,O_ZMP5_y_m\n";
    for (int i = 0; i < 40; ++i) csv << 0.03 * i << "," << 0.001 * i << "," << -0.002 * i << "\n";
    std::ofstream(run / "analysis.json") << R"({"sway": {"zmp_form": "eq5_point_masses"}})";
  }
  const SimFixture good = MakeSimFixture(run);
  report::RobotInfo robot;
  for (std::size_t k = 0; k < 12; ++k) robot.joint_names[k] = DefaultJointNames()[k];
  const auto check = [&](const nlohmann::ordered_json& summary) {
    report::CheckSimulation({report::ParseColumnTable(good.CsvText(), "dir/sim.csv"), summary, "dir/sim.json"}, robot);
  };
  ASSERT_NO_THROW(check(good.summary));
  struct Case {
    std::string name;
    std::function<void(nlohmann::ordered_json&)> edit;
    std::string where;
  };
  const std::vector<Case> cases = {
      {"another verdict", [](auto& s) { s["verdict"] = "wobbles"; }, "dir/sim.json: key verdict"},
      {"stands with a fall", [](auto& s) { s["verdict"] = "stands"; }, "dir/sim.json: key fall"},
      {"falls without one", [](auto& s) { s["fall"] = nullptr; }, "dir/sim.json: key fall"},
      {"a fall time that is text", [](auto& s) { s["fall"]["time_s"] = "0.7"; }, "dir/sim.json: key fall.time_s"},
      {"a cause without its kind", [](auto& s) { s["fall"]["first_cause"].erase("kind"); },
       "dir/sim.json: key fall.first_cause.kind"},
      {"eleven joints", [](auto& s) { s["joints"].erase(11); }, "dir/sim.json: key joints"},
      {"another robot's joint", [](auto& s) { s["joints"][3]["name"] = "knee"; }, "dir/sim.json: key joints[3].name"},
      {"a zero effort limit", [](auto& s) { s["joints"][2]["effort_Nm"] = 0.0; }, "dir/sim.json: key joints[2].effort_Nm"},
      {"CoP statistics without their RMS", [](auto& s) { s["cop_minus_zmp_m"]["double_support"]["y"].erase("rms"); },
       "dir/sim.json: key cop_minus_zmp_m.double_support.y.rms"},
      {"a saturated joint that is a number", [](auto& s) { s["saturated_joints"] = {3}; },
       "dir/sim.json: key saturated_joints[0]"},
      {"not an object", [](auto& s) { s = nlohmann::ordered_json::array(); }, "dir/sim.json"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    nlohmann::ordered_json s = good.summary;
    c.edit(s);
    try {
      check(s);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.where + ":"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not the output of bipedgen simulate"), std::string::npos) << e.what();
    }
  }
}

TEST(ReportPhysicsOfARealSimulation, ReportsWhatSimulateWrote) {
  // bipedgen simulate's own files (the optimized default walk falls: exit 6).
  const fs::path dir = TempDir("bipedgen-physics-real");
  const RemoveOnExit clean{dir};
  const CommandResult optimize = Bipedgen("optimize -q --out " + Quote(dir.string()));
  ASSERT_EQ(optimize.code, 0) << optimize.output;
  const CommandResult simulate = Bipedgen("simulate -q --from " + Quote(dir.string()));
  ASSERT_TRUE(simulate.code == 0 || simulate.code == 6) << simulate.output;
  const CommandResult r = Bipedgen("report -q --from " + Quote(dir.string()) + " --out " + Quote((dir / "out").string()));
  ASSERT_EQ(r.code, 0) << r.output;
  const json data = PageData(ReadText(dir / "out" / "report.html"));
  std::set<std::string> ids;
  for (const json* f : PhysicsFigures(data)) ids.insert((*f)["id"].get<std::string>());
  EXPECT_EQ(ids, kPhysicsFigures);
  const Csv sim = ReadCsv(dir / "sim.csv");
  for (const auto& [name, values] : sim)
    EXPECT_EQ(data["tables"]["sim"]["columns"][name].get<std::vector<double>>(), values) << name;
  const json summary = json::parse(ReadText(dir / "sim.json"));
  EXPECT_EQ(data["sim"]["verdict"], summary["verdict"]);
  if (summary["verdict"] == "falls") {
    EXPECT_NE(data["sim"]["headline"].get<std::string>().find(summary["fall"]["direction"].get<std::string>()),
              std::string::npos);
  }
}

}  // namespace
}  // namespace bipedgen::report_test
