// The bipedgen command as a user meets it: exit codes, messages, and no
// half-written results when a run fails.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string output;  // stdout and stderr
};

CliRun Bipedgen(const std::string& args) {
  const std::string cmd = std::string(BIPEDGEN_EXE) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (p && fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = p ? pclose(p) : -1;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("bipedgen_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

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

TEST(Cli, DeriveCheckReportsAStaleFolder) {
  const fs::path dir = TempDir("stale");
  ASSERT_EQ(Bipedgen("derive -q --out " + dir.string()).code, 0);
  EXPECT_EQ(Bipedgen("derive -q --check --out " + dir.string()).code, 0);
  std::ofstream(dir / "core_left.cc", std::ios::app) << "// edited by hand\n";
  const CliRun r = Bipedgen("derive --check --out " + dir.string());
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.output.find("core_left.cc"), std::string::npos) << r.output;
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

}  // namespace
