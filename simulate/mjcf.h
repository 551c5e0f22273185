// The robot as a MuJoCo model (MJCF XML), built from the same RobotModel the
// derivation uses: a floating trunk, the two legs' links with their masses,
// centres of mass and inertias, joint limits, the foot springs of eq. (21) as
// sprung sole plates, position servos with the role map's gains and the URDF's
// effort limits, and a flat floor at z = 0 that only the soles touch.
// docs/simulate.md lists every modelling choice and its reason.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::simulate {

// A point mass is given the inertia of a uniform sphere of this radius:
// MuJoCo needs a positive-definite inertia for every moving body.
inline constexpr double kPointMassRadius = 0.005;  // [m]
// The sole plate under the foot spring carries this share of the foot's mass
// (the rest stays on the foot, its centre of mass moved so that the two
// together keep the URDF's centre of mass with the spring compressed).
// MuJoCo's constraints are soft in acceleration: the spring's stop, which
// carries the robot's weight on the plate's small mass, would give way by
// centimetres with a light plate and the default softness. A tenth of the foot
// and a stop as stiff as the time step allows (time constant 2 steps) keep it
// within a millimetre (docs/simulate.md).
inline constexpr double kSoleMassFraction = 0.1;
inline constexpr double kSoleThickness = 0.005;  // [m]; only its lower face touches the floor

struct MjcfOptions {
  double timestep = 1e-4;  // [s]
  double friction = 1.0;   // sliding friction of the soles on the floor
  // Contact softness (MuJoCo solref: time constant [s], damping ratio).
  double contact_time_constant = 0.001, contact_damping_ratio = 1.0;
};

// One keyframe of the exported model: the full MuJoCo state and the servos' input.
struct Keyframe {
  double time = 0.0;
  std::vector<double> qpos, qvel, ctrl;
};

// The MJCF text; keyframes are written into <keyframe> (none for a model that
// is only simulated here). Deterministic: the same robot and options give the
// same bytes. A leg segment whose tensor no body can have (model::RigidInertias
// warns of it) is the point mass's small sphere, as in the derivation.
std::string BuildMjcf(const model::RobotModel& robot, const MjcfOptions& options,
                      const std::vector<Keyframe>& keyframes = {});

// Names of the model's elements, so the engine finds them by name.
std::string SoleBodyName(model::Side side);
std::string SoleGeomName(model::Side side);
std::string SpringJointName(model::Side side);
std::string FSiteName(model::Side side);
std::string SSiteName(model::Side side);
inline constexpr const char* kBaseJointName = "base";

// The servo's input for a reference position and speed: the actuator computes
// kp ctrl - kp q - kd qd, so ctrl = q_ref + (kd / kp) qd_ref gives
// kp (q_ref - q) + kd (qd_ref - qd).
inline double ServoControl(const model::ServoModel& servo, double q_ref, double qd_ref) noexcept {
  return q_ref + servo.kd / servo.kp * qd_ref;
}

}  // namespace bipedgen::simulate
