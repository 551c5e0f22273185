// Does the simulated walk stand? Watches the engine sample by sample for the
// ways a walk goes wrong (a loaded sole tipping over an edge, a loaded sole
// sliding, a swing foot striking the floor before the plan lets it) and for
// the fall itself (the trunk tilted past a limit), and names the first cause:
// the first event since the robot was last quiet (the trunk and every loaded
// sole within half the tip angle of level).
#pragma once

#include <array>
#include <vector>

#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/simulate/simulation.h>

namespace bipedgen::simulate {

class Engine;

class VerdictTracker {
 public:
  VerdictTracker(const model::RobotModel& robot, const SimulationOptions& options);

  // The trunk at the engine's state is tilted past options.fall_tilt.
  bool TrunkFell(const Engine& e) const noexcept;
  // Records the fall at time t: its direction from the trunk's tilt.
  void Fall(const Engine& e, double t);
  // One sample: what was measured and what the plan said.
  void Observe(const runtime::SampleResult& plan, const SimSample& measured);

  const std::vector<SimEvent>& events() const noexcept { return events_; }
  double max_loaded_tilt() const noexcept { return max_loaded_tilt_; }
  Verdict Result() const;

 private:
  const model::RobotModel& robot_;
  SimulationOptions options_;
  std::vector<SimEvent> events_;
  std::array<bool, 2> tipping_{}, slipped_{}, struck_{}, loaded_{};
  std::array<std::array<double, 2>, 2> anchor_{};  // where each loaded sole was when it took load
  double max_loaded_tilt_ = 0;
  bool fell_ = false;
  double fall_time_ = 0;
  double last_quiet_ = -1e300;  // the last sample with the trunk and the loaded soles level
  const char* direction_ = "";
};

}  // namespace bipedgen::simulate
