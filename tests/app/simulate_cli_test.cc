// bipedgen simulate as a user meets it: the default main job's verdict, a
// walk planned here, the exported model, and runs' folders that cannot be
// simulated (exit 2, nothing written).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tests/support/temp_dir.h"
#include "tests/support/command.h"
#include "tests/support/recording_text.h"

namespace {

namespace fs = std::filesystem;
using bipedgen::test_support::Bipedgen;
using bipedgen::test_support::CsvColumn;
using bipedgen::test_support::Quote;
using bipedgen::test_support::ReadText;
using nlohmann::json;

fs::path TempDir(const std::string& name) { return bipedgen::test_support::FreshTempDir("bipedgen_sim", name); }

// The default optimized walk, made once per process.
// The main job's optimization, as scripts/run runs it.
const fs::path& OptimizedRun() {
  static const fs::path dir = [] {
    const fs::path d = TempDir("optimized");
    const auto r = Bipedgen("optimize -q --floor flat --balance 2d --oversample 2 --out " + Quote(d.string()));
    EXPECT_EQ(r.code, 0) << r.output;
    return d;
  }();
  return dir;
}

// docs/simulate.md records the default main job's verdict on a line of its
// own: "Verdict of the default main job: **<verdict>**, <direction> over the <edge>".
TEST(SimulateCli, TheDefaultOptimizedWalkGivesTheVerdictTheDocsRecord) {
  const fs::path out = TempDir("default");
  const auto r = Bipedgen("simulate --from " + Quote(OptimizedRun().string()) + " --out " + Quote(out.string()));
  const json j = json::parse(ReadText(out / "sim.json"));
  const std::string doc = ReadText(fs::path(BIPEDGEN_SOURCE_DIR) / "docs/simulate.md");
  const std::string marker = "Verdict of the default main job: **";
  const std::size_t at = doc.find(marker);
  ASSERT_NE(at, std::string::npos);
  const std::string line = doc.substr(at, doc.find('\n', at) - at);
  EXPECT_NE(line.find("**" + j["verdict"].get<std::string>() + "**"), std::string::npos) << line;
  if (j["verdict"] == "falls") {
    EXPECT_EQ(r.code, 6) << r.output;
    EXPECT_NE(line.find(j["fall"]["direction"].get<std::string>() + " over the " + j["fall"]["edge"].get<std::string>()),
              std::string::npos)
        << line << "\n" << j["fall"].dump();
    EXPECT_NE(r.output.find("FALLS"), std::string::npos);
  } else {
    EXPECT_EQ(r.code, 0) << r.output;
  }
  // One row per simulated sample, and the CoP - ZMP figures that the verdict rests on.
  const std::string csv = ReadText(out / "sim.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1,
            j["plan"]["simulated_samples"].get<std::size_t>());
  EXPECT_TRUE(j["cop_minus_zmp_m"]["single_support"]["x"]["rms"].is_number());
  EXPECT_EQ(j["joints"].size(), 12u);
}

double CopRms(const fs::path& out, const char* phase, const char* axis) {
  return json::parse(ReadText(out / "sim.json"))["cop_minus_zmp_m"][phase][axis]["rms"].get<double>();
}

// The default optimized walk simulated with these controller options into a
// folder of its own, once per process.
const fs::path& SimulatedWith(const std::string& name, const std::string& options) {
  static std::map<std::string, fs::path> done;
  auto it = done.find(name);
  if (it != done.end()) return it->second;
  const fs::path out = TempDir(name);
  const auto r = Bipedgen("simulate -q " + options + " --from " + Quote(OptimizedRun().string()) + " --out " +
                          Quote(out.string()));
  EXPECT_EQ(r.code, 0) << name << ": " << r.output;
  return done.emplace(name, out).first->second;
}

const char* const kReplay = "--foot-spring-gain 0 --foot-compliance 0 --cop-shift-rate 0";
const char* const kGiveAlone = "--cop-shift-rate 0";

// The feet's give (simulate/foot_admittance.h) on the default optimized walk,
// without the CoP feedback: the double support's CoP follows the plan more
// closely than the servos' replay alone does, in both directions, and the
// single support no worse.
TEST(SimulateCli, TheFeetsGiveBringsTheDoubleSupportCopCloser) {
  const fs::path& given = SimulatedWith("give", kGiveAlone);
  const fs::path& replay = SimulatedWith("replay", kReplay);
  for (const char* axis : {"x", "y"}) {
    EXPECT_LT(CopRms(given, "double_support", axis), CopRms(replay, "double_support", axis) - 1e-3) << axis;
    EXPECT_LT(CopRms(given, "single_support", axis), CopRms(replay, "single_support", axis)) << axis;
  }
}

// The double support's CoP feedback through the trunk (the default, on top of
// the give) on the default optimized walk: it stands for its whole length, and
// the double support's CoP is at least 1.5 mm RMS closer to the plan's ZMP in
// each direction than with the give alone; the single support stays within
// the 5 mm.
TEST(SimulateCli, TheCopFeedbackBringsTheDoubleSupportCopCloser) {
  const fs::path& fed = SimulatedWith("default", "");
  const fs::path& given = SimulatedWith("give", kGiveAlone);
  const json j = json::parse(ReadText(fed / "sim.json"));
  EXPECT_EQ(j["verdict"], "stands");
  EXPECT_EQ(j["plan"]["simulated_samples"], j["plan"]["samples"]);
  EXPECT_GT(j["controller"]["cop_shift_rate_1_s"].get<double>(), 0.0);
  for (const char* axis : {"x", "y"}) {
    RecordProperty(std::string("double_support_") + axis + "_mm", std::to_string(CopRms(fed, "double_support", axis) * 1e3));
    EXPECT_LT(CopRms(fed, "double_support", axis), CopRms(given, "double_support", axis) - 1.5e-3) << axis;
    EXPECT_LT(CopRms(fed, "single_support", axis), 5e-3) << axis;
  }
}

// Without --from the plan is made here with the given sway, as analyze would.
TEST(SimulateCli, SimulatesAWalkPlannedHereWithAGivenSway) {
  const fs::path out = TempDir("here");
  const auto r = Bipedgen("simulate -q --amplitude 0 --out " + Quote(out.string()));
  EXPECT_TRUE(r.code == 0 || r.code == 6) << r.output;
  const json j = json::parse(ReadText(out / "sim.json"));
  EXPECT_EQ(j["verdict"] == "stands", r.code == 0);
  EXPECT_TRUE(r.output.empty()) << r.output;
}

// A run's --smoothing travels in inputs.json: simulate --from replans with it,
// so the ZMP it replays is the analysed one, sample for sample (the recording's
// sample count does not tell the smoothing apart: only this does).
TEST(SimulateCli, ARunsSmoothingIsReplayed) {
  const fs::path run = TempDir("smoothing"), plain = TempDir("smoothing_auto");
  ASSERT_EQ(Bipedgen("analyze -q --smoothing 0.5 --amplitude 0.2289 --phase 1.566 --out " + Quote(run.string())).code, 0);
  ASSERT_EQ(Bipedgen("analyze -q --amplitude 0.2289 --phase 1.566 --out " + Quote(plain.string())).code, 0);
  const json inputs = json::parse(ReadText(run / "inputs.json"));
  EXPECT_EQ(inputs["pipeline"]["smoothing"], "0.5");
  EXPECT_NEAR(inputs["pipeline"]["smoothing_target_deg"].get<double>(), 0.5, 1e-12);
  EXPECT_NE(ReadText(run / "analysis.csv"), ReadText(plain / "analysis.csv"));
  const auto r = Bipedgen("simulate -q --from " + Quote(run.string()));
  EXPECT_TRUE(r.code == 0 || r.code == 6) << r.output;
  const std::vector<double> replayed = CsvColumn(ReadText(run / "sim.csv"), "zmp_plan_x_m");
  const std::vector<double> analysed = CsvColumn(ReadText(run / "analysis.csv"), "O_ZMP5_x_m");
  ASSERT_FALSE(replayed.empty());
  ASSERT_LE(replayed.size(), analysed.size());
  for (std::size_t i = 0; i < replayed.size(); ++i) EXPECT_NEAR(replayed[i], analysed[i], 1e-9) << "sample " << i;

  // A run written before --smoothing (no key) was smoothed to 0.1 deg, and is
  // replayed so even where auto would smooth more: a recording with 0.3 deg of noise.
  const fs::path gait = run / "noisy.mot";
  std::ofstream(gait) << bipedgen::test_support::WithWhiteNoise(
      ReadText(fs::path(BIPEDGEN_SOURCE_DIR) / "data/gait/subject01_walk1_ik.mot"), 0.3, 7);
  const fs::path old = TempDir("smoothing_old");
  ASSERT_EQ(Bipedgen("analyze -q --smoothing 0.1 --gait " + Quote(gait.string()) + " --out " + Quote(old.string())).code,
            0);
  json written = json::parse(ReadText(old / "inputs.json"));
  EXPECT_GT(written["pipeline"]["recording_noise_deg"].get<double>(), 0.2);
  for (const char* key : {"smoothing", "smoothing_target_deg", "recording_noise_deg"}) written["pipeline"].erase(key);
  std::ofstream(old / "inputs.json") << written.dump();
  const auto o = Bipedgen("simulate -q --from " + Quote(old.string()));
  EXPECT_TRUE(o.code == 0 || o.code == 6) << o.output;
  const std::vector<double> old_replayed = CsvColumn(ReadText(old / "sim.csv"), "zmp_plan_x_m");
  const std::vector<double> old_analysed = CsvColumn(ReadText(old / "analysis.csv"), "O_ZMP5_x_m");
  ASSERT_FALSE(old_replayed.empty());
  for (std::size_t i = 0; i < old_replayed.size(); ++i)
    EXPECT_NEAR(old_replayed[i], old_analysed[i], 1e-9) << "sample " << i;
}

// A run on the flat floor is simulated on it: the pipeline's floor travels in
// inputs.json, and the walk (slower, its sagittal margin -6 mm instead of
// -33 mm) stays up longer than the recorded floor's.
TEST(SimulateCli, ARunOnTheFlatFloorIsSimulatedOnIt) {
  const fs::path run = TempDir("flat");
  auto r = Bipedgen("analyze -q --floor flat --amplitude 0.2289 --phase 1.566 --out " + Quote(run.string()));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(json::parse(ReadText(run / "inputs.json"))["pipeline"]["floor"], "flat");
  r = Bipedgen("simulate -q --from " + Quote(run.string()));
  EXPECT_TRUE(r.code == 0 || r.code == 6) << r.output;
  const json flat = json::parse(ReadText(run / "sim.json"));
  const fs::path recorded = TempDir("recorded");
  r = Bipedgen("simulate -q --amplitude 0.2289 --phase 1.566 --out " + Quote(recorded.string()));
  const json rec = json::parse(ReadText(recorded / "sim.json"));
  const auto stood = [](const json& j) {
    return j["fall"].is_null() ? j["plan"]["duration_s"].get<double>() : j["fall"]["time_s"].get<double>();
  };
  EXPECT_GT(stood(flat), stood(rec));
}

TEST(SimulateCli, ExportsTheModelWithAKeyframePerSampleAndSimulatesNothing) {
  const fs::path out = TempDir("export");
  const auto r = Bipedgen("simulate --from " + Quote(OptimizedRun().string()) + " --export-mjcf " +
                          Quote((out / "walk.xml").string()));
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string xml = ReadText(out / "walk.xml");
  const json analysis = json::parse(ReadText(OptimizedRun() / "analysis.json"));
  std::size_t keys = 0;
  for (std::size_t at = 0; (at = xml.find("<key ", at)) != std::string::npos; ++at) ++keys;
  EXPECT_EQ(keys, analysis["samples"]["count"].get<std::size_t>());
  EXPECT_FALSE(fs::exists(out / "sim.json"));
}

TEST(SimulateCli, BrokenRunFoldersExitTwoAndWriteNothing) {
  const fs::path out = TempDir("broken_out");
  auto r = Bipedgen("simulate --from /nonexistent/run --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not a folder"), std::string::npos) << r.output;

