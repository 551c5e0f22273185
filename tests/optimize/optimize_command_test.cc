// bipedgen optimize end to end: the files it writes, both solvers' agreement
// through them, and exit 3 with nothing written when no sway works.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "tests/support/temp_dir.h"
#include "tests/support/command.h"

namespace bipedgen::optimize {
namespace {

namespace fs = std::filesystem;

using test_support::ReadText;

class OptimizeCommand : public test_support::TempDirTest {
 protected:
  OptimizeCommand() : TempDirTest("bipedgen_optimize") {}

  // Runs bipedgen optimize with args; returns its exit code, its output in err_.
  int Run(const std::string& args, const fs::path& out) {
    const test_support::CommandResult r =
        test_support::Bipedgen("optimize -q --out " + test_support::Quote(out.string()) + " " + args);
    err_ = r.output;
    return r.code;
  }

  std::string err_;
};

TEST_F(OptimizeCommand, WritesTheTrajectoriesMarginsAndReports) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run("", out), 0) << err_;
  for (const char* f : {"trajectory.csv", "trajectory.json", "margins.csv", "solver.json", "analysis.csv",
                        "analysis.json", "inputs.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;

  std::istringstream csv(ReadText(out / "trajectory.csv"));
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 24) << header;  // t, 12 angles, 12 speeds
  EXPECT_EQ(header.rfind("t_s,L_hip_yaw_rad,L_hip_roll_rad", 0), 0u) << header;
  int rows = 0;
  while (std::getline(csv, row)) ++rows;

  const auto traj = nlohmann::json::parse(ReadText(out / "trajectory.json"));
  ASSERT_EQ(traj["joints"].size(), 12u);
  EXPECT_EQ(traj["joints"][1]["name"], "L_hip_roll");
  EXPECT_EQ(traj["joints"][1]["position_unit"], "rad");
  EXPECT_EQ(static_cast<int>(traj["time"].size()), rows);
  // th6 = -th2 on both legs (eq. 3).
  for (std::size_t i = 0; i < traj["time"].size(); ++i)
    EXPECT_DOUBLE_EQ(traj["joints"][5]["position"][i].get<double>(), -traj["joints"][1]["position"][i].get<double>());

  const auto solver = nlohmann::json::parse(ReadText(out / "solver.json"));
  EXPECT_EQ(solver["status"], "solved");
  EXPECT_EQ(solver["solver"], "ipopt");
  EXPECT_GT(solver["margin_m"].get<double>(), 0.0);
  EXPECT_TRUE(solver.contains("paper_phase"));
  EXPECT_LT(solver["paper_phase"]["margin_m"].get<double>(), 0.0);
  EXPECT_TRUE(solver.contains("from_paper_phase_start"));
  EXPECT_LT(solver["analysis_margins"]["sagittal"]["min_m"].get<double>(), 0.0);
  EXPECT_NEAR(solver["analysis_margins"]["lateral"]["min_m"].get<double>(), solver["margin_m"].get<double>(), 1e-12);

  std::istringstream margins(ReadText(out / "margins.csv"));
  std::getline(margins, header);
  EXPECT_EQ(header, "t_s,margin_lateral_m,margin_sagittal_m,margin_2d_m,support_leg_0L_1R,double_support");
}

TEST_F(OptimizeCommand, BothSolversAgreeThroughTheirReports) {
  ASSERT_EQ(Run("", dir_ / "ipopt"), 0) << err_;
  ASSERT_EQ(Run("--solver nlopt", dir_ / "nlopt"), 0) << err_;
  const auto a = nlohmann::json::parse(ReadText(dir_ / "ipopt" / "solver.json"));
  const auto b = nlohmann::json::parse(ReadText(dir_ / "nlopt" / "solver.json"));
  EXPECT_EQ(b["solver"], "nlopt");
  EXPECT_NEAR(a["amplitude_rad"][0].get<double>(), b["amplitude_rad"][0].get<double>(), 1e-6);
  EXPECT_NEAR(a["phase_rad"].get<double>(), b["phase_rad"].get<double>(), 1e-6);
  EXPECT_NEAR(a["margin_m"].get<double>(), b["margin_m"].get<double>(), 1e-6);
}

// The phase is periodic: from the starts a local solver got stuck at (exit 3,
// "infeasible"), the multi-start reaches the default start's optimum, and
// solver.json says which start won.
TEST_F(OptimizeCommand, EveryPhaseStartReachesTheDefaultOptimum) {
  ASSERT_EQ(Run("", dir_ / "default"), 0) << err_;
  const auto ref = nlohmann::json::parse(ReadText(dir_ / "default" / "solver.json"));
  EXPECT_EQ(ref["multi_start"]["best_start"], 0);
  for (const char* args : {"--phase-start 0", "--solver nlopt --phase-start -3"}) {
    SCOPED_TRACE(args);
    ASSERT_EQ(Run(args, dir_ / "out"), 0) << err_;
    const auto s = nlohmann::json::parse(ReadText(dir_ / "out" / "solver.json"));
    EXPECT_EQ(s["status"], "solved");
    EXPECT_NEAR(s["margin_m"].get<double>(), ref["margin_m"].get<double>(), 1e-6);
    EXPECT_NEAR(std::remainder(s["phase_rad"].get<double>() - ref["phase_rad"].get<double>(), 2 * M_PI), 0.0, 1e-6);
    const auto& m = s["multi_start"];
    EXPECT_EQ(m["starts_tried"], m["starts"].size());
    EXPECT_GE(m["starts_tried"].get<int>(), 2);
    EXPECT_GT(m["best_start"].get<int>(), 0);
    EXPECT_EQ(m["starts"][0]["status"], "infeasible");
    EXPECT_EQ(m["starts"][m["best_start"].get<int>()]["margin_m"], s["margin_m"]);
  }
}

TEST_F(OptimizeCommand, InfeasibleExitsThreeAndWritesNothing) {
  const fs::path out = dir_ / "out";
  EXPECT_EQ(Run("--solver nlopt --objective min-amplitude --margin 0.1", out), 3);
  EXPECT_NE(err_.find("infeasible"), std::string::npos) << err_;
  EXPECT_NE(err_.find("worst samples"), std::string::npos) << err_;
  EXPECT_NE(err_.find("t = "), std::string::npos) << err_;
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out));
}

