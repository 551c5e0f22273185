// MuJoCo's own import of a URDF, as an engine independent of the loader: the
// tests that check model/ and derive/ against it load the robot with this.
#pragma once

#include <bipedgen/model/robot_model.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace bipedgen::test_support {

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

// The URDF at urdf_path as MuJoCo compiles it, or null (with a test failure
// carrying MuJoCo's error). MuJoCo refuses bodies without inertia (the paper's
// point masses); a lower bound on the inertia changes no position and no centre
// of mass. name makes the temporary copy's file name unique per robot.
inline MjModelPtr LoadUrdfInMujoco(const std::string& urdf_path, const std::string& name) {
  std::ifstream in(urdf_path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::size_t robot = xml.find('>', xml.find("<robot"));
  // fusestatic off: the body link stays a body of its own, even as the root.
  const std::string compiler =
      "<mujoco><compiler boundinertia=\"1e-12\" discardvisual=\"true\" fusestatic=\"false\"/></mujoco>";
  xml.insert(robot + 1, compiler);
  // The URDF's own <mujoco> element (the G1 has one, for its meshes) would be a second.
  const std::size_t own = xml.find("<mujoco>", robot + 1 + compiler.size());
  if (own != std::string::npos) xml.erase(own, xml.find("</mujoco>", own) + 9 - own);
  const std::filesystem::path copy =
      std::filesystem::path(testing::TempDir()) / (name + "_" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(copy) << xml;
  char error[1000] = "";
  MjModelPtr m(mj_loadXML(copy.c_str(), nullptr, error, sizeof error));
  std::filesystem::remove(copy);
  EXPECT_TRUE(m) << error;
  return m;
}

// MuJoCo's ids of the twelve leg joints, q order (thL1..thL6, thR1..thR6).
inline std::array<int, 12> LegJointIds(const mjModel* m, const model::RobotModel& robot) {
  std::array<int, 12> ids{};
  for (int side = 0; side < 2; ++side)
    for (int r = 0; r < 6; ++r) {
      ids[side * 6 + r] = mj_name2id(m, mjOBJ_JOINT, robot.legs[side].joints[r].name.c_str());
      EXPECT_GE(ids[side * 6 + r], 0) << robot.legs[side].joints[r].name;
    }
  return ids;
}

// The legs' state x = q, qd, qdd (q order each) on the fixed-root model, every
// other degree of freedom at rest.
inline void SetLegState(const mjModel* m, mjData* d, const std::array<int, 12>& joints, const double* x) {
  mju_zero(d->qpos, m->nq);
  mju_zero(d->qvel, m->nv);
  mju_zero(d->qacc, m->nv);
  for (int i = 0; i < 12; ++i) {
    d->qpos[m->jnt_qposadr[joints[i]]] = x[i];
    d->qvel[m->jnt_dofadr[joints[i]]] = x[12 + i];
    d->qacc[m->jnt_dofadr[joints[i]]] = x[24 + i];
  }
}

}  // namespace bipedgen::test_support
