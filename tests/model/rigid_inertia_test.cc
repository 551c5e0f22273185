// The rigid model's plausibility check of each leg segment's inertia tensor:
// what it keeps, what it takes as a point mass and why.
#include <gtest/gtest.h>

#include <string>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/rigid_inertia.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen::model {
namespace {

const std::string kRobots = std::string(BIPEDGEN_SOURCE_DIR) + "/robots/";

TEST(RigidInertia, KeepsEveryTensorOfTheIgus) {
  const RobotModel robot = LoadRobot(kRobots + "igus_op.urdf");
  const SegmentInertias s = RigidInertias(robot);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  for (int side = 0; side < 2; ++side)
    for (int r = 0; r < kJointsPerLeg; ++r)
      EXPECT_EQ(s.tensor[side][r], robot.legs[side].segments[r].inertia) << robot.legs[side].segments[r].link;
}

// The G1's ankle pitch links: 0.074 kg with 0.01 kg m^2 about every axis, a
// radius of gyration of 0.37 m on a link whose joints are 3 cm from its centre of
// mass (a placeholder tensor).
TEST(RigidInertia, TakesTheG1sPlaceholderTensorsAsPointMasses) {
  const RobotModel robot = LoadRobot(kRobots + "unitree_g1_12dof.urdf");
  const SegmentInertias s = RigidInertias(robot);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_NE(s.warnings[0].find("link 'left_ankle_pitch_link': inertia radius of gyration 0.3677 m beyond the "
                               "segment's reach"),
            std::string::npos)
      << s.warnings[0];
  EXPECT_NE(s.warnings[1].find("right_ankle_pitch_link"), std::string::npos) << s.warnings[1];
  const int ankle = static_cast<int>(JointRole::kAnklePitch);
  for (int side = 0; side < 2; ++side) {
    EXPECT_TRUE(s.tensor[side][ankle].isZero(0.0));
    EXPECT_FALSE(s.tensor[side][static_cast<int>(JointRole::kKnee)].isZero(0.0));
  }
  EXPECT_TRUE(s.any());
}

TEST(RigidInertia, ThePapersPointMassesHaveNone) {
  const SegmentInertias s = RigidInertias(LoadRobot(kRobots + "trojnacki2011.urdf"));
  EXPECT_FALSE(s.any());
  EXPECT_TRUE(s.warnings.empty());
}

// One segment's tensor replaced; the warning names why.
std::string WarningFor(const Eigen::Matrix3d& inertia) {
  RobotModel robot = LoadRobot(kRobots + "igus_op.urdf");
  PointMass& knee = robot.legs[0].segments[static_cast<int>(JointRole::kKnee)];
  knee.inertia = inertia;
  const SegmentInertias s = RigidInertias(robot);
  if (s.warnings.size() != 1) return "warnings: " + std::to_string(s.warnings.size());
  EXPECT_TRUE(s.tensor[0][static_cast<int>(JointRole::kKnee)].isZero(0.0));
  return s.warnings.front();
}

TEST(RigidInertia, RefusesWhatNoBodyHas) {
  EXPECT_NE(WarningFor(Eigen::Vector3d(1e-3, 1e-3, -1e-4).asDiagonal()).find("not positive definite"),
            std::string::npos);
  EXPECT_NE(WarningFor(Eigen::Vector3d(1e-3, 1e-3, 0.0).asDiagonal()).find("not positive definite"),
            std::string::npos);
  EXPECT_NE(WarningFor(Eigen::Vector3d(1e-4, 1e-4, 1e-3).asDiagonal()).find("exceeds the sum of the other two"),
            std::string::npos);
  EXPECT_NE(WarningFor(Eigen::Vector3d(1.0, 1.0, 1.0).asDiagonal()).find("radius of gyration"), std::string::npos);
  // A thin rod (I_z = 0 + rounding) and a sphere of the link's size pass.
  EXPECT_EQ(WarningFor(Eigen::Vector3d(1e-3, 1e-3, 2e-3).asDiagonal()), "warnings: 0");
  EXPECT_EQ(WarningFor(Eigen::Vector3d(5e-4, 5e-4, 5e-4).asDiagonal()), "warnings: 0");
}

TEST(RigidInertia, ParsesTheOptionAndNamesABadOne) {
  EXPECT_EQ(ParseInertiaModel("point", "--inertia"), InertiaModel::kPoint);
  EXPECT_EQ(ParseInertiaModel("rigid", "--inertia"), InertiaModel::kRigid);
  try {
    ParseInertiaModel("stiff", "--inertia");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parts().where, "--inertia");
    EXPECT_EQ(e.parts().got, "\"stiff\"");
  }
}

}  // namespace
}  // namespace bipedgen::model
