// Every recording in data/gait as a user runs it: analyze (the paper's
// recorded floor), then the main job: optimize (the 2-D balance on the flat
// floor) and simulate. The walks differ
// in source (OpenSim Gait2392 and Rajagopal, CMU BVH), knee convention, brief
// touches and stride length; each must come out balanced with 5 mm to spare,
// its standing sole on one flat floor, and standing in MuJoCo throughout with
// the floor's CoP within 5 mm RMS of the planned ZMP (the walk-that-stands
// issue's criterion).
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/command.h"
#include "tests/support/recording_text.h"

namespace {

namespace fs = std::filesystem;
using bipedgen::test_support::Bipedgen;
using bipedgen::test_support::CommandResult;
using bipedgen::test_support::CsvColumn;
using bipedgen::test_support::Quote;
using bipedgen::test_support::ReadText;
using bipedgen::test_support::WithWhiteNoise;

std::vector<std::string> Recordings() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(BIPEDGEN_SOURCE_DIR) / "data" / "gait")) {
    const std::string ext = e.path().extension().string();
    if (ext == ".mot" || ext == ".sto" || ext == ".csv" || ext == ".bvh") names.push_back(e.path().filename());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The CoP's RMS departures from the planned ZMP in sim.json above `limit` [m],
// one line each ("single_support x 7.64 mm"); empty when every one is within.
std::vector<std::string> CopBeyond(const nlohmann::json& sim, double limit) {
  std::vector<std::string> beyond;
  for (const char* phase : {"single_support", "double_support"})
    for (const char* axis : {"x", "y"}) {
      const double rms = sim["cop_minus_zmp_m"][phase][axis]["rms"].get<double>();
      if (!(rms <= limit)) beyond.push_back(std::string(phase) + " " + axis + " " + std::to_string(rms * 1e3) + " mm");
    }
  return beyond;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

class GaitLibrary : public ::testing::TestWithParam<std::string> {};

TEST_P(GaitLibrary, BalancesOnTheFlatFloorAndStandsInMuJoCo) {
  const fs::path out = fs::temp_directory_path() / ("bipedgen_library_" + std::to_string(::getpid()) + "_" +
                                                     fs::path(GetParam()).stem().string());
  fs::remove_all(out);
  const fs::path gait = fs::path(BIPEDGEN_SOURCE_DIR) / "data" / "gait" / GetParam();
  const CommandResult analyzed = Bipedgen("analyze -q --gait " + Quote(gait.string()) + " --out " + Quote(out.string()));
  ASSERT_EQ(analyzed.code, 0) << analyzed.output;
  const CommandResult opt = Bipedgen("optimize -q --floor flat --balance 2d --oversample 2 --gait " +
                                     Quote(gait.string()) + " --out " + Quote(out.string()));
  ASSERT_EQ(opt.code, 0) << opt.output;
  const auto solver = nlohmann::json::parse(ReadText(out / "solver.json"));
  EXPECT_GE(solver["analysis_margins"]["two_d"]["min_m"].get<double>(), 0.005);

  // The standing foot's F point at one height on every sample: one flat floor.
  const std::string csv = ReadText(out / "analysis.csv");
  const std::vector<double> support = CsvColumn(csv, "support_leg_0L_1R"), zl = CsvColumn(csv, "O_F_L_z_m"),
                            zr = CsvColumn(csv, "O_F_R_z_m");
  ASSERT_FALSE(support.empty());
  ASSERT_EQ(zl.size(), support.size());
  ASSERT_EQ(zr.size(), support.size());
  const double floor = support[0] == 0 ? zl[0] : zr[0];
  for (std::size_t i = 0; i < support.size(); ++i)
    EXPECT_NEAR(support[i] == 0 ? zl[i] : zr[i], floor, 1e-9) << "sample " << i;

  const CommandResult sim = Bipedgen("simulate -q --from " + Quote(out.string()));
  ASSERT_EQ(sim.code, 0) << sim.output;
  const auto s = nlohmann::json::parse(ReadText(out / "sim.json"));
  EXPECT_EQ(s["verdict"], "stands");
  EXPECT_EQ(s["plan"]["simulated_samples"], s["plan"]["samples"]);
  EXPECT_TRUE(CopBeyond(s, 0.005).empty()) << Joined(CopBeyond(s, 0.005));
  const auto inputs = nlohmann::json::parse(ReadText(out / "inputs.json"));
  RecordProperty("stride_scale", std::to_string(inputs["pipeline"]["stride_scale_used"].get<double>()));
  RecordProperty("cop_single_support_x_rms_mm",
                 std::to_string(s["cop_minus_zmp_m"]["single_support"]["x"]["rms"].get<double>() * 1e3));
  fs::remove_all(out);
}

// The CoP check above fails where it should: the default walk replayed by the
// servos alone (no feet's give, no CoP feedback) stands, but its double
// support's CoP is 7-8 mm RMS off the plan's ZMP.
TEST(GaitLibraryCop, ThePureReplaysDoubleSupportIsBeyondFiveMillimetres) {
  const fs::path out = fs::temp_directory_path() / ("bipedgen_library_replay_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const CommandResult opt = Bipedgen("optimize -q --floor flat --balance 2d --oversample 2 --out " + Quote(out.string()));
  ASSERT_EQ(opt.code, 0) << opt.output;
  const CommandResult sim = Bipedgen("simulate -q --foot-spring-gain 0 --foot-compliance 0 --cop-shift-rate 0 --from " +
                                     Quote(out.string()));
  ASSERT_EQ(sim.code, 0) << sim.output;
  const std::vector<std::string> beyond = CopBeyond(nlohmann::json::parse(ReadText(out / "sim.json")), 0.005);
  EXPECT_EQ(beyond.size(), 2u) << Joined(beyond);
  for (const std::string& b : beyond) EXPECT_EQ(b.rfind("double_support", 0), 0u) << b;
  fs::remove_all(out);
}

// A recording the library does not hold: the default walk with seeded white
// noise of 0.3 deg on its hips and knees, as a noisier motion capture would
// give. Smoothed to its noise (--smoothing auto) it walks as the default does,
// at the recorded stride and within 5 mm RMS of its planned ZMP; smoothed to
// 0.1 deg its planned ZMP keeps the jitter and the CoP check fails.
TEST(GaitLibraryCop, ANoisierRecordingIsSmoothedToItsNoiseAndFollowed) {
  const fs::path dir = fs::temp_directory_path() / ("bipedgen_library_noisy_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path gait = dir / "noisy.mot";
  std::ofstream(gait) << WithWhiteNoise(
      ReadText(fs::path(BIPEDGEN_SOURCE_DIR) / "data/gait/subject01_walk1_ik.mot"), 0.3, 20261224);

  std::map<std::string, nlohmann::json> sims;
  for (const std::string smoothing : {"auto", "0.1"}) {
    const fs::path out = dir / smoothing;
    const CommandResult opt = Bipedgen("optimize -q --floor flat --balance 2d --oversample 2 --smoothing " + smoothing +
                                       " --gait " + Quote(gait.string()) + " --out " + Quote(out.string()));
    ASSERT_EQ(opt.code, 0) << opt.output;
    const CommandResult sim = Bipedgen("simulate -q --from " + Quote(out.string()));
    ASSERT_EQ(sim.code, 0) << sim.output;
    sims[smoothing] = nlohmann::json::parse(ReadText(out / "sim.json"));
    if (smoothing == "auto") {
      const auto pipeline = nlohmann::json::parse(ReadText(out / "inputs.json"))["pipeline"];
      EXPECT_NEAR(pipeline["smoothing_target_deg"].get<double>(), 0.3, 0.03);
      EXPECT_EQ(pipeline["stride_scale_used"].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(sims["auto"]["verdict"], "stands");
  EXPECT_TRUE(CopBeyond(sims["auto"], 0.005).empty()) << Joined(CopBeyond(sims["auto"], 0.005));
  EXPECT_FALSE(CopBeyond(sims["0.1"], 0.005).empty());
  fs::remove_all(dir);
}

// One gait cycle at 50 Hz cut from the Rajagopal overground walk (every other
// row from t = 0.2 to 1.3 s): the left swing foot hovers within the spring's
// travel before it lands (a brief touch), and the recording starts and ends
// inside steps. It plans with a warning naming the touch, and the main job
// balances it and it stands.
TEST(GaitLibraryCycle, OneCycleWithAHoveringFootPassesWithAWarning) {
  const fs::path dir = fs::temp_directory_path() / ("bipedgen_one_cycle_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::istringstream in(ReadText(fs::path(BIPEDGEN_SOURCE_DIR) / "data/gait/subject_walk_armless_coordinates.mot"));
  std::string text, line;
  bool rows = false, names = false;
  for (int k = 0; std::getline(in, line);) {
    if (rows && names) {
      const double t = std::stod(line);
      if (k++ % 2 != 0 || t < 0.2 - 1e-9 || t > 1.3 + 1e-9) continue;
    } else if (rows) {
      names = true;
    }
    if (line == "endheader") rows = true;
    text += line + "\n";
  }
  const fs::path gait = dir / "one_cycle.mot";
  std::ofstream(gait) << text;

  CommandResult r = Bipedgen("analyze --gait " + Quote(gait.string()) + " --out " + Quote((dir / "a").string()));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("bipedgen: warning: 1 brief touch: left foot "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("56 samples at 50.0 Hz"), std::string::npos) << r.output;
  const auto analysis = nlohmann::json::parse(ReadText(dir / "a" / "analysis.json"));
  EXPECT_EQ(analysis["phases"]["brief_touches"].size(), 1u);
  EXPECT_EQ(analysis["phases"]["double_support_windows"].size(), 2u);

  r = Bipedgen("optimize -q --floor flat --balance 2d --oversample 2 --gait " + Quote(gait.string()) + " --out " +
               Quote((dir / "o").string()));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto solver = nlohmann::json::parse(ReadText(dir / "o" / "solver.json"));
  EXPECT_GE(solver["analysis_margins"]["two_d"]["min_m"].get<double>(), 0.005);
  r = Bipedgen("simulate -q --from " + Quote((dir / "o").string()));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir / "o" / "sim.json"))["verdict"], "stands");
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(DataGait, GaitLibrary, ::testing::ValuesIn(Recordings()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string name = fs::path(p.param).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
