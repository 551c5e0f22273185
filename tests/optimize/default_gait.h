// The shipped robot and gait, planned once per test binary.
#pragma once

#include <string>

#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::optimize::testing {

inline std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

inline const model::RobotModel& DefaultRobot() {
  static const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  return robot;
}

inline const runtime::GaitRecording& DefaultRecording() {
  static const runtime::GaitRecording gait = runtime::ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  return gait;
}

inline const runtime::GaitPlan& DefaultPlan() {
  static const runtime::GaitPlan plan = runtime::PlanGait(DefaultRobot(), DefaultRecording(), {});
  return plan;
}

}  // namespace bipedgen::optimize::testing
