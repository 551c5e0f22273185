// The planned walk replayed in MuJoCo: position servos track the plan's joint
// trajectories on a floating robot over a flat floor, starting from the plan's
// first state with the standing sole on the floor, and what the engine
// measures is compared with what the plan predicts (docs/simulate.md).
#pragma once

#include <array>
#include <functional>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/simulate/foot_admittance.h>
#include <bipedgen/simulate/mjcf.h>

namespace bipedgen::simulate {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

struct SimulationOptions {
  MjcfOptions engine;                // time step, friction, contact softness
  double max_timestep = 5e-4;        // the step may not exceed this [s]
  double fall_tilt = 30.0 * kRadPerDeg;    // the trunk tilted this far from upright has fallen [rad]
  double tip_angle = 2.0 * kRadPerDeg;     // a loaded sole tilted this far is tipping over an edge [rad]
  double slip_distance = 0.005;      // a loaded sole that slides this far has slipped [m]
  double strike_height = 0.005;      // a sole that touches down while the plan has it this far
                                     // beyond its spring's reach strikes early [m]
  // The feet's give under load and the double support's CoP feedback through
  // the trunk (foot_admittance.h); all zero (feet = {}): a pure replay of the
  // joint trajectories. The defaults: docs/simulate.md.
  FootAdmittanceGains feet{
      .spring_gain = 1.0, .compliance = 3e-4, .lag = 0.05, .cop_shift_rate = 4.0, .cop_shift_leak = 0.3,
      .max_cop_shift = 0.01, .cop_highpass = 0.3};
};

// What the servos track: the joints' reference angles and speeds at any time
// (12 values each, q order), and the plan's samples to compare with.
struct PlannedMotion {
  std::function<void(double t, double* q, double* qd)> reference;
  std::span<const runtime::SampleResult> samples;  // t, q, qd, support, contact, O_R, O_F, O_zmp5/6
  runtime::ZmpForm form = runtime::ZmpForm::kPointMasses;
};

// One plan sample as the engine saw it. Pose, tilt, tracking and torques at the
// sample's time; forces and the centre of pressure averaged over the steps
// nearest to it (half a sample interval each way), as a force plate would.
struct SimSample {
  double t = 0;
  runtime::Vec2 zmp_plan;               // the plan's ZMP in O
  runtime::Vec2 cop;                    // centre of pressure of the soles' contact forces in O
  bool cop_valid = false;               // some sole carries load
  std::array<runtime::Point3, 2> force{};  // floor on sole L, R, in O [N]
  std::array<bool, 2> contact{};        // the sole carries load (> 1% of the weight)
  std::array<runtime::Vec2, 2> foot_cop{};  // each sole's own centre of pressure in O; 0 where it carries none
  runtime::Point3 base;                 // trunk origin R in O [m]
  std::array<double, 4> base_quat{};    // trunk orientation (w, x, y, z)
  double trunk_tilt = 0;                // angle of the trunk's z from vertical [rad]
  std::array<double, 2> foot_tilt_x{}, foot_tilt_y{};  // sole L, R about x (roll) and y (pitch) [rad]
  std::array<runtime::Point3, 2> sole{};  // sole points S_L, S_R in O [m]
  std::array<double, runtime::kJointCount> tracking_error{};  // q_ref - q [rad]
  std::array<double, runtime::kJointCount> torque{};          // servo torque [N m]
};

// Something that went wrong during the walk, in the order it was seen.
struct SimEvent {
  enum class Kind { kTip, kSlip, kEarlyStrike };
  Kind kind = Kind::kTip;
  double t = 0;
  model::Side foot = model::Side::kLeft;
  std::string detail;  // e.g. "tilted 2.3 deg, over the right heel"
  std::string edge;    // kTip: the sole edge it rests on, e.g. "right heel"
};
const char* KindName(SimEvent::Kind k);

struct Verdict {
  bool stands = true;
  double fall_time = 0;       // when the trunk passed the fall tilt [s]
  std::string direction;      // "backward", "forward", "left", "right"
  std::string edge;           // the sole edge it tipped over (of the first tipping since the robot was
                              // last quiet), e.g. "right heel"; empty if no sole tipped
  bool has_cause = false;
  SimEvent cause;             // the first event since the robot was last quiet (verdict.h)
};

struct ErrorStats {
  double rms = 0, max = 0;  // of |value|
  int samples = 0;
};

struct JointLoad {
  double max_torque = 0;    // largest |torque| [N m]
  double effort = 0;        // URDF effort limit, 0 for none
  double saturated = 0;     // share of the steps at the limit
  double rms_tracking = 0, max_tracking = 0;  // [rad]
};

struct SimulationResult {
  std::vector<SimSample> samples;  // up to the fall, or every plan sample
  std::vector<SimEvent> events;
  Verdict verdict;
  // CoP minus the plan's ZMP, x and y, in single and in double support (plan's phases).
  ErrorStats cop_single_x, cop_single_y, cop_double_x, cop_double_y;
  std::array<JointLoad, runtime::kJointCount> joints{};
  double drift_max = 0, drift_end = 0;  // |trunk - planned R| in x-y [m]
  double drift_z_max = 0;               // |z| of the same, against the plan's heights [m]
  double max_foot_tilt = 0;             // largest tilt of a loaded sole [rad]
  double timestep = 0;                  // the step used [s]
  long steps = 0;
  double simulated_time = 0;            // [s]
  double wall_time = 0;                 // [s] of the stepping
};

class Engine;

// How SetPlannedState places the sole plates on their springs.
enum class SpringState {
  kAsPlanned,   // eq. (21): a foot's plate extends by its F point's height above the standing foot's, up to the travel
  kCompressed,  // every plate at its stop, h6 below F (where the kernels put S)
};

// Sets e's state to a plan sample: the trunk at O_R, upright, the joints at q
// and qd, the springs as asked, and the trunk's velocity such that the
// standing foot does not move (section 4.5). Then runs MuJoCo's kinematics.
void SetPlannedState(const Engine& e, const model::RobotModel& robot, const runtime::SampleResult& s,
                     SpringState springs);

// Replays plan in a MuJoCo model built from robot. Throws InputError for
// options out of range (a time step above max_timestep, friction <= 0) and
// EngineError if MuJoCo fails.
SimulationResult Simulate(const model::RobotModel& robot, const PlannedMotion& plan, const SimulationOptions& options);

// The MJCF model with one keyframe per plan sample (the planned pose on the
// plan's O, the servos' input), for MuJoCo's own viewer.
std::string ExportMjcf(const model::RobotModel& robot, const PlannedMotion& plan, const SimulationOptions& options);

}  // namespace bipedgen::simulate
