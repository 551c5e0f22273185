// The derive command as a user meets it: the product's kernels and their
// --check, the benchmark's on request, float kernels, and other robots'
// kernel packages; no half-written folder when it refuses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/temp_dir.h"
#include "tests/support/command.h"

namespace {

namespace fs = std::filesystem;

using CliRun = bipedgen::test_support::CommandResult;
using bipedgen::test_support::Bipedgen;
using bipedgen::test_support::ReadText;

fs::path TempDir(const std::string& name) { return bipedgen::test_support::FreshTempDir("bipedgen_cli_derive", name); }

TEST(Cli, DeriveCheckReportsAStaleFolder) {
  const fs::path dir = TempDir("stale");
  ASSERT_EQ(Bipedgen("derive -q --out " + dir.string()).code, 0);
  EXPECT_EQ(Bipedgen("derive -q --check --out " + dir.string()).code, 0);
  std::ofstream(dir / "balance_left.cc", std::ios::app) << "// edited by hand\n";
  const CliRun r = Bipedgen("derive --check --out " + dir.string());
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.output.find("balance_left.cc"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// The benchmark's Core and Full kernels only on request, into a folder of
// their own (bench/CMakeLists.txt makes them so); the product's are without them.
TEST(Cli, DeriveTheBenchmarksKernels) {
  const fs::path dir = TempDir("bench_kernels");
  ASSERT_EQ(Bipedgen("derive -q --out " + (dir / "product").string()).code, 0);
  for (const char* f : {"core_left.cc", "core_right.h", "full_left.cc", "full_right.manifest.json"})
    EXPECT_FALSE(fs::exists(dir / "product" / f)) << f;
  EXPECT_EQ(ReadText(dir / "product" / "biped_kernels.h").find("CoreLeft"), std::string::npos);

  const fs::path out = dir / "bench";
  CliRun r = Bipedgen("derive --bench-kernels --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("derived and emitted 4 kernels"), std::string::npos) << r.output;
  for (const char* side : {"left", "right"})
    for (const char* kernel : {"core", "full"})
      for (const char* ext : {".h", ".cc", ".manifest.json"})
        EXPECT_TRUE(fs::exists(out / (std::string(kernel) + "_" + side + ext))) << kernel << "_" << side << ext;
  EXPECT_TRUE(fs::exists(out / "bench_kernels.h"));
  EXPECT_TRUE(fs::exists(out / "kernel_math.h"));
  EXPECT_FALSE(fs::exists(out / "biped_kernels.h"));
  EXPECT_FALSE(fs::exists(out / "balance_left.cc"));
  EXPECT_NE(ReadText(out / "bench_kernels.h").find("kBenchKernelNames[] = {\"CoreLeft\", \"FullLeft\", \"CoreRight\", "
                                                  "\"FullRight\"}"),
            std::string::npos);
  EXPECT_EQ(Bipedgen("derive -q --bench-kernels --check --out " + out.string()).code, 0);
  // The product's check does not take the benchmark's folder for its own, nor the reverse.
  EXPECT_EQ(Bipedgen("derive -q --check --out " + out.string()).code, 4);
  EXPECT_EQ(Bipedgen("derive -q --bench-kernels --check --out " + (dir / "product").string()).code, 4);
  std::ofstream(out / "full_left.cc", std::ios::app) << "// edited by hand\n";
  r = Bipedgen("derive --bench-kernels --check --out " + out.string());
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("full_left.cc"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bipedgen derive --bench-kernels --out"), std::string::npos) << r.output;

  // Not into the product's folder (the default, or one with biped_kernels.h), not for another robot.
  r = Bipedgen("derive -q --bench-kernels");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--bench-kernels does not write into the product's kernel folder"), std::string::npos)
      << r.output;
  const std::string before = ReadText(dir / "product" / "kernel_math.h");
  r = Bipedgen("derive -q --bench-kernels --out " + (dir / "product").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "product" / "core_left.cc"));
  EXPECT_EQ(ReadText(dir / "product" / "kernel_math.h"), before);
  const std::string g1 = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/unitree_g1_12dof.urdf";
  r = Bipedgen("derive -q --bench-kernels --robot " + g1 + " --out " + (dir / "g1").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--bench-kernels is for the paper's robot"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "g1"));
  r = Bipedgen("derive -q --bench-kernels --scalar float --out " + (dir / "bench_float").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--bench-kernels are emitted in double"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bench_float"));
  r = Bipedgen("derive --help");
  EXPECT_NE(r.output.find("--bench-kernels"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// Another robot's kernels come as a CMake package in --out: written whole,
// checked with --check; without --out, or with --compare-paper (the paper's
// printed equations are the paper robot's), nothing is written.
TEST(Cli, DeriveARobotPackage) {
  const fs::path dir = TempDir("package");
  const std::string g1 = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/unitree_g1_12dof.urdf";
  const fs::path out = dir / "g1";
  CliRun r = Bipedgen("derive --robot " + g1 + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("CMake package bipedgen_g1_12dof_kernels"), std::string::npos) << r.output;
  for (const char* f : {"CMakeLists.txt", "bipedgen_g1_12dof_kernelsConfig.cmake", "biped_kernels.h", "balance_left.cc",
                        "balance_left.manifest.json", "leg_kinematics.h", "kernel_math.h"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* f : {"core_left.cc", "full_right.h"}) EXPECT_FALSE(fs::exists(out / f)) << f;  // the benchmark's
  EXPECT_NE(ReadText(out / "CMakeLists.txt").find("add_library(bipedgen_g1_12dof::kernels ALIAS"), std::string::npos);
  EXPECT_NE(ReadText(out / "biped_kernels.h").find("kParameterNames[kNumParameters] = {\"gZ\"}"),
            std::string::npos);
  EXPECT_EQ(Bipedgen("derive -q --check --robot " + g1 + " --out " + out.string()).code, 0);
  std::ofstream(out / "kernel_math.h", std::ios::app) << "// edited by hand\n";  // the shared header is checked too
  EXPECT_EQ(Bipedgen("derive -q --check --robot " + g1 + " --out " + out.string()).code, 4);
  std::ofstream(out / "balance_left.cc", std::ios::app) << "// edited by hand\n";
  EXPECT_EQ(Bipedgen("derive -q --check --robot " + g1 + " --out " + out.string()).code, 4);

  r = Bipedgen("derive -q --robot " + g1 + " --out " + (dir / "cmp").string() + " --compare-paper " +
               (dir / "cmp.md").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--compare-paper is for the paper's robot"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "cmp"));
  EXPECT_FALSE(fs::exists(dir / "cmp.md"));
  fs::remove_all(dir);
}

// --inertia rigid: the G1's kernels with its segments' tensors, a warning for
// each tensor taken as a point mass; the check knows the two apart. The
// paper's robot has no tensors, so its kernels are generated/'s.
TEST(Cli, DeriveWithRigidSegments) {
  const fs::path dir = TempDir("rigid");
  const std::string g1 = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/unitree_g1_12dof.urdf";
  const fs::path out = dir / "g1";
  CliRun r = Bipedgen("derive --inertia rigid --robot " + g1 + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: " + g1 + ": link 'left_ankle_pitch_link': inertia radius of gyration"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("link 'right_ankle_pitch_link'"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(out / "biped_kernels.h").find("Regenerate: bipedgen derive --robot <urdf> --inertia rigid\n"
                                                   "// Kernels for robot 'g1_12dof'"),
            std::string::npos);
  EXPECT_NE(ReadText(out / "joint_torques_left.h").find("rigid segments"), std::string::npos);
  EXPECT_EQ(Bipedgen("derive -q --inertia rigid --check --robot " + g1 + " --out " + out.string()).code, 0);
  r = Bipedgen("derive --check --robot " + g1 + " --out " + out.string());
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("differs:   balance_left.cc"), std::string::npos) << r.output;
  EXPECT_EQ(Bipedgen("derive -q --inertia rigid --check --out " + std::string(BIPEDGEN_SOURCE_DIR) + "/generated").code,
            0);
  r = Bipedgen("derive -q --inertia stiff --robot " + g1 + " --out " + (dir / "bad").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--inertia"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad"));
  fs::remove_all(dir);
}

// --scalar: float kernels into a folder of their own; a bad value, float into
// the shipped generated/, or float for a robot package exit 2 with nothing written.
TEST(Cli, DeriveScalarOption) {
  const fs::path dir = TempDir("scalar");
  const std::string urdf = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/trojnacki2011.urdf";
  CliRun r = Bipedgen("derive -q --robot " + urdf + " --scalar long --out " + (dir / "bad").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bipedgen: error: --scalar: unknown scalar type for the kernels: expected double or float, "
                          "got \"long\" (hint: bipedgen derive --scalar float --out <folder> for float kernels)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad"));

  r = bipedgen::test_support::Shell("cd " + bipedgen::test_support::Quote(dir.string()) + " && " +
                                    bipedgen::test_support::Quote(BIPEDGEN_EXE) + " derive -q --scalar float --robot " +
                                    urdf);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out: no output folder for the float kernels"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "generated"));

  const fs::path out = dir / "float";
  r = Bipedgen("derive -q --robot " + urdf + " --scalar float --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(ReadText(out / "biped_kernels.h").find("namespace bipedgen::kernels_float {"), std::string::npos);
  EXPECT_NE(ReadText(out / "balance_left.h").find("void BalanceLeft(const float* q,"), std::string::npos);
  EXPECT_NE(ReadText(out / "balance_left.manifest.json").find("\"scalar\": \"float\""), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "CMakeLists.txt"));  // the bipedgen::kernels target is double's
  EXPECT_EQ(Bipedgen("derive -q --check --robot " + urdf + " --scalar float --out " + out.string()).code, 0);
  EXPECT_EQ(Bipedgen("derive -q --check --robot " + urdf + " --out " + out.string()).code, 4);  // not double's

  const std::string g1 = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/unitree_g1_12dof.urdf";
  r = Bipedgen("derive -q --robot " + g1 + " --scalar float --out " + (dir / "g1").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--scalar: --scalar float is for the paper's robot"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "g1"));
  fs::remove_all(dir);
}

TEST(Cli, DeriveARobotPackageNeedsAnOutputFolder) {
  const fs::path dir = TempDir("package_out");
  const std::string g1 = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/unitree_g1_12dof.urdf";
  const CliRun r = bipedgen::test_support::Shell("cd " + bipedgen::test_support::Quote(dir.string()) + " && " +
                                                 bipedgen::test_support::Quote(BIPEDGEN_EXE) + " derive -q --robot " + g1);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out: no output folder for this robot's kernel package"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "generated"));
  fs::remove_all(dir);
}

}  // namespace
