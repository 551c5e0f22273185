// Loading the shipped robot and the second test biped: every value against docs/model.md
// or the fixture, and the leg kinematics three ways (urdfdom's own tree, the loaded
// RobotModel, the chain of docs/model.md) at 1e-12.
#include <bipedgen/model/robot_loader.h>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <array>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

namespace bipedgen::model {
namespace {

constexpr double kTol = 1e-12;
const std::string kSourceDir = BIPEDGEN_SOURCE_DIR;
const std::string kDefaultUrdf = kSourceDir + "/robots/trojnacki2011.urdf";
const std::string kBipedBUrdf = kSourceDir + "/tests/fixtures/biped_b.urdf";

constexpr std::array<Side, 2> kSides = {Side::kLeft, Side::kRight};
constexpr double kDeg = std::numbers::pi / 180.0;

#define EXPECT_VEC_NEAR(actual, ex, ey, ez)               \
  do {                                                    \
    const Eigen::Vector3d actual_ = (actual);             \
    EXPECT_NEAR(actual_.x(), (ex), kTol) << #actual " x"; \
    EXPECT_NEAR(actual_.y(), (ey), kTol) << #actual " y"; \
    EXPECT_NEAR(actual_.z(), (ez), kTol) << #actual " z"; \
  } while (false)

const JointModel& J(const RobotModel& m, Side s, JointRole r) { return m.joint(s, r); }
const PointMass& Seg(const RobotModel& m, Side s, JointRole r) {
  return m.leg(s).segments[static_cast<int>(r)];
}

TEST(DefaultRolesPath, ReplacesTheUrdfExtension) {
  EXPECT_EQ(DefaultRolesPath("robots/trojnacki2011.urdf"), "robots/trojnacki2011.roles.json");
  EXPECT_EQ(DefaultRolesPath("/a/b.c.urdf"), "/a/b.c.roles.json");
  EXPECT_EQ(DefaultRolesPath("robot"), "robot.roles.json");
}

TEST(LoadRobot, Trojnacki2011MatchesModelMd) {
  const RobotModel m = LoadRobot(kDefaultUrdf);
  EXPECT_EQ(m.name, "trojnacki2011");
  EXPECT_EQ(m.urdf_path, kDefaultUrdf);
  EXPECT_EQ(m.roles_path, kSourceDir + "/robots/trojnacki2011.roles.json");

  // docs/model.md: d0, l1..l5, h6 [m].
  const double d0 = J(m, Side::kLeft, JointRole::kHipYaw).origin_xyz.y() -
                    J(m, Side::kRight, JointRole::kHipYaw).origin_xyz.y();
  EXPECT_NEAR(d0, 0.062, kTol);
  for (Side s : kSides) {
    SCOPED_TRACE(s == Side::kLeft ? "left" : "right");
    const double sigma = SideSign(s);
    const LegModel& leg = m.leg(s);
    EXPECT_EQ(leg.side, s);
    EXPECT_VEC_NEAR(J(m, s, JointRole::kHipYaw).origin_xyz, 0.0, sigma * 0.031, -0.025);  // l1
    EXPECT_VEC_NEAR(J(m, s, JointRole::kHipRoll).origin_xyz, 0.0, 0.0, 0.0);
    EXPECT_VEC_NEAR(J(m, s, JointRole::kHipPitch).origin_xyz, 0.0, 0.0, -0.025);    // l2
    EXPECT_VEC_NEAR(J(m, s, JointRole::kKnee).origin_xyz, 0.0, 0.0, -0.105);        // l3
    EXPECT_VEC_NEAR(J(m, s, JointRole::kAnklePitch).origin_xyz, 0.0, 0.0, -0.105);  // l4
    EXPECT_VEC_NEAR(J(m, s, JointRole::kAnkleRoll).origin_xyz, 0.0, 0.0, -0.025);   // l5
    EXPECT_VEC_NEAR(leg.foot.sole_center, 0.0, 0.0, -0.039);                        // h6

    const std::string p = s == Side::kLeft ? "L_" : "R_";
    const std::array<const char*, kJointsPerLeg> names = {"hip_yaw", "hip_roll",    "hip_pitch",
                                                          "knee",    "ankle_pitch", "ankle_roll"};
    const std::array<Axis, kJointsPerLeg> axes = {Axis::kZ, Axis::kX, Axis::kY,
                                                  Axis::kY, Axis::kY, Axis::kX};
    for (int i = 0; i < kJointsPerLeg; ++i) {
      const JointModel& j = leg.joints[i];
      EXPECT_EQ(j.name, p + names[i]);
      EXPECT_EQ(j.role, static_cast<JointRole>(i));
      EXPECT_EQ(j.axis, axes[i]);
      EXPECT_NEAR(j.velocity_limit, 200.0 * kDeg, kTol);
      EXPECT_LT(j.lower, j.upper);
    }
    EXPECT_EQ(J(m, s, JointRole::kKnee).lower, -0.1);
    EXPECT_EQ(J(m, s, JointRole::kKnee).upper, 2.2);

    // Segment masses (paper 3.3) and CoMs at the middle of what each spans.
    const std::array<double, kJointsPerLeg> masses = {0.096, 0.013, 0.171, 0.103, 0.092, 0.101};
    const std::array<double, kJointsPerLeg> com_z = {0.0,     -0.0125, -0.0525,
                                                     -0.0525, -0.0125, -0.0195};
    const std::array<const char*, kJointsPerLeg> links = {"hip_upper", "hip_lower", "thigh",
                                                          "shin",      "ankle",     "foot"};
    for (int i = 0; i < kJointsPerLeg; ++i) {
      EXPECT_EQ(leg.segments[i].link, p + links[i]);
      EXPECT_NEAR(leg.segments[i].mass, masses[i], kTol);
      EXPECT_VEC_NEAR(leg.segments[i].com, 0.0, 0.0, com_z[i]);
    }
    EXPECT_EQ(leg.foot.link, p + "foot");
    EXPECT_NEAR(leg.foot.length_x, 0.100, kTol);
    EXPECT_NEAR(leg.foot.width_y, 0.060, kTol);
  }
  EXPECT_EQ(m.body.link, "body");
  EXPECT_NEAR(m.body.mass, 0.363, kTol);
  EXPECT_VEC_NEAR(m.body.com, 0.0, 0.0, 0.0);
  EXPECT_NEAR(m.TotalMass(), 1.515, kTol);

  EXPECT_NEAR(m.spring.k_S, 300.0, kTol);
  EXPECT_NEAR(m.spring.h_min, 0.039, kTol);
  EXPECT_NEAR(m.spring.h_max, 0.049, kTol);
  EXPECT_NEAR(m.spring.k_S * (m.spring.h_max - m.spring.h_min), 3.0, kTol);  // R_min
  EXPECT_NEAR(m.drive_speed_limit, 200.0 * kDeg, kTol);
}

TEST(LoadRobot, ExplicitRolesPathGivesTheSameModel) {
  const RobotModel a = LoadRobot(kDefaultUrdf);
  const RobotModel b = LoadRobot(kDefaultUrdf, kSourceDir + "/robots/trojnacki2011.roles.json");
  EXPECT_EQ(a.roles_path, b.roles_path);
  EXPECT_EQ(a.TotalMass(), b.TotalMass());
  EXPECT_EQ(a.joint(Side::kRight, JointRole::kKnee).name,
            b.joint(Side::kRight, JointRole::kKnee).name);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Servo gains: scaled to each joint's URDF effort unless the role map gives them.
TEST(LoadRobot, ServoGainsFromTheEffortLimitOrTheRoleMap) {
  const RobotModel a = LoadRobot(kDefaultUrdf);
  for (const Side s : kSides)
    for (const JointModel& j : a.leg(s).joints) {
      EXPECT_EQ(j.effort_limit, 1.5) << j.name;
      EXPECT_DOUBLE_EQ(j.servo.kp, 1.5 / kServoFullEffortError) << j.name;
      EXPECT_DOUBLE_EQ(j.servo.kd, j.servo.kp * kServoDampingTime) << j.name;
    }
  std::string roles = ReadText(kSourceDir + "/robots/trojnacki2011.roles.json");
  const std::string key = "\"drive_speed_limit_deg_s\": 200.0";
  roles.replace(roles.find(key), key.size(), key + R"(, "servo": {"kp_Nm_rad": 42, "kd_Nm_s_rad": 0.5})");
  const RobotModel b = ParseRobot(ReadText(kDefaultUrdf), roles, "r.urdf", "r.roles.json");
  EXPECT_EQ(b.joint(Side::kRight, JointRole::kKnee).servo.kp, 42.0);
  EXPECT_EQ(b.joint(Side::kLeft, JointRole::kHipYaw).servo.kd, 0.5);
}

// The inertia tensor is kept, turned from the inertial frame into the link's.
TEST(LoadRobot, InertiaInTheLinksAxes) {
  std::string urdf = ReadText(kDefaultUrdf);
  const std::string body = R"(<origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.363"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)";
  ASSERT_NE(urdf.find(body), std::string::npos);
  // Principal moments 1, 2, 3 (x 1e-3) about axes turned 90 deg about z: x' = y, y' = -x.
  urdf.replace(urdf.find(body), body.size(), R"(<origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/>
      <mass value="0.363"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/>)");
  const RobotModel m =
      ParseRobot(urdf, ReadText(kSourceDir + "/robots/trojnacki2011.roles.json"), "r.urdf", "r.roles.json");
  EXPECT_NEAR(m.body.inertia(0, 0), 0.002, 1e-15);
  EXPECT_NEAR(m.body.inertia(1, 1), 0.001, 1e-15);
  EXPECT_NEAR(m.body.inertia(2, 2), 0.003, 1e-15);
  EXPECT_NEAR(m.body.inertia(0, 1), 0.0, 1e-15);
  EXPECT_TRUE(m.leg(Side::kLeft).segments[0].inertia.isZero());
}

// ParseRobot is LoadRobot without the files: the same model, named as told.
TEST(ParseRobot, GivesWhatLoadRobotGivesFromTheFiles) {
  for (const std::string& urdf : {kDefaultUrdf, kBipedBUrdf}) {
    const RobotModel a = LoadRobot(urdf);
    const RobotModel b =
        ParseRobot(ReadText(urdf), ReadText(DefaultRolesPath(urdf)), "r.urdf", "r.roles.json");
    EXPECT_EQ(b.urdf_path, "r.urdf");
    EXPECT_EQ(b.roles_path, "r.roles.json");
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.body.link, b.body.link);
    EXPECT_EQ(a.body.mass, b.body.mass);
    for (const Side s : kSides) {
      for (int i = 0; i < kJointsPerLeg; ++i) {
        const JointModel &ja = a.leg(s).joints[i], &jb = b.leg(s).joints[i];
        EXPECT_EQ(ja.name, jb.name);
        EXPECT_EQ(ja.origin_xyz, jb.origin_xyz) << ja.name;
        EXPECT_EQ(ja.lower, jb.lower) << ja.name;
        EXPECT_EQ(ja.upper, jb.upper) << ja.name;
        EXPECT_EQ(ja.velocity_limit, jb.velocity_limit) << ja.name;
        EXPECT_EQ(a.leg(s).segments[i].mass, b.leg(s).segments[i].mass) << ja.name;
        EXPECT_EQ(a.leg(s).segments[i].com, b.leg(s).segments[i].com) << ja.name;
      }
      EXPECT_EQ(a.leg(s).foot.sole_center, b.leg(s).foot.sole_center);
      EXPECT_EQ(a.leg(s).foot.length_x, b.leg(s).foot.length_x);
      EXPECT_EQ(a.leg(s).foot.width_y, b.leg(s).foot.width_y);
    }
    EXPECT_EQ(a.spring.k_S, b.spring.k_S);
    EXPECT_EQ(a.spring.h_min, b.spring.h_min);
    EXPECT_EQ(a.spring.h_max, b.spring.h_max);
    EXPECT_EQ(a.drive_speed_limit, b.drive_speed_limit);
  }
}

TEST(LoadRobot, BipedB) {
  const RobotModel m = LoadRobot(kBipedBUrdf);
  EXPECT_EQ(m.name, "biped_b");
  EXPECT_EQ(m.body.link, "trunk");
  EXPECT_NEAR(m.body.mass, 0.6, kTol);
  EXPECT_VEC_NEAR(m.body.com, 0.01, 0.0, 0.05);
  EXPECT_NEAR(m.TotalMass(), 2.4, kTol);

  const double d0 = J(m, Side::kLeft, JointRole::kHipYaw).origin_xyz.y() -
                    J(m, Side::kRight, JointRole::kHipYaw).origin_xyz.y();
  EXPECT_NEAR(d0, 0.09, kTol);
  for (Side s : kSides) {
    SCOPED_TRACE(s == Side::kLeft ? "left" : "right");
    const double sigma = SideSign(s);
    EXPECT_EQ(J(m, s, JointRole::kKnee).name, s == Side::kLeft ? "l_knee_joint" : "r_knee_joint");
    EXPECT_VEC_NEAR(J(m, s, JointRole::kHipYaw).origin_xyz, 0.0, sigma * 0.045, -0.03);
    EXPECT_VEC_NEAR(J(m, s, JointRole::kHipPitch).origin_xyz, 0.005, 0.0, -0.02);
    EXPECT_VEC_NEAR(J(m, s, JointRole::kKnee).origin_xyz, 0.004, 0.0, -0.14);
    EXPECT_VEC_NEAR(J(m, s, JointRole::kAnklePitch).origin_xyz, -0.003, 0.0, -0.13);
    EXPECT_VEC_NEAR(J(m, s, JointRole::kAnkleRoll).origin_xyz, 0.002, 0.0, -0.03);
    EXPECT_NEAR(Seg(m, s, JointRole::kHipPitch).mass, 0.28, kTol);
    EXPECT_VEC_NEAR(Seg(m, s, JointRole::kHipPitch).com, 0.003, sigma * 0.002, -0.06);
    EXPECT_EQ(m.leg(s).foot.link, s == Side::kLeft ? "l_foot" : "r_foot");
    EXPECT_NEAR(m.leg(s).foot.length_x, 0.12, kTol);
    EXPECT_NEAR(m.leg(s).foot.width_y, 0.07, kTol);
    EXPECT_VEC_NEAR(m.leg(s).foot.sole_center, 0.0, 0.0, -0.045);  // h6
    EXPECT_NEAR(J(m, s, JointRole::kKnee).lower, -0.05, kTol);
    EXPECT_NEAR(J(m, s, JointRole::kKnee).upper, 2.3, kTol);
    EXPECT_NEAR(J(m, s, JointRole::kKnee).velocity_limit, 250.0 * kDeg, kTol);
  }
  EXPECT_NEAR(m.spring.k_S, 400.0, kTol);
  EXPECT_NEAR(m.spring.h_min, 0.045, kTol);
  EXPECT_NEAR(m.spring.h_max, 0.057, kTol);
  EXPECT_NEAR(m.drive_speed_limit, 250.0 * kDeg, kTol);
}

// --- kinematics three ways -------------------------------------------------

using Q = std::array<double, kJointsPerLeg>;  // th1..th6 of one leg
using Pose = Eigen::Isometry3d;

Pose Rot(const Eigen::Vector3d& axis, double angle) {
  return Pose(Eigen::AngleAxisd(angle, axis.normalized()));
}
Pose Trans(double x, double y, double z) { return Pose(Eigen::Translation3d(x, y, z)); }

// 1. urdfdom's tree, walked from the foot link up to the body link with its own poses.
Pose UrdfFootPose(const urdf::ModelInterface& urdf, const std::string& foot_link,
                  const std::string& body_link, const std::map<std::string, double>& q) {
  Pose t = Pose::Identity();
  for (urdf::LinkConstSharedPtr link = urdf.getLink(foot_link); link->name != body_link;
       link = link->getParent()) {
    const urdf::Joint& j = *link->parent_joint;
    const urdf::Pose& o = j.parent_to_joint_origin_transform;
    const Pose origin = Trans(o.position.x, o.position.y, o.position.z) *
                        Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);
    t = origin * Rot({j.axis.x, j.axis.y, j.axis.z}, q.at(j.name)) * t;
  }
  return t;
}

