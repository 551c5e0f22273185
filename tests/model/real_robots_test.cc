// The loader on what real small humanoids' URDFs hold: links outside the legs,
// soles from the role map or several boxes, rotated frames, reversed and tilted
// axes, the roles in another order, continuous joints, legs that are not mirror
// images. Each property is checked against a value computed here another way.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/robot_kinematics.h>
#include <bipedgen/model/robot_loader.h>

#include "tests/support/thrown_what.h"

namespace bipedgen::model {
namespace {

using testing::HasSubstr;
constexpr double kTol = 1e-12;
const std::string kSourceDir = BIPEDGEN_SOURCE_DIR;
const std::string kPaper = kSourceDir + "/robots/trojnacki2011";
const std::string kIgus = kSourceDir + "/robots/igus_op";
const std::string kG1 = kSourceDir + "/robots/unitree_g1_12dof";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The text with the first `from` after `anchor` replaced (the test fails if absent).
std::string Edit(std::string text, const std::string& anchor, const std::string& from, const std::string& to) {
  const std::size_t a = text.find(anchor);
  const std::size_t at = a == std::string::npos ? a : text.find(from, a);
  EXPECT_NE(at, std::string::npos) << "fixture drifted: " << anchor << " / " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

RobotModel Parse(const std::string& urdf, const std::string& roles) {
  return ParseRobot(urdf, roles, "robot.urdf", "robot.roles.json");
}

const std::string kPaperUrdf = ReadText(kPaper + ".urdf");
const std::string kPaperRoles = ReadText(kPaper + ".roles.json");

double SumOfUrdfMasses(const std::string& path) {
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDFFile(path);
  double m = 0.0;
  for (const auto& [name, link] : u->links_)
    if (link->inertial) m += link->inertial->mass;
  return m;
}

Eigen::Vector3d LeftF(const RobotModel& m, const LegAngles& q) { return LegForward(m.leg(Side::kLeft), q).F; }

using test_support::ThrownWhat;

TEST(RealRobots, IgusOpLumpsArmsAndHeadIntoTheTrunk) {
  const RobotModel m = LoadRobot(kIgus + ".urdf");
  // Every URDF mass is in the model, whatever link it is on.
  EXPECT_NEAR(m.TotalMass(), SumOfUrdfMasses(kIgus + ".urdf"), kTol);
  EXPECT_EQ(m.body_links.front(), "trunk_link");
  EXPECT_THAT(m.body_links, testing::Contains("head_link"));
  EXPECT_THAT(m.body_links, testing::Contains("left_lower_arm_link"));
  EXPECT_THAT(m.body_links, testing::Not(testing::Contains("left_foot_link")));
  EXPECT_GT(m.body.mass, urdf::parseURDFFile(kIgus + ".urdf")->getLink("trunk_link")->inertial->mass);
  // Intersecting axes: the left hip roll and pitch meet (origin 0 0 0), and load.
  EXPECT_EQ(m.joint(Side::kLeft, JointRole::kHipPitch).origin_xyz, Eigen::Vector3d::Zero());
  // Continuous joints take the role map's limits.
  EXPECT_NEAR(m.joint(Side::kLeft, JointRole::kKnee).upper, std::numbers::pi, kTol);
  // The paper's layout, but legs that are not mirror images: the kernels refuse, naming it.
  EXPECT_FALSE(PaperLayoutDifference(m));
  EXPECT_THAT(ThrownWhat([&] { PaperParameters(m); }), HasSubstr("the legs are not mirror images"));
  // The sole is the added box: 0.21 x 0.13 m, its lower face at the foot plane link (z = -0.039).
  EXPECT_NEAR(m.leg(Side::kLeft).foot.length_x, 0.21, kTol);
  EXPECT_NEAR(m.leg(Side::kLeft).foot.width_y, 0.13, kTol);
  EXPECT_NEAR(m.leg(Side::kRight).foot.sole_center.z(), -0.039, kTol);
}

// The igus URDF gives no effort limits: its servos are scaled to the robot's
// weight at the leg's reach (the first joint to the sole at the zero pose, by
// the model's forward kinematics), 6.46 kg at about 0.45 m, not a fixed gain
// that sags a 6.5 kg robot by degrees. The G1's joints keep their efforts'.
TEST(RealRobots, ServosWithoutAnEffortLimitAreScaledToTheRobotsWeight) {
  const RobotModel igus = LoadRobot(kIgus + ".urdf");
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const LegModel& leg = igus.leg(side);
    const Eigen::Vector3d hip = leg.joints[static_cast<int>(leg.chain[0])].origin_xyz;
    const double reach = (LegForward(leg, LegAngles{}).S - hip).norm();
    EXPECT_GT(reach, 0.3);
    for (const JointModel& j : leg.joints) {
      EXPECT_EQ(j.effort_limit, 0.0) << j.name;
      EXPECT_NEAR(j.servo.kp, igus.TotalMass() * 9.81 * reach / kServoFullEffortError, 1e-9) << j.name;
      EXPECT_NEAR(j.servo.kd, j.servo.kp * kServoDampingTime, 1e-12) << j.name;
    }
  }
  const RobotModel g1 = LoadRobot(kG1 + ".urdf");
  for (const JointModel& j : g1.leg(Side::kLeft).joints) {
    ASSERT_GT(j.effort_limit, 0.0) << j.name;
    EXPECT_DOUBLE_EQ(j.servo.kp, j.effort_limit / kServoFullEffortError) << j.name;
  }
}

TEST(RealRobots, UnitreeG1ChainsPitchRollYawWithTiltedAxes) {
  const RobotModel m = LoadRobot(kG1 + ".urdf");
  EXPECT_NEAR(m.TotalMass(), SumOfUrdfMasses(kG1 + ".urdf"), kTol);
  const std::array<JointRole, kJointsPerLeg> g1_order = {JointRole::kHipPitch, JointRole::kHipRoll,
                                                         JointRole::kHipYaw,   JointRole::kKnee,
                                                         JointRole::kAnklePitch, JointRole::kAnkleRoll};
  for (const LegModel& leg : m.legs) EXPECT_EQ(leg.chain, g1_order);
  // The hip roll joint's origin turns it by -0.1749 rad about y; the knee's turns it back.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-0.1749, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((m.joint(Side::kLeft, JointRole::kHipRoll).axis_vector - tilt * Eigen::Vector3d::UnitX()).norm(), kTol);
  EXPECT_LT((m.joint(Side::kLeft, JointRole::kHipYaw).axis_vector - tilt * Eigen::Vector3d::UnitZ()).norm(), kTol);
  EXPECT_LT((m.joint(Side::kLeft, JointRole::kKnee).axis_vector - Eigen::Vector3d::UnitY()).norm(), kTol);
  const std::optional<LayoutDifference> d = PaperLayoutDifference(m);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->joint, "left_hip_pitch_joint");
  EXPECT_THAT(ThrownWhat([&] { PaperParameters(m); }), HasSubstr("the robot has not the paper's joint layout"));
  // The sole box replacing the contact spheres: 0.17 x 0.05 m at z = -0.035.
  EXPECT_NEAR(m.leg(Side::kRight).foot.length_x, 0.17, kTol);
  EXPECT_NEAR(m.leg(Side::kRight).foot.sole_center.z(), -0.035, kTol);
}

// A reversed axis turns the other way: F at +a about -y is F at -a about +y.
TEST(LoaderGeneral, ReversedAxisIsKeptWithItsSign) {
  const RobotModel plain = Parse(kPaperUrdf, kPaperRoles);
  const RobotModel reversed =
      Parse(Edit(kPaperUrdf, "<joint name=\"L_knee\"", "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 -1 0\"/>"), kPaperRoles);
  EXPECT_EQ(reversed.joint(Side::kLeft, JointRole::kKnee).axis_vector, Eigen::Vector3d(0, -1, 0));
  const LegAngles q = {0.1, -0.2, 0.3, 0.7, -0.5, 0.2};
  LegAngles flipped = q;
  flipped[static_cast<int>(JointRole::kKnee)] = -q[static_cast<int>(JointRole::kKnee)];
  EXPECT_LT((LeftF(reversed, q) - LeftF(plain, flipped)).norm(), kTol);
  EXPECT_GT((LeftF(reversed, q) - LeftF(plain, q)).norm(), 1e-3);  // the check can fail
  ASSERT_TRUE(PaperLayoutDifference(reversed));
  EXPECT_EQ(PaperLayoutDifference(reversed)->joint, "L_knee");
}

// The roles by function in any order: hip pitch and knee swapped in the role map.
TEST(LoaderGeneral, RolesInAnyOrderAlongTheLeg) {
  const RobotModel plain = Parse(kPaperUrdf, kPaperRoles);
  std::string roles = Edit(kPaperRoles, "", "\"hip_pitch\": \"L_hip_pitch\"", "\"hip_pitch\": \"L_knee\"");
  roles = Edit(roles, "", "\"knee\": \"L_knee\"", "\"knee\": \"L_hip_pitch\"");
  const RobotModel swapped = Parse(kPaperUrdf, roles);
  EXPECT_EQ(swapped.leg(Side::kLeft).chain[2], JointRole::kKnee);
  EXPECT_EQ(swapped.leg(Side::kLeft).chain[3], JointRole::kHipPitch);
  const LegAngles q = {0.1, -0.2, 0.3, 0.7, -0.5, 0.2};
  const LegAngles qs = {0.1, -0.2, 0.7, 0.3, -0.5, 0.2};  // the same joints' angles under their new roles
  EXPECT_LT((LeftF(swapped, qs) - LeftF(plain, q)).norm(), kTol);
  EXPECT_GT((LeftF(swapped, q) - LeftF(plain, q)).norm(), 1e-3);
  ASSERT_TRUE(PaperLayoutDifference(swapped));
}

// Origin rotations are folded into the frames: F as urdfdom's own tree gives it. The
// hip roll's origin tilts the leg below it (its pitch axes by about 29 deg); the ankle
// roll's turns the foot back level, so its box is the sole.
TEST(LoaderGeneral, OriginRpyFoldedIntoTheFrames) {
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  const Eigen::Vector3d back = tilt.transpose().eulerAngles(2, 1, 0);  // yaw, pitch, roll
  std::string urdf_text = Edit(kPaperUrdf, "<joint name=\"L_hip_roll\"", "rpy=\"0 0 0\"", "rpy=\"0.3 -0.2 0.4\"");
  char rpy[200];
  std::snprintf(rpy, sizeof rpy, "rpy=\"%.17g %.17g %.17g\"", back[2], back[1], back[0]);
  urdf_text = Edit(urdf_text, "<joint name=\"L_ankle_roll\"", "rpy=\"0 0 0\"", rpy);
  const RobotModel m = Parse(urdf_text, kPaperRoles);
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(urdf_text);
  std::mt19937 rng(3);
  for (int n = 0; n < 20; ++n) {
    LegAngles q;
    for (double& a : q) a = std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (urdf::LinkConstSharedPtr link = u->getLink("L_foot"); link->name != "body"; link = link->getParent()) {
      const urdf::Joint& j = *link->parent_joint;
      const urdf::Pose& o = j.parent_to_joint_origin_transform;
      int role = 0;
      while (m.leg(Side::kLeft).joints[role].name != j.name) ++role;
      t = Eigen::Translation3d(o.position.x, o.position.y, o.position.z) *
          Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z) *
          Eigen::AngleAxisd(q[role], Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z)) * t;
    }
    EXPECT_LT((LeftF(m, q) - t.translation()).norm(), kTol);
  }
  EXPECT_TRUE(PaperLayoutDifference(m));  // the pitch axes are off +y
  EXPECT_LT((m.leg(Side::kLeft).foot.sole_center - Parse(kPaperUrdf, kPaperRoles).leg(Side::kLeft).foot.sole_center)
                .norm(),
            kTol);
}

