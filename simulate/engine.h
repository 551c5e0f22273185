// MuJoCo's model and data for one robot, owned together, with the indices of
// the elements the simulation reads (joints in q order, feet, soles, sites).
// MuJoCo reports errors through a global callback: Engine installs one that
// throws EngineError, and one that keeps warnings instead of printing them.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/motion.h>

namespace bipedgen::simulate {

// MuJoCo refused the model or failed inside a step: a bug of ours or of the
// engine, never the user's input (which the loader has checked).
class EngineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Engine {
 public:
  // Compiles the MJCF text that BuildMjcf wrote for robot, in memory, and
  // finds its elements by the robot's names. Throws EngineError.
  Engine(const model::RobotModel& robot, const std::string& mjcf);

  mjModel* model() const noexcept { return m_.get(); }
  mjData* data() const noexcept { return d_.get(); }

  // Addresses in qpos and qvel, and the actuator, of joint JointIndex(side, role).
  int qpos(int joint) const noexcept { return qpos_[joint]; }
  int dof(int joint) const noexcept { return dof_[joint]; }
  int actuator(int joint) const noexcept { return actuator_[joint]; }
  int base_qpos() const noexcept { return base_qpos_; }
  int base_dof() const noexcept { return base_dof_; }
  int trunk_body() const noexcept { return trunk_; }

  struct Foot {
    int body = -1, sole_body = -1, sole_geom = -1, f_site = -1, s_site = -1;
    int spring_qpos = -1, spring_dof = -1;
  };
  const Foot& foot(model::Side s) const noexcept { return feet_[static_cast<int>(s)]; }

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const noexcept { mj_deleteData(d); }
  };
  std::unique_ptr<mjModel, ModelDeleter> m_;
  std::unique_ptr<mjData, DataDeleter> d_;
  std::array<int, runtime::kJointCount> qpos_{}, dof_{}, actuator_{};
  std::array<Foot, 2> feet_{};
  int base_qpos_ = 0, base_dof_ = 0, trunk_ = 0;
};

}  // namespace bipedgen::simulate