TEST_F(OptimizeCommand, AnInfeasibleRunLeavesEarlierResultsUntouched) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run("--solver nlopt", out), 0) << err_;
  const std::string before = ReadText(out / "trajectory.csv");
  EXPECT_EQ(Run("--solver nlopt --objective min-amplitude --margin 0.1", out), 3);
  EXPECT_EQ(ReadText(out / "trajectory.csv"), before);
}

TEST_F(OptimizeCommand, RefusesOptionsThatDoNotApply) {
  EXPECT_EQ(Run("--hessian exact", dir_ / "a"), 2);
  EXPECT_NE(err_.find("no exact Hessian"), std::string::npos) << err_;
  EXPECT_EQ(Run("--algorithm mma", dir_ / "b"), 2);
  EXPECT_EQ(Run("--solver nlopt --hessian finite-difference", dir_ / "c"), 2);
  EXPECT_EQ(Run("--phase-start 4", dir_ / "d"), 2);
  EXPECT_EQ(Run("--polygon round", dir_ / "e"), 2);
}

// --balance lateral is the paper's problem as it was: the same files, byte
// for byte, as a run without the option (solver.json differs in its timings only).
TEST_F(OptimizeCommand, BalanceLateralIsTheDefaultByteForByte) {
  ASSERT_EQ(Run("", dir_ / "a"), 0) << err_;
  ASSERT_EQ(Run("--balance lateral", dir_ / "b"), 0) << err_;
  for (const char* f : {"trajectory.csv", "trajectory.json", "margins.csv", "analysis.csv", "analysis.json"})
    EXPECT_EQ(ReadText(dir_ / "a" / f), ReadText(dir_ / "b" / f)) << f;
  const auto a = nlohmann::json::parse(ReadText(dir_ / "a" / "solver.json"));
  const auto b = nlohmann::json::parse(ReadText(dir_ / "b" / "solver.json"));
  for (const char* k : {"amplitude_rad", "phase_rad", "margin_m", "iterations", "worst_samples", "problem"})
    EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_EQ(a["problem"]["balance"], "lateral");
  EXPECT_FALSE(a.contains("body_offset"));
}