  const fs::path run = TempDir("broken_run");
  r = Bipedgen("simulate --from " + Quote(run.string()) + " --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cannot read the file"), std::string::npos) << r.output;

  fs::copy_file(OptimizedRun() / "inputs.json", run / "inputs.json");
  json analysis = json::parse(ReadText(OptimizedRun() / "analysis.json"));
  json broken = analysis;
  broken["sway"].erase("phase_rad");
  std::ofstream(run / "analysis.json") << broken.dump();
  r = Bipedgen("simulate --from " + Quote(run.string()) + " --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not a file of bipedgen's"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sway.phase_rad"), std::string::npos) << r.output;

  // The body offset belongs to the run's plan.
  broken = analysis;
  ASSERT_TRUE(broken["sway"].contains("body_offset"));
  broken["sway"]["body_offset"]["x_m"] = {0.0, 0.01};
  std::ofstream(run / "analysis.json") << broken.dump();
  r = Bipedgen("simulate --from " + Quote(run.string()) + " --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("wrong number of body offset coefficients"), std::string::npos) << r.output;
  broken["sway"]["body_offset"]["spacing_s"] = "0.3";
  std::ofstream(run / "analysis.json") << broken.dump();
  r = Bipedgen("simulate --from " + Quote(run.string()) + " --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("sway.body_offset.spacing_s"), std::string::npos) << r.output;

  broken = analysis;
  broken["samples"]["count"] = 12;
  std::ofstream(run / "analysis.json") << broken.dump();
  r = Bipedgen("simulate --from " + Quote(run.string()) + " --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("does not match the inputs it names"), std::string::npos) << r.output;

  json inputs = json::parse(ReadText(OptimizedRun() / "inputs.json"));
  inputs["pipeline"]["smoothing"] = "0.1deg";
  std::ofstream(run / "inputs.json") << inputs.dump();
  std::ofstream(run / "analysis.json") << analysis.dump();
  r = Bipedgen("simulate --from " + Quote(run.string()) + " --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("pipeline.smoothing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("auto or a residual target in 0 to 5 deg"), std::string::npos) << r.output;

  r = Bipedgen("simulate --from " + Quote(OptimizedRun().string()) + " --timestep 0.001 --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("invalid simulation time step"), std::string::npos) << r.output;
  r = Bipedgen("simulate --from " + Quote(OptimizedRun().string()) +
               " --timestep 0.0005 --contact-time-constant 0.0005 --out " + Quote(out.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("contact time constant below two time steps"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("take a smaller --timestep"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(out));
}

}  // namespace
