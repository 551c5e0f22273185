// The simulation's result files: sim.csv (one row per simulated plan sample)
// and sim.json (the verdict and the evidence for it). SI units, radians.
#pragma once

#include <array>
#include <string>

#include <bipedgen/runtime/motion.h>
#include <bipedgen/simulate/simulation.h>

namespace bipedgen::simulate {

using runtime::JointNames;

// t_s, zmp_plan_{x,y}_m, cop_valid, cop_{x,y}_m (0 where no sole carries load),
// force_{L,R}_{x,y,z}_N, contact_{L,R}, base_{x,y,z}_m, base_q{w,x,y,z},
// trunk_tilt_rad, foot_tilt_{L,R}_{x,y}_rad, sole_{L,R}_{x,y,z}_m, <joint>_error_rad,
// <joint>_torque_Nm.
std::string SimCsv(const SimulationResult& r, const JointNames& names);

struct SimReportInputs {
  const SimulationResult& result;
  const SimulationOptions& options;
  const model::RobotModel& robot;
  const JointNames& names;
  double plan_duration = 0;  // [s]
  std::size_t plan_samples = 0;
};
// verdict ("stands" or "falls"), fall {time_s, direction, edge, first_cause},
// cop_minus_zmp_m, joints (torque against effort, saturation, tracking),
// drift_m, events, engine (MuJoCo version, step, timing, the model's constants).
std::string SimJson(const SimReportInputs& in);

}  // namespace bipedgen::simulate