// --compare chooses the comparison solves; the optimum and its files stay the
// same (auto, the default, is all for the lateral problem).
TEST_F(OptimizeCommand, CompareChoosesTheComparisonSolvesAndLeavesTheOptimum) {
  ASSERT_EQ(Run("", dir_ / "auto"), 0) << err_;
  ASSERT_EQ(Run("--compare all", dir_ / "all"), 0) << err_;
  ASSERT_EQ(Run("--compare paper-phase", dir_ / "paper"), 0) << err_;
  ASSERT_EQ(Run("--compare none", dir_ / "none"), 0) << err_;
  for (const char* run : {"all", "paper", "none"})
    for (const char* f : {"trajectory.csv", "trajectory.json", "margins.csv", "analysis.csv", "analysis.json"})
      EXPECT_EQ(ReadText(dir_ / "auto" / f), ReadText(dir_ / run / f)) << run << " " << f;
  const auto json = [&](const char* run) { return nlohmann::json::parse(ReadText(dir_ / run / "solver.json")); };
  const auto a = json("auto"), all = json("all"), paper = json("paper"), none = json("none");
  EXPECT_TRUE(a.contains("paper_phase") && a.contains("from_paper_phase_start"));
  EXPECT_EQ(a["from_paper_phase_start"]["margin_m"], all["from_paper_phase_start"]["margin_m"]);
  EXPECT_TRUE(paper.contains("paper_phase"));
  EXPECT_FALSE(paper.contains("from_paper_phase_start"));
  EXPECT_FALSE(none.contains("paper_phase") || none.contains("from_paper_phase_start"));
  for (const char* k : {"amplitude_rad", "phase_rad", "margin_m", "iterations"}) EXPECT_EQ(a[k], none[k]) << k;
  EXPECT_EQ(Run("--compare some", dir_ / "bad"), 2);
}

TEST_F(OptimizeCommand, TwoDBalanceNeedsTheFlatFloor) {
  EXPECT_EQ(Run("--balance 2d", dir_ / "out"), 2);
  EXPECT_NE(err_.find("the 2-D balance needs the flat floor"), std::string::npos) << err_;
  EXPECT_NE(err_.find("add --floor flat"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// The main job's optimization: 5 mm of 2-D margin at every sample, the body
// offset written where simulate finds it, and the walk standing in MuJoCo for
// its whole length with the CoP within 5 mm RMS of the plan in single support.
TEST_F(OptimizeCommand, TheMainJobsWalkKeepsFiveMillimetresAndStandsInMuJoCo) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run("--floor flat --balance 2d --oversample 2", out), 0) << err_;
  const auto solver = nlohmann::json::parse(ReadText(out / "solver.json"));
  EXPECT_EQ(solver["problem"]["balance"], "2d");
  EXPECT_GE(solver["analysis_margins"]["two_d"]["min_m"].get<double>(), 0.005);
  EXPECT_EQ(solver["joint_deviation_from_recording"].size(), 12u);
  EXPECT_GE(solver["joint_margins"]["position_rad"]["min"].get<double>(), 0.0);
  EXPECT_GE(solver["joint_margins"]["speed_rad_s"]["min"].get<double>(), -1e-6);
  const auto analysis = nlohmann::json::parse(ReadText(out / "analysis.json"));
  ASSERT_TRUE(analysis["sway"].contains("body_offset"));
  EXPECT_EQ(analysis["sway"]["body_offset"]["x_m"], solver["body_offset"]["x_m"]);

  const test_support::CommandResult sim =
      test_support::Bipedgen("simulate -q --from " + test_support::Quote(out.string()));
  ASSERT_EQ(sim.code, 0) << sim.output;
  const auto s = nlohmann::json::parse(ReadText(out / "sim.json"));
  EXPECT_EQ(s["verdict"], "stands");
  EXPECT_EQ(s["plan"]["simulated_samples"], s["plan"]["samples"]);
  EXPECT_LE(s["cop_minus_zmp_m"]["single_support"]["x"]["rms"].get<double>(), 0.005);
  EXPECT_LE(s["cop_minus_zmp_m"]["single_support"]["y"]["rms"].get<double>(), 0.005);
  RecordProperty("cop_double_support_x_rms_mm",
                 std::to_string(s["cop_minus_zmp_m"]["double_support"]["x"]["rms"].get<double>() * 1e3));
}

}  // namespace
}  // namespace bipedgen::optimize