// 2. The loaded RobotModel: origin then rotation about the role's axis, joint by joint.
Pose ModelFootPose(const LegModel& leg, const Q& q) {
  Pose t = Pose::Identity();
  for (int i = 0; i < kJointsPerLeg; ++i) {
    const JointModel& j = leg.joints[i];
    const Eigen::Vector3d axis = j.axis == Axis::kX   ? Eigen::Vector3d::UnitX()
                                 : j.axis == Axis::kY ? Eigen::Vector3d::UnitY()
                                                      : Eigen::Vector3d::UnitZ();
    t = t * Pose(Eigen::Translation3d(j.origin_xyz)) * Rot(axis, q[i]);
  }
  return t;
}

// 3. The chain of docs/model.md with its lengths, to F and on to S.
Pose ModelMdF(Side s, const Q& q) {
  const double d0 = 0.062, l1 = 0.025, l2 = 0.025, l3 = 0.105, l4 = 0.105, l5 = 0.025;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  return Trans(0, SideSign(s) * d0 / 2, -l1) * Rot(z, q[0]) * Rot(x, q[1]) * Trans(0, 0, -l2) *
         Rot(y, q[2]) * Trans(0, 0, -l3) * Rot(y, q[3]) * Trans(0, 0, -l4) * Rot(y, q[4]) *
         Trans(0, 0, -l5);
}

