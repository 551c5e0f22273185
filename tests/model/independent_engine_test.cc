// The loaded model against an independent reading of the same URDF: MuJoCo's
// own URDF import (its parser, its frames, its fusing of fixed links) gives the
// foot points F, the sole points S and the centre of mass; the loader's model,
// through model::LegForward, must give the same to 1e-12 m at random joint
// states, for the paper's robot and the two real ones.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include <bipedgen/model/robot_kinematics.h>
#include <bipedgen/model/robot_loader.h>
#include "tests/support/mujoco_urdf.h"

namespace bipedgen::model {
namespace {

namespace fs = std::filesystem;
constexpr double kTol = 1e-12;
const std::string kSourceDir = BIPEDGEN_SOURCE_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

using test_support::LoadUrdfInMujoco;
using test_support::MjDataPtr;
using test_support::MjModelPtr;

Eigen::Vector3d V(const mjtNum* p) { return {p[0], p[1], p[2]}; }

struct Case {
  std::string stem;
  std::map<std::string, double> pose;  // the role map's pose of joints outside the legs
};

// The robot's role map with `pose` added, written beside the test's temporary files.
std::string RolesWithPose(const Case& c) {
  const std::string roles = kSourceDir + "/robots/" + c.stem + ".roles.json";
  if (c.pose.empty()) return roles;
  std::string text = ReadText(roles);
  std::string pose = "\"pose\": {";
  for (const auto& [joint, angle] : c.pose)
    pose += (pose.back() == '{' ? "\"" : ", \"") + joint + "\": " + std::to_string(angle);
  text.insert(text.find('{') + 1, pose + "},");
  const fs::path out = fs::path(testing::TempDir()) / (c.stem + "_" + std::to_string(getpid()) + ".roles.json");
  std::ofstream(out) << text;
  return out.string();
}

void CheckAgainstMujoco(const Case& c, int states) {
  SCOPED_TRACE(c.stem);
  const std::string urdf = kSourceDir + "/robots/" + c.stem + ".urdf";
  const std::string roles = RolesWithPose(c);
  const RobotModel robot = LoadRobot(urdf, roles);
  if (!c.pose.empty()) fs::remove(roles);
  const MjModelPtr m = LoadUrdfInMujoco(urdf, c.stem);
  ASSERT_TRUE(m);
  const MjDataPtr d(mj_makeData(m.get()));
  std::mt19937 rng(17);
  for (int n = 0; n < states; ++n) {
    std::array<LegAngles, 2> q{};
    mju_zero(d->qpos, m->nq);
    for (const auto& [joint, angle] : c.pose) {
      const int id = mj_name2id(m.get(), mjOBJ_JOINT, joint.c_str());
      ASSERT_GE(id, 0) << joint;
      d->qpos[m->jnt_qposadr[id]] = angle;
    }
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < kJointsPerLeg; ++r) {
        const JointModel& j = robot.legs[side].joints[r];
        q[side][r] = std::uniform_real_distribution<double>(std::max(j.lower, -2.0), std::min(j.upper, 2.0))(rng);
        const int id = mj_name2id(m.get(), mjOBJ_JOINT, j.name.c_str());
        ASSERT_GE(id, 0) << j.name;
        d->qpos[m->jnt_qposadr[id]] = q[side][r];
      }
    mj_fwdPosition(m.get(), d.get());
    // MuJoCo's world is the root link's frame; the model's R is the body link's.
    const int body = mj_name2id(m.get(), mjOBJ_BODY, robot.body.link.c_str());
    ASSERT_GE(body, 0);
    Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> body_axes(d->xmat + 9 * body);
    const Eigen::Vector3d body_at = V(d->xpos + 3 * body);
    const auto in_r = [&](const Eigen::Vector3d& world) -> Eigen::Vector3d {
      return body_axes.transpose() * (world - body_at);
    };
    for (int side = 0; side < 2; ++side) {
      const LegModel& leg = robot.legs[side];
      const LegPoint p = LegForward(leg, q[side]);
      const int foot = mj_name2id(m.get(), mjOBJ_BODY, leg.foot.link.c_str());
      ASSERT_GE(foot, 0);
      EXPECT_LT((p.F - in_r(V(d->xpos + 3 * foot))).cwiseAbs().maxCoeff(), kTol) << "F of " << leg.foot.link;
      // The sole box's lower face centre: MuJoCo's geom, half its height down its own z.
      int boxes = 0;
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] != foot || m->geom_type[g] != mjGEOM_BOX) continue;
        Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> axes(d->geom_xmat + 9 * g);
        const Eigen::Vector3d s = V(d->geom_xpos + 3 * g) - axes.col(2) * m->geom_size[3 * g + 2];
        EXPECT_LT((p.S - in_r(s)).cwiseAbs().maxCoeff(), kTol) << "S of " << leg.foot.link;
        ++boxes;
      }
      EXPECT_EQ(boxes, 1) << leg.foot.link;
    }
    const Eigen::Vector3d cg = in_r(V(d->subtree_com));  // world body: the whole robot
    EXPECT_LT((CenterOfMass(robot, q) - cg).cwiseAbs().maxCoeff(), kTol) << "CG at state " << n;
    double mj_mass = 0.0;
    for (int b = 0; b < m->nbody; ++b) mj_mass += m->body_mass[b];
    EXPECT_NEAR(robot.TotalMass(), mj_mass, kTol);
  }
}

TEST(IndependentEngine, PaperRobotAgreesWithMujoco) { CheckAgainstMujoco({"trojnacki2011", {}}, 50); }
TEST(IndependentEngine, IgusOpAgreesWithMujoco) { CheckAgainstMujoco({"igus_op", {}}, 50); }
TEST(IndependentEngine, UnitreeG1AgreesWithMujoco) { CheckAgainstMujoco({"unitree_g1_12dof", {}}, 50); }
// The arms lumped into the trunk at a pose of the role map, MuJoCo's arms at the same angles.
TEST(IndependentEngine, IgusOpWithItsArmsPosedAgreesWithMujoco) {
  CheckAgainstMujoco(
      {"igus_op", {{"left_shoulder_pitch", 0.7}, {"right_shoulder_roll", -0.5}, {"right_elbow_pitch", -0.4}}}, 20);
}

}  // namespace
}  // namespace bipedgen::model
