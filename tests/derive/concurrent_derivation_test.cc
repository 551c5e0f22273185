// Two derivations at once: the paper's robot's kernels derived on two threads,
// each in its own symbolic::Graph (derive::GenerateKernels makes one), emit the
// same text as a derivation alone.
#include <gtest/gtest.h>

#include <string>
#include <thread>

#include <bipedgen/derive/generate.h>
#include <bipedgen/derive/symbolic/graph.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen::derive {
namespace {

TEST(ConcurrentDerivation, TwoThreadsEmitWhatOneThreadEmits) {
  const model::RobotModel robot = model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/trojnacki2011.urdf");
  const std::size_t live_before = symbolic::LiveGraphBytes();
  const Generated alone = GenerateKernels(robot);
  EXPECT_EQ(symbolic::LiveGraphBytes(), live_before) << "the derivation's graph was not freed";
  ASSERT_FALSE(alone.files.empty());

  Generated both[2];
  std::thread t0([&] { both[0] = GenerateKernels(robot); });
  std::thread t1([&] { both[1] = GenerateKernels(robot); });
  t0.join();
  t1.join();
  for (const Generated& g : both) {
    ASSERT_EQ(g.files.size(), alone.files.size());
    for (std::size_t i = 0; i < g.files.size(); ++i) {
      EXPECT_EQ(g.files[i].path, alone.files[i].path);
      EXPECT_TRUE(g.files[i].content == alone.files[i].content) << g.files[i].path << " differs";
    }
  }
  EXPECT_EQ(symbolic::LiveGraphBytes(), live_before);
}

}  // namespace
}  // namespace bipedgen::derive
