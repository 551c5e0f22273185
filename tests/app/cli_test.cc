// The bipedgen command as a user meets it: exit codes, messages, and no
// half-written results when a run fails.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>
#include <string>

#include "tests/support/temp_dir.h"
#include "tests/support/command.h"
#include "tests/support/recording_text.h"

namespace {

namespace fs = std::filesystem;

using CliRun = bipedgen::test_support::CommandResult;
using bipedgen::test_support::Bipedgen;
using bipedgen::test_support::ReadText;

fs::path TempDir(const std::string& name) { return bipedgen::test_support::FreshTempDir("bipedgen_cli", name); }

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(Bipedgen("--version").code, 0);
  const CliRun help = Bipedgen("--help");
  EXPECT_EQ(help.code, 0);
  for (const char* sub : {"analyze", "derive", "optimize", "report"})
    EXPECT_NE(help.output.find(std::string("\n  ") + sub + " "), std::string::npos) << sub << " is not a subcommand";
  for (const char* sub : {"analyze", "derive"}) {
    const CliRun r = Bipedgen(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.output.find("--robot"), std::string::npos);
    EXPECT_NE(r.output.find("--out"), std::string::npos);
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(Bipedgen("").code, 2);
  EXPECT_EQ(Bipedgen("analyze --no-such-option").code, 2);
  EXPECT_EQ(Bipedgen("analyze --zmp eq7").code, 2);
}

TEST(Cli, BadGaitExitsTwoWithFileLineAndNoOutput) {
  const fs::path dir = TempDir("badgait");
  const fs::path gait = dir / "broken.mot";
  std::ofstream(gait) << "Coordinates\ninDegrees=yes\nendheader\ntime\thip_flexion_r\tknee_angle_r\thip_flexion_l\t"
                         "knee_angle_l\n0.0\t1\t2\t3\t4\n0.1\t1\tx\t3\t4\n";
  const fs::path out = dir / "out";
  const CliRun r = Bipedgen("analyze -q --gait " + gait.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("broken.mot:6"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "a failed run wrote results";
  fs::remove_all(dir);
}

// --inertia rigid on the paper's robot, whose segments have no tensors: the
// same analysis, and inputs.json records the choice for the commands that
// replan from the folder (simulate --from, report --from).
TEST(Cli, InertiaIsRecordedInTheRunsInputs) {
  const fs::path dir = TempDir("inertia");
  ASSERT_EQ(Bipedgen("analyze -q --out " + (dir / "point").string()).code, 0);
  const CliRun r = Bipedgen("analyze -q --inertia rigid --out " + (dir / "rigid").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(ReadText(dir / "rigid" / "inputs.json").find("\"inertia\": \"rigid\""), std::string::npos);
  EXPECT_NE(ReadText(dir / "point" / "inputs.json").find("\"inertia\": \"point\""), std::string::npos);
  EXPECT_EQ(ReadText(dir / "rigid" / "analysis.csv"), ReadText(dir / "point" / "analysis.csv"));
  fs::remove_all(dir);
}

// The default walk with its knees in Rajagopal's convention: detected, and
// the same analysis; read in the other convention, its knees would bend
// backwards past the joint limit, which is refused with the hint.
TEST(Cli, KneeConventionIsDetectedAndAWrongOneRefused) {
  const fs::path dir = TempDir("knee_sign");
  const std::string source = std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot";
  const fs::path gait = dir / "rajagopal.mot";
  std::ofstream(gait) << bipedgen::test_support::NegateColumns(ReadText(source), "knee_angle_");
  ASSERT_EQ(Bipedgen("analyze -q --gait " + source + " --out " + (dir / "gait2392").string()).code, 0);
  CliRun r = Bipedgen("analyze --gait " + gait.string() + " --out " + (dir / "rajagopal").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("knee_angle in the file: flexion positive (Rajagopal), detected"), std::string::npos)
      << r.output;
  EXPECT_NE(ReadText(dir / "rajagopal" / "inputs.json").find("\"file\": \"flexion positive (Rajagopal)\""),
            std::string::npos);
  EXPECT_EQ(ReadText(dir / "rajagopal" / "analysis.csv"), ReadText(dir / "gait2392" / "analysis.csv"));

  const fs::path out = dir / "wrong";
  r = Bipedgen("analyze -q --knee-sign negative --gait " + gait.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the retargeted recording bends a joint past its limit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("joint L_knee"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("give --knee-sign positive"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

// --gait x.bvh reads motion capture; --bvh-map names its joints (here CMU's own, as
// the table would find them), and a map that cannot be read or names a missing
// joint is bad input.
TEST(Cli, BvhGaitWithARoleMap) {
  const fs::path dir = TempDir("bvh");
  const std::string bvh = std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/cmu_16_15.bvh";
  const fs::path map = dir / "cmu.map";
  std::ofstream(map) << "# CMU's skeleton\npelvis = Hips\nleft_thigh = LeftUpLeg\nleft_shank = LeftLeg\n"
                        "left_foot = LeftFoot\nright_thigh = RightUpLeg\nright_shank = RightLeg\n"
                        "right_foot = RightFoot\n";
  const CliRun ok = Bipedgen("analyze -q --gait " + bvh + " --bvh-map " + map.string() + " --out " +
                             (dir / "out").string());
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ReadText(dir / "out" / "inputs.json").find("\"format\": \"bvh\""), std::string::npos);

  const CliRun missing = Bipedgen("analyze -q --gait " + bvh + " --bvh-map " + (dir / "none.map").string() +
                                  " --out " + (dir / "out2").string());
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find("cannot read the BVH role map"), std::string::npos) << missing.output;

  std::ofstream(map) << "left_thigh = Oberschenkel\n";
  const CliRun wrong = Bipedgen("analyze -q --gait " + bvh + " --bvh-map " + map.string() + " --out " +
                                (dir / "out3").string());
  EXPECT_EQ(wrong.code, 2) << wrong.output;
  EXPECT_NE(wrong.output.find("cmu_16_15.bvh: no joint for role left_thigh"), std::string::npos) << wrong.output;
  EXPECT_FALSE(fs::exists(dir / "out2") || fs::exists(dir / "out3")) << "a failed run wrote results";
  fs::remove_all(dir);
}

TEST(Cli, SwayBeyondTheRollLimitsExitsTwoAndKeepsEarlierResults) {
  const fs::path dir = TempDir("limits");
  ASSERT_EQ(Bipedgen("analyze -q --amplitude 0.2 --phase 1.5708 --out " + dir.string()).code, 0);
  const auto before = fs::last_write_time(dir / "analysis.csv");
  std::ifstream in(dir / "analysis.csv");
  const std::string first((std::istreambuf_iterator<char>(in)), {});
  const CliRun r = Bipedgen("analyze -q --amplitude 0.9 --out " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("roll joints' limits"), std::string::npos) << r.output;
  std::ifstream again(dir / "analysis.csv");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), {}), first);
  EXPECT_EQ(fs::last_write_time(dir / "analysis.csv"), before);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary left behind: " << e.path();
  fs::remove_all(dir);
}

// The recording as CSV under the name analyze gives its own table.
TEST(Cli, RefusesToOverwriteAnInput) {
  const fs::path dir = TempDir("input");
  std::ifstream mot(std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot");
  std::string line;
  while (std::getline(mot, line) && line != "endheader") {
  }
  std::getline(mot, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string n; h >> n;) names.push_back(n);
  }
  std::ofstream csv(dir / "analysis.csv");
  csv << "time,hip_flexion_l,hip_flexion_r,knee_angle_l,knee_angle_r\n";
  while (std::getline(mot, line)) {
    std::istringstream row(line);
    std::map<std::string, std::string> v;
    for (const std::string& n : names) row >> v[n];
    csv << v["time"] << ',' << v["hip_flexion_l"] << ',' << v["hip_flexion_r"] << ',' << v["knee_angle_l"] << ','
        << v["knee_angle_r"] << '\n';
  }
  csv.close();
  const auto size = fs::file_size(dir / "analysis.csv");
  const CliRun r = Bipedgen("analyze -q --gait " + (dir / "analysis.csv").string() + " --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("refusing to overwrite an input"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(dir / "analysis.csv"), size);
  EXPECT_FALSE(fs::exists(dir / "inputs.json")) << "a refused run wrote part of its results";
  fs::remove_all(dir);
}

// Exit 5, not 3: stopping at the iteration limit proves nothing about the
// problem (the same options with the default limit solve it).
TEST(Cli, SolverThatStopsAtItsLimitExitsFiveAndWritesNothing) {
  const fs::path dir = TempDir("not_converged");
  for (const char* solver : {"ipopt", "nlopt"}) {
    const fs::path out = dir / solver;
    const CliRun r =
        Bipedgen(std::string("optimize -q --solver ") + solver + " --max-iterations 1 --out " + out.string());
    EXPECT_EQ(r.code, 5) << solver << ": " << r.output;
    EXPECT_EQ(r.output.rfind("bipedgen optimize: iteration_limit: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("raise --max-iterations"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a run that did not converge wrote results";
  }
  fs::remove_all(dir);
}

// The shipped robot copied to dir, with the first `from` after `anchor` in
// `file` replaced by `to`; returns the URDF's path.
fs::path EditedRobot(const fs::path& dir, const std::string& file = "", const std::string& anchor = "",
                     const std::string& from = "", const std::string& to = "") {
  const std::string robots = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/";
  for (const std::string f : {"trojnacki2011.urdf", "trojnacki2011.roles.json"}) {
    std::string text = ReadText(robots + f);
    if (f == file) {
      const std::size_t at = text.find(from, text.find(anchor));
      EXPECT_NE(at, std::string::npos) << from << " is not in " << f;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    std::ofstream(dir / f, std::ios::binary) << text;
  }
  return dir / "trojnacki2011.urdf";
}

// y points to the left: the loader refuses legs swapped in the role map, for any robot.
TEST(Cli, LegsSwappedInTheRoleMapExitTwo) {
  const fs::path dir = TempDir("swapped");
  std::string roles = ReadText(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/trojnacki2011.roles.json");
  const std::size_t left = roles.find("\"left\""), right = roles.find("\"right\"");
  ASSERT_TRUE(left != std::string::npos && right != std::string::npos);
  roles.replace(right, 7, "\"left\"");
  roles.replace(left, 6, "\"right\"");
  const fs::path urdf = EditedRobot(dir);
  std::ofstream(dir / "trojnacki2011.roles.json", std::ios::binary) << roles;
  const CliRun r = Bipedgen("analyze -q --robot " + urdf.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("joint 'R_hip_yaw': the left hip is not on the left"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(Cli, WrongNumberOfAmplitudesExitsTwo) {
  const fs::path dir = TempDir("amplitudes");
  const CliRun r = Bipedgen("analyze -q --amplitude 0.1 0.2 --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--amplitude: wrong number of sway amplitudes: expected 1 or 5"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// A NaN or infinite sway would pass every limit check and fill the results;
// the option's check refuses it as text.
TEST(Cli, NonFiniteSwayExitsTwo) {
  const fs::path dir = TempDir("nan_sway");
  for (const auto& [args, what] :
       {std::pair{"--amplitude nan", "--amplitude: expected a decimal number, got \"nan\""},
        std::pair{"--amplitude 0.1 --phase inf", "--phase: expected a decimal number, got \"inf\""}}) {
    const CliRun r = Bipedgen(std::string("analyze -q ") + args + " --out " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << args;
  }
  fs::remove_all(dir);
}

// Output folders that cannot take the results: each is refused with exit 2,
// and nothing of the run is left, neither a result nor a temporary.
TEST(Cli, OutputThatCannotBeWrittenExitsTwoAndLeavesNothing) {
  const fs::path dir = TempDir("unwritable");
  const auto expect_refused = [](const CliRun& r, const std::string& what) {
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
  };
  // Under a regular file.
  std::ofstream(dir / "file") << "x";
  expect_refused(Bipedgen("analyze -q --out " + (dir / "file" / "out").string()), "cannot create the output folder");
  // A regular file in the folder's place.
  expect_refused(Bipedgen("analyze -q --out " + (dir / "file").string()), "file: cannot create the output folder");
  EXPECT_EQ(ReadText(dir / "file"), "x");
  // A folder where an output file goes: found before anything is written.
  fs::create_directories(dir / "taken" / "analysis.csv" / "kept");
  expect_refused(Bipedgen("analyze -q --out " + (dir / "taken").string()),
                 "analysis.csv: cannot replace a folder with an output file");
  EXPECT_FALSE(fs::exists(dir / "taken" / "inputs.json")) << "a refused run wrote part of its results";
  // procfs takes no new files, even from root: not the lock file beside a
  // run's folder, nor a temporary beside a file outside it.
  if (fs::is_directory("/proc/self")) {
    expect_refused(Bipedgen("analyze -q --out /proc/self"), "cannot create the output folder's lock file");
    expect_refused(Bipedgen("derive -q --out " + (dir / "kernels").string() + " --compare-paper /proc/self/cmp.md"),
                   "cannot create a temporary output file");
    EXPECT_FALSE(fs::exists(dir / "kernels")) << "the kernels were written though the comparison could not be";
  }
  // Writes beyond a 512-byte file size limit fail (EFBIG; SIGXFSZ ignored).
  const CliRun r = bipedgen::test_support::Shell("trap '' XFSZ; ulimit -f 1; " +
                                                 bipedgen::test_support::Quote(BIPEDGEN_EXE) + " analyze -q --out " +
                                                 (dir / "limited").string());
  expect_refused(r, "cannot write a temporary output file");
  EXPECT_TRUE(!fs::exists(dir / "limited") || fs::is_empty(dir / "limited")) << "a temporary was left behind";
  fs::remove_all(dir);
}

// A gait file that exists but cannot be read: without permission for an
// ordinary user; root reads any file, but not a write-only sysfs attribute.
TEST(Cli, UnreadableGaitExitsTwo) {
  const fs::path dir = TempDir("unreadable");
  const fs::path gait = dir / "walk.mot";
  if (::geteuid() != 0) {
    fs::copy_file(std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot", gait);
    fs::permissions(gait, fs::perms::none);
  } else {
    std::error_code ec;
    for (const auto& bus : fs::directory_iterator("/sys/bus", ec))
      if (fs::is_regular_file(bus.path() / "drivers_probe")) {
        fs::create_symlink(bus.path() / "drivers_probe", gait);
        break;
      }
    if (!fs::exists(gait)) GTEST_SKIP() << "running as root without a write-only sysfs file to read";
  }
  const CliRun r = Bipedgen("analyze -q --gait " + gait.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("walk.mot: cannot read file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// bipedgen report --from a folder that is not a run's, or whose files are
// not what bipedgen wrote: each refused with exit 2 and no page.
TEST(Cli, ReportFromARunsFolderThatIsBrokenExitsTwo) {
  const fs::path dir = TempDir("broken_run");
  const fs::path run = dir / "run";
  ASSERT_EQ(Bipedgen("analyze -q --out " + run.string()).code, 0);
  const auto report = [&](const fs::path& from, const std::string& what) {
    const CliRun r = Bipedgen("report -q --from " + from.string() + " --out " + (dir / "page").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << what << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "page" / "report.html"));
  };
  std::ofstream(dir / "file") << "x";
  report(dir / "file", "file: not a folder");
  const std::string summary = ReadText(run / "analysis.json");
  fs::remove(run / "analysis.json");
  report(run, "analysis.json: cannot read the file");
  std::ofstream(run / "analysis.json") << "{\"time_scale\": ";
  report(run, "analysis.json: not valid JSON");
  std::ofstream(run / "analysis.json") << summary;
  // A stored unbalanced case without its time column, as long as the run.
  {
    std::ofstream csv(run / "analysis_unbalanced.csv");
    csv << "a,b\n";
    std::istringstream rows(ReadText(run / "analysis.csv"));
    std::string line;
    std::getline(rows, line);
    while (std::getline(rows, line)) csv << "1,2\n";
  }
  report(run, "analysis_unbalanced.csv: a column is missing");
  fs::remove(run / "analysis_unbalanced.csv");
  // The run's table without the columns the figures need.
  std::ofstream(run / "analysis.csv") << "t_s,x\n0,1\n";
  report(run, "analysis.csv: columns are missing");
  fs::remove_all(dir);
}

// The unbalanced case of a run is computed from the gait the run read; when
// that is gone the page is still written, without figures 5 and 7a, and the
// command says why.
TEST(Cli, ReportWithoutTheRunsGaitWarnsAndWrites) {
  const fs::path dir = TempDir("gone_gait");
  const fs::path gait = dir / "walk.mot";
  fs::copy_file(std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot", gait);
  ASSERT_EQ(Bipedgen("analyze -q --gait " + gait.string() + " --out " + (dir / "run").string()).code, 0);
  fs::remove(gait);
  const CliRun r = Bipedgen("report --from " + (dir / "run").string() + " --out " + (dir / "page").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("bipedgen: warning: no unbalanced case: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("walk.mot: file not found"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_regular_file(dir / "page" / "report.html"));
  fs::remove_all(dir);
}

}  // namespace

namespace {

// A hostile user's options: each refused as text, before any input
// is read or any solver runs, exit 2 naming the option; numbers shown with six
// digits, never a 300-digit expansion.
TEST(Cli, OptionValuesAreCheckedBeforeAnythingRuns) {
  const fs::path dir = TempDir("option_values");
  const fs::path out = dir / "out";
  const std::pair<std::string, std::string> cases[] = {
      {"analyze --amplitude ''", "--amplitude: empty value: expected a number"},
      {"analyze --phase ''", "--phase: empty value: expected a number"},
      {"analyze --gait ''", "--gait: empty path"},
      {"analyze --robot ''", "--robot: empty path"},
      {"analyze --roles ''", "--roles: empty path"},
      {"derive --compare-paper ''", "--compare-paper: empty path"},
      {"analyze --oversample 0x10", "--oversample: expected a whole number in decimal digits, got \"0x10\""},
      {"analyze --oversample 100", "--oversample: expected 1 to 64, got \"100\""},
      {"analyze --amplitude 0x1p-3", "--amplitude: expected a decimal number, got \"0x1p-3\""},
      {"analyze --time-scale fixed --seconds-per-sample nan",
       "--seconds-per-sample: expected a decimal number, got \"nan\""},
      {"analyze --time-scale fixed --seconds-per-sample 1e-12", "--seconds-per-sample: expected 0.001 to 60 s, got 1e-12"},
      {"analyze --phase 1e308", "--phase: expected -6.28319 to 6.28319 rad, got 1e+308"},
      {"analyze --amplitude 1e400", "--amplitude: expected a finite number, got \"1e400\" (beyond a double)"},
      {"optimize --amplitude-start 1e300", "--amplitude-start: start amplitude outside the amplitude bounds"},
      {"optimize --margin -1e300", "--margin: expected a number >= 0, got -1e+300"},
      {"optimize --offset-room 1e300", "--offset-room: expected 0.0001 to 0.2 m, got 1e+300"},
      {"optimize --max-iterations 1.5", "--max-iterations: expected a whole number in decimal digits, got \"1.5\""},
      {"simulate --amplitude 0.1 --timestep -1", "--timestep: expected a number > 0, got -1"},
  };
  for (const auto& [args, what] : cases) {
    const CliRun r = Bipedgen(args + " -q --out " + out.string());
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << args << ": " << r.output;
    EXPECT_EQ(r.output.find("0000000000"), std::string::npos) << args << ": a number written out in full";
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // The loop gives its own --out.
  const CliRun r = Bipedgen("analyze -q --out ''");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out: empty path: expected a file or folder path"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// CLI11 reads a leading 0 as octal: 010 was 8 samples per sample.
TEST(Cli, IntegersAreDecimalWithLeadingZeros) {
  const fs::path dir = TempDir("octal");
  ASSERT_EQ(Bipedgen("analyze -q --oversample 010 --out " + (dir / "a").string()).code, 0);
  EXPECT_NE(ReadText(dir / "a" / "inputs.json").find("\"oversample\": 10"), std::string::npos)
      << ReadText(dir / "a" / "inputs.json");
  fs::remove_all(dir);
}

// NLopt refused a start outside the bounds (INVALID_ARGS, exit 5), Ipopt moved
// it inside: both now refuse it before solving.
TEST(Cli, StartAmplitudeOutsideTheBoundsExitsTwoForBothSolvers) {
  const fs::path dir = TempDir("amplitude_start");
  for (const char* solver : {"ipopt", "nlopt"}) {
    const CliRun r = Bipedgen(std::string("optimize -q --solver ") + solver + " --amplitude-start 0.6 --out " +
                              (dir / solver).string());
    EXPECT_EQ(r.code, 2) << solver << ": " << r.output;
    EXPECT_NE(r.output.find("--amplitude-start: start amplitude outside the amplitude bounds: expected 0 to 0.5000 rad"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("INVALID_ARGS"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / solver));
  }
  fs::remove_all(dir);
}

// A path that is not UTF-8 ended in an internal error (JSON cannot hold it);
// now each is refused naming the option, the bytes shown escaped.
TEST(Cli, PathsThatAreNotUtf8ExitTwoWithTheBytesEscaped) {
  const fs::path dir = TempDir("latin1");
  const fs::path latin = dir / "lat\xE9in";
  fs::create_directories(latin);
  fs::copy_file(std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot", latin / "g.mot");
  EditedRobot(latin);
  const std::string robot = (latin / "trojnacki2011.urdf").string();
  const std::string cases[] = {"--gait " + (latin / "g.mot").string(), "--robot " + robot,
                               "--roles " + (latin / "trojnacki2011.roles.json").string(),
                               "--out " + (latin / "out").string()};
  for (const std::string& args : cases) {
    const std::string option = args.substr(0, args.find(' '));
    const std::string command = "analyze -q " + bipedgen::test_support::Quote(args.substr(0, args.find(' '))) + " " +
                                bipedgen::test_support::Quote(args.substr(args.find(' ') + 1)) +
                                (option == "--out" ? "" : " --out " + (dir / "out").string());
    const CliRun r = Bipedgen(command);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(option + ": path is not UTF-8"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("lat\\xE9in"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find('\xE9'), std::string::npos) << "a raw byte in the message";
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(latin / "out"));
  fs::remove_all(dir);
}

// /dev/zero was read until memory ran out, a FIFO blocked for ever (the
// shell's timeout stops a run that hangs: exit 124).
TEST(Cli, RobotFilesThatAreNotRegularFilesExitTwo) {
  const fs::path dir = TempDir("devices");
  const fs::path urdf = EditedRobot(dir);
  const fs::path fifo = dir / "fifo.urdf";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::pair<std::string, std::string> cases[] = {
      {"--robot /dev/zero", "/dev/zero: cannot read the URDF file: expected a regular file, got a special file (a "
                            "character device)"},
      {"--robot " + urdf.string() + " --roles /dev/zero", "/dev/zero: cannot read the role map file"},
      {"--robot " + fifo.string(), "fifo.urdf: cannot read the URDF file: expected a regular file, got a special "
                                   "file (a FIFO)"},
  };
  for (const auto& [args, what] : cases) {
    const CliRun r = bipedgen::test_support::Shell("timeout 60 " + bipedgen::test_support::Quote(BIPEDGEN_EXE) +
                                                   " analyze -q " + args + " --out " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

// XML that took seconds (10k deep) or crashed (50k deep, exit 139), entities
// (the billion laughs), xacro; and values a double holds but no robot has,
// which gave NaN margins with exit 0 or the solver's exit 5.
TEST(Cli, HostileRobotFilesExitTwo) {
  const fs::path dir = TempDir("hostile_robot");
  std::string deep;
  for (int i = 0; i < 50000; ++i) deep += "<a>";
  for (int i = 0; i < 50000; ++i) deep += "</a>";
  const std::string laughs =
      "<?xml version=\"1.0\"?><!DOCTYPE lolz [<!ENTITY lol \"lol\"><!ENTITY lol1 "
      "\"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\"><!ENTITY lol2 "
      "\"&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;\">]>";
  struct Case {
    std::string name, anchor, from, to, what;
    const char* command;
  };
  const Case cases[] = {
      {"deep", "<link name=\"L_shin\">", "<inertial>", deep + "<inertial>", "XML nested too deeply", "analyze"},
      {"laughs", "", "<?xml version=\"1.0\"?>", laughs, "document type declaration in the URDF", "analyze"},
      {"xacro", "<robot", "<robot name=\"trojnacki2011\">",
       "<robot name=\"trojnacki2011\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">",
       "unexpanded xacro: expected a plain URDF, got the xmlns:xacro namespace (hint: the file is a xacro template: "
       "expand it with xacro first",
       "analyze"},
      {"mass", "<link name=\"L_shin\">", "<mass value=\"0.103\"/>", "<mass value=\"1e308\"/>",
       "link 'L_shin': implausible mass", "analyze"},
      {"tiny_mass", "<link name=\"L_shin\">", "<mass value=\"0.103\"/>", "<mass value=\"1e-320\"/>",
       "link 'L_shin': implausible mass", "analyze"},
      {"foot", "<link name=\"L_foot\">", "<box size=\"0.1 0.06 0.004\"/>", "<box size=\"1e300 0.06 0.004\"/>",
       "link 'L_foot': implausible foot size", "optimize"},
  };
  for (const Case& c : cases) {
    const fs::path robot = dir / c.name;
    fs::create_directories(robot);
    const fs::path urdf = EditedRobot(robot, "trojnacki2011.urdf", c.anchor, c.from, c.to);
    const CliRun r = Bipedgen(std::string(c.command) + " -q --robot " + urdf.string() + " --out " +
                              (robot / "out").string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.output.substr(0, 2000);
    EXPECT_NE(r.output.find(c.what), std::string::npos) << c.name << ": " << r.output.substr(0, 2000);
    EXPECT_FALSE(fs::exists(robot / "out")) << c.name;
  }
  fs::remove_all(dir);
}

// A run's results are one set: written into a fresh folder beside --out and
// swapped in whole, so an analyze into a folder holding an optimize result
// leaves none of the optimizer's files; the folder's other files (an input
// among them) stay; a second run is refused while one holds the folder's lock;
// temporaries of processes that are gone are removed.
TEST(Cli, ARunsResultsAreOneSet) {
  const fs::path dir = TempDir("one_set");
  const fs::path run = dir / "run";
  ASSERT_EQ(Bipedgen("optimize -q --out " + run.string()).code, 0);
  ASSERT_TRUE(fs::exists(run / "solver.json"));
  fs::copy_file(std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot", run / "walk.mot");
  std::ofstream(run / "notes.txt") << "mine\n";
  // What a killed run left: no process has pid 999999999 (Linux's pids end
  // at 4194304).
  fs::create_directories(dir / ".run.tmp.999999999");
  std::ofstream(run / "analysis.csv.tmp.999999999") << "half";
  CliRun r = Bipedgen("analyze -q --gait " + (run / "walk.mot").string() + " --out " + run.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(run)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"analysis.csv", "analysis.json", "inputs.json", "notes.txt", "walk.mot"}));
  EXPECT_EQ(ReadText(run / "notes.txt"), "mine\n");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(n == "run" || n == ".run.lock") << "left beside the folder: " << n;
  }
  // Another process holds the lock.
  const int fd = ::open((dir / ".run.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const auto before = fs::last_write_time(run / "analysis.csv");
  r = Bipedgen("analyze -q --amplitude 0.1 --out " + run.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("run: another run is writing the output folder"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(run / "analysis.csv"), before);
  ::close(fd);
  fs::remove_all(dir);
}

// derive --compare-paper replaced the gait it read with Markdown, and a
// derive that failed left its kernels behind.
TEST(Cli, DeriveNeverOverwritesAnInputNorWritesPartOfItsResults) {
  const fs::path dir = TempDir("derive_inputs");
  fs::create_directories(dir / "in");
  const fs::path gait = dir / "in" / "g.mot";
  fs::copy_file(std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot", gait);
  const std::string before = ReadText(gait);
  CliRun r = Bipedgen("derive -q --out " + (dir / "d1").string() + " --gait " + gait.string() + " --compare-paper " +
                      (dir / "in" / ".." / "in" / "g.mot").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("refusing to overwrite an input file"), std::string::npos) << r.output;
  EXPECT_EQ(ReadText(gait), before);
  EXPECT_FALSE(fs::exists(dir / "d1")) << "the kernels were written before the comparison was refused";
  // Through a hard link.
  fs::create_hard_link(gait, dir / "link.md");
  r = Bipedgen("derive -q --out " + (dir / "d1").string() + " --gait " + gait.string() + " --compare-paper " +
               (dir / "link.md").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("refusing to overwrite an input file"), std::string::npos) << r.output;
  EXPECT_EQ(ReadText(gait), before);
  // An input that fails: nothing written at all.
  r = Bipedgen("derive -q --out " + (dir / "d2").string() + " --gait " + (dir / "missing.mot").string() +
               " --compare-paper " + (dir / "x.md").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.mot: file not found"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "d2")) << "a failed derive left its kernels";
  EXPECT_FALSE(fs::exists(dir / "x.md"));
  // The comparison onto one of the kernels it writes.
  r = Bipedgen("derive -q --out " + (dir / "d3").string() + " --compare-paper " + (dir / "d3" / "balance_left.cc").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("two outputs to one file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "d3"));
  fs::remove_all(dir);
}

}  // namespace
