// The derive tool is deterministic and generated/ is what it gives today.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <bipedgen/derive/generate.h>
#include <bipedgen/model/robot_loader.h>
#include "tests/kernels/kernel_harness.h"

namespace bipedgen::kernels_test {
namespace {

void ExpectIdentical(const derive::Generated& a, const derive::Generated& b, const std::string& robot) {
  ASSERT_EQ(a.files.size(), b.files.size()) << robot;
  for (std::size_t i = 0; i < a.files.size(); ++i) {
    EXPECT_EQ(a.files[i].path, b.files[i].path) << robot;
    EXPECT_TRUE(a.files[i].content == b.files[i].content) << robot << ": " << a.files[i].path << " differs between two derivations";
  }
}

TEST(Freshness, DerivingTwiceGivesTheSameBytes) {
  const model::RobotModel robot = model::LoadRobot(SourcePath("robots/trojnacki2011.urdf"));
  const derive::Generated first = derive::GenerateKernels(robot);
  const derive::Generated second = derive::GenerateKernels(robot);
  EXPECT_FALSE(first.files.empty());
  ExpectIdentical(first, second, "trojnacki2011");
  // The benchmark's kernels (bench/ emits them into its build tree) too.
  const derive::Generated bench = derive::GenerateKernels(robot, derive::KernelSet::kBench);
  EXPECT_EQ(bench.kernels.size(), 4u);
  ExpectIdentical(bench, derive::GenerateKernels(robot, derive::KernelSet::kBench), "trojnacki2011, bench");
  // They are double only: bench_kernels.h takes its parameters from the double biped_kernels.h.
  EXPECT_THROW(derive::GenerateKernels(robot, derive::KernelSet::kBench, symbolic::ScalarType::kFloat),
               std::invalid_argument);
}

TEST(Freshness, SecondRobotDerivesDeterministically) {
  const model::RobotModel robot = model::LoadRobot(SourcePath("tests/fixtures/biped_b.urdf"));
  const derive::Generated first = derive::GenerateKernels(robot);
  const derive::Generated second = derive::GenerateKernels(robot);
  ExpectIdentical(first, second, "biped_b");
  EXPECT_EQ(first.kernels.size(), 12u);
  // Its defaults differ, so its umbrella header does; the folder is not the default's.
  const derive::Generated def = derive::GenerateKernels(model::LoadRobot(SourcePath("robots/trojnacki2011.urdf")));
  EXPECT_TRUE(derive::CompareWithFolder(first, SourcePath("generated")).stale());
  ASSERT_EQ(first.files.size(), def.files.size());
}

TEST(Freshness, GeneratedFolderIsUpToDate) {
  const model::RobotModel robot = model::LoadRobot(SourcePath("robots/trojnacki2011.urdf"));
  const derive::Staleness s = derive::CompareWithFolder(derive::GenerateKernels(robot), SourcePath("generated"));
  for (const std::string& f : s.missing) ADD_FAILURE() << "missing in generated/: " << f;
  for (const std::string& f : s.differing) ADD_FAILURE() << "differs from the derivation: generated/" << f;
  for (const std::string& f : s.extra) ADD_FAILURE() << "not made by the derivation: generated/" << f;
  EXPECT_FALSE(s.stale()) << "hint: run 'bipedgen derive --out generated'";
}

}  // namespace
}  // namespace bipedgen::kernels_test