// A battery fixed to the body and a head on a movable neck, at the role map's pose.
TEST(LoaderGeneral, LinksOutsideTheLegsLumpedAtTheirPose) {
  const std::string extra =
      "<link name=\"battery\"><inertial><origin xyz=\"0.01 0 0.05\"/><mass value=\"0.2\"/>"
      "<inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.001\"/></inertial></link>"
      "<joint name=\"battery_mount\" type=\"fixed\"><parent link=\"body\"/><child link=\"battery\"/></joint>"
      "<link name=\"head\"><inertial><origin xyz=\"0.02 0 0\"/><mass value=\"0.1\"/>"
      "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>"
      "<joint name=\"neck\" type=\"revolute\"><origin xyz=\"0 0 0.1\"/><parent link=\"body\"/><child link=\"head\"/>"
      "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>";
  const std::string urdf_text = Edit(kPaperUrdf, "", "</robot>", extra);
  const double a = 0.5;
  const RobotModel m = Parse(urdf_text, Edit(kPaperRoles, "", "\"drive_speed_limit_deg_s\": 200.0",
                                             "\"drive_speed_limit_deg_s\": 200.0, \"pose\": {\"neck\": 0.5}"));
  const RobotModel plain = Parse(kPaperUrdf, kPaperRoles);
  const double m0 = plain.body.mass;
  const Eigen::Vector3d head(0.02 * std::cos(a), 0.02 * std::sin(a), 0.1);
  const Eigen::Vector3d com = (m0 * plain.body.com + 0.2 * Eigen::Vector3d(0.01, 0, 0.05) + 0.1 * head) / (m0 + 0.3);
  EXPECT_NEAR(m.body.mass, m0 + 0.3, kTol);
  EXPECT_LT((m.body.com - com).norm(), kTol);
  // Parallel axes: the battery's own 0.001 plus each mass's offset from the whole's centre.
  Eigen::Matrix3d inertia = 0.001 * Eigen::Matrix3d::Identity();
  for (const auto& [mass, at] : {std::pair{m0, plain.body.com}, std::pair{0.2, Eigen::Vector3d(0.01, 0, 0.05)},
                                 std::pair{0.1, head}}) {
    const Eigen::Vector3d d = at - com;
    inertia += mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  EXPECT_LT((m.body.inertia - inertia).cwiseAbs().maxCoeff(), kTol);
  EXPECT_THAT(m.body_links, testing::UnorderedElementsAre("body", "battery", "head"));
}

TEST(LoaderGeneral, SoleFromTheRoleMapOrALinkMarkingIt) {
  const std::string roles = Edit(kPaperRoles, "", "\"foot_link\": \"L_foot\"",
                                 "\"foot_link\": \"L_foot\", \"sole\": {\"length_m\": 0.12, \"width_m\": 0.07, "
                                 "\"center_m\": [0.01, 0.002, -0.04]}");
  const FootModel f = Parse(kPaperUrdf, roles).leg(Side::kLeft).foot;
  EXPECT_EQ(f.sole_center, Eigen::Vector3d(0.01, 0.002, -0.04));
  EXPECT_EQ(f.length_x, 0.12);
  EXPECT_EQ(f.width_y, 0.07);
  const std::string urdf_text = Edit(kPaperUrdf, "", "</robot>",
                                     "<link name=\"L_sole\"/><joint name=\"L_sole_mark\" type=\"fixed\">"
                                     "<origin xyz=\"0.005 0 -0.041\"/><parent link=\"L_foot\"/>"
                                     "<child link=\"L_sole\"/></joint></robot>");
  const FootModel g = Parse(urdf_text, Edit(kPaperRoles, "", "\"foot_link\": \"L_foot\"",
                                            "\"foot_link\": \"L_foot\", \"sole\": {\"length_m\": 0.12, "
                                            "\"width_m\": 0.07, \"link\": \"L_sole\"}"))
                          .leg(Side::kLeft)
                          .foot;
  EXPECT_LT((g.sole_center - Eigen::Vector3d(0.005, 0, -0.041)).norm(), kTol);
}

// A heel box beside the sole box: the sole is the rectangle around both lower faces.
TEST(LoaderGeneral, SeveralBoxesGiveTheRectangleAroundThem) {
  const std::string urdf_text =
      Edit(kPaperUrdf, "<link name=\"L_foot\">", "<collision>",
           "<collision><origin xyz=\"-0.06 0 -0.037\"/><geometry><box size=\"0.04 0.05 0.004\"/></geometry>"
           "</collision><collision>");
  const FootModel f = Parse(urdf_text, kPaperRoles).leg(Side::kLeft).foot;
  EXPECT_NEAR(f.length_x, 0.05 + 0.08, kTol);  // from x = -0.08 (heel) to +0.05 (toe)
  EXPECT_NEAR(f.width_y, 0.06, kTol);
  EXPECT_NEAR(f.sole_center.x(), (-0.08 + 0.05) / 2, kTol);
  EXPECT_NEAR(f.sole_center.z(), -0.039, kTol);
}

// A foot frame turned 90 deg about x: the box's y is now vertical, its thickness.
TEST(LoaderGeneral, RotatedFootFrameNeverReadsTheThicknessAsALength) {
  std::string urdf_text = Edit(kPaperUrdf, "<joint name=\"L_ankle_roll\"", "rpy=\"0 0 0\"",
                               "rpy=\"1.5707963267948966 0 0\"");
  urdf_text = Edit(urdf_text, "<link name=\"L_foot\">", "<origin xyz=\"0 0 -0.037\" rpy=\"0 0 0\"/>",
                   "<origin xyz=\"0 -0.037 0\" rpy=\"0 0 0\"/>");
  urdf_text = Edit(urdf_text, "<link name=\"L_foot\">", "<box size=\"0.1 0.06 0.004\"/>",
                   "<box size=\"0.1 0.004 0.06\"/>");
  const FootModel plain = Parse(kPaperUrdf, kPaperRoles).leg(Side::kLeft).foot;
  const FootModel turned = Parse(urdf_text, kPaperRoles).leg(Side::kLeft).foot;
  EXPECT_NEAR(turned.length_x, plain.length_x, kTol);
  EXPECT_NEAR(turned.width_y, plain.width_y, kTol);
  EXPECT_LT((turned.sole_center - plain.sole_center).norm(), kTol);
}

TEST(LoaderGeneral, ContinuousJointWithRoleMapLimits) {
  const std::string urdf_text = Edit(kPaperUrdf, "<joint name=\"L_knee\"", "type=\"revolute\"", "type=\"continuous\"");
  const RobotModel m = Parse(urdf_text, Edit(kPaperRoles, "", "\"drive_speed_limit_deg_s\": 200.0",
                                             "\"drive_speed_limit_deg_s\": 200.0, \"limits\": {\"L_knee\": "
                                             "{\"lower\": -0.2, \"upper\": 2.5, \"velocity\": 4, \"effort\": 2}}"));
  const JointModel& k = m.joint(Side::kLeft, JointRole::kKnee);
  EXPECT_EQ(k.lower, -0.2);
  EXPECT_EQ(k.upper, 2.5);
  EXPECT_EQ(k.velocity_limit, 4.0);
  EXPECT_EQ(k.effort_limit, 2.0);
}

}  // namespace
}  // namespace bipedgen::model