const std::array<Q, 4> kConfigurations = {{
    {0, 0, 0, 0, 0, 0},
    {0.1, -0.2, 0.3, 0.4, -0.5, 0.2},
    {-0.45, 0.35, -1.2, 1.9, 1.1, -0.4},
    {0.3, 0.05, 0.7, 0.0, -0.7, -0.05},
}};

std::map<std::string, double> ByName(const LegModel& leg, const Q& q) {
  std::map<std::string, double> byname;
  for (int i = 0; i < kJointsPerLeg; ++i) byname[leg.joints[i].name] = q[i];
  return byname;
}

void ExpectPointsNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const char* what) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), kTol)
      << what << ": " << a.transpose() << " vs " << b.transpose();
}

TEST(LegKinematics, Trojnacki2011ThreeWays) {
  const RobotModel m = LoadRobot(kDefaultUrdf);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(kDefaultUrdf);
  ASSERT_TRUE(urdf);
  for (Side s : kSides) {
    const LegModel& leg = m.leg(s);
    for (const Q& q : kConfigurations) {
      const Pose urdf_foot = UrdfFootPose(*urdf, leg.foot.link, m.body.link, ByName(leg, q));
      const Pose model_foot = ModelFootPose(leg, q);
      const Pose md_f = ModelMdF(s, q);
      ExpectPointsNear(urdf_foot.translation(), model_foot.translation(), "F urdfdom vs model");
      ExpectPointsNear(model_foot.translation(), md_f.translation(), "F model vs docs/model.md");
      // S = T_F Rx(th6) Trans(0,0,-h6) (docs/model.md), h6 = 0.039.
      const Eigen::Vector3d md_s =
          md_f * Rot(Eigen::Vector3d::UnitX(), q[5]) * Eigen::Vector3d(0, 0, -0.039);
      ExpectPointsNear(model_foot * leg.foot.sole_center, md_s, "S model vs docs/model.md");
    }
  }
}

TEST(LegKinematics, BipedBUrdfdomAgreesWithModel) {
  const RobotModel m = LoadRobot(kBipedBUrdf);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(kBipedBUrdf);
  ASSERT_TRUE(urdf);
  for (Side s : kSides) {
    const LegModel& leg = m.leg(s);
    for (const Q& q : kConfigurations) {
      const Pose urdf_foot = UrdfFootPose(*urdf, leg.foot.link, m.body.link, ByName(leg, q));
      const Pose model_foot = ModelFootPose(leg, q);
      ExpectPointsNear(urdf_foot.translation(), model_foot.translation(), "F");
      EXPECT_TRUE(urdf_foot.linear().isApprox(model_foot.linear(), kTol));
    }
    // At zero angles F is the sum of the joint offsets.
    ExpectPointsNear(ModelFootPose(leg, kConfigurations[0]).translation(),
                     Eigen::Vector3d(0.008, SideSign(s) * 0.045, -0.35), "F at zero");
  }
}

}  // namespace
}  // namespace bipedgen::model
