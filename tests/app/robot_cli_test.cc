// Real robots through every command, as a user runs them: the igus Humanoid
// Open Platform (the paper's layout, legs not mirror images, arms and head
// lumped into the trunk) and the Unitree G1 (hip pitch, roll, yaw along the
// leg, tilted axes). Their kernels are derived and compiled once into the
// build tree's kernel cache ($BIPEDGEN_KERNEL_CACHE, tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/command.h"
#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;

using bipedgen::test_support::Bipedgen;
using bipedgen::test_support::CommandResult;
using bipedgen::test_support::ReadText;
using Json = nlohmann::json;

std::string Robot(const std::string& name) { return std::string(BIPEDGEN_SOURCE_DIR) + "/robots/" + name + ".urdf"; }

Json ReadJson(const fs::path& p) { return Json::parse(ReadText(p.string())); }

// The main job's settings on another robot: both solvers find the same sway
// and body offset on the flat floor, with the 2-D margin positive; analyze,
// simulate and report run on it. The simulated walk falls (docs/robot-files.md says
// why this is open); the test asks that the verdict is one, and named.
TEST(OtherRobots, TheIgusRunsTheMainJobWithBothSolvers) {
  const fs::path dir = bipedgen::test_support::FreshTempDir("bipedgen_robots", "igus");
  const std::string robot = " --robot " + Robot("igus_op");
  const std::string job = " --floor flat --balance 2d --oversample 2";
  double margin[2] = {0, 0};
  int k = 0;
  for (const char* solver : {"ipopt", "nlopt"}) {
    const fs::path out = dir / solver;
    const CommandResult r =
        Bipedgen(std::string("optimize -q --solver ") + solver + robot + job + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << solver << ": " << r.output;
    const Json s = ReadJson(out / "solver.json");
    EXPECT_EQ(s["status"], "solved") << solver;
    margin[k++] = s["margin_m"].get<double>();
    const Json in = ReadJson(out / "inputs.json");
    EXPECT_EQ(in["robot"]["name"], "igus_op");
  }
  EXPECT_GT(margin[0], 0.0);
  EXPECT_NEAR(margin[0], margin[1], 1e-6) << "the two solvers' optima";

  const CommandResult a = Bipedgen("analyze -q" + robot + " --floor flat --out " + (dir / "analyze").string());
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_TRUE(fs::exists(dir / "analyze" / "analysis.json"));

  const CommandResult sim = Bipedgen("simulate -q --from " + (dir / "ipopt").string());
  EXPECT_TRUE(sim.code == 0 || sim.code == 6) << sim.output;  // 6: the walk fell
  const Json v = ReadJson(dir / "ipopt" / "sim.json");
  EXPECT_TRUE(v["verdict"] == "stands" || v["verdict"] == "falls") << v["verdict"];

  const CommandResult rep =
      Bipedgen("report -q --from " + (dir / "ipopt").string() + " --out " + (dir / "report").string());
  EXPECT_EQ(rep.code, 0) << rep.output;
  EXPECT_TRUE(fs::exists(dir / "report" / "report.html"));
  fs::remove_all(dir);
}

// The G1: its ankles cannot keep the swing foot level (a warning says so),
// and the default walk is more than its 50 mm wide feet and 15 deg hip rolls
// can balance. Both solvers say infeasible (exit 3) with the same best margin
// and the worst samples; analyze and simulate run its recorded-floor plan.
TEST(OtherRobots, TheG1IsAnalysedAndItsInfeasibleBalanceReported) {
  const fs::path dir = bipedgen::test_support::FreshTempDir("bipedgen_robots", "g1");
  const std::string robot = " --robot " + Robot("unitree_g1_12dof") + " --floor recorded";
  const CommandResult a = Bipedgen("analyze" + robot + " --out " + (dir / "analyze").string());
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_NE(a.output.find("put an ankle pitch past its limit"), std::string::npos) << a.output;
  EXPECT_EQ(ReadJson(dir / "analyze" / "inputs.json")["robot"]["name"], "g1_12dof");

  std::string best[2];
  int k = 0;
  for (const char* solver : {"ipopt", "nlopt"}) {
    const fs::path out = dir / solver;
    const CommandResult r = Bipedgen(std::string("optimize -q --balance lateral --solver ") + solver + robot +
                                     " --out " + out.string());
    EXPECT_EQ(r.code, 3) << solver << ": " << r.output;
    EXPECT_NE(r.output.find("worst samples"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "an infeasible run wrote results";
    const std::size_t at = r.output.find("best found:");
    ASSERT_NE(at, std::string::npos) << r.output;
    best[k++] = r.output.substr(at, r.output.find('\n', at) - at);
  }
  EXPECT_EQ(best[0], best[1]) << "the two solvers' best";

  const CommandResult sim = Bipedgen("simulate -q --from " + (dir / "analyze").string());
  EXPECT_TRUE(sim.code == 0 || sim.code == 6) << sim.output;
  EXPECT_TRUE(fs::exists(dir / "analyze" / "sim.json"));
  fs::remove_all(dir);
}

}  // namespace
