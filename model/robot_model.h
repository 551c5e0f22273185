// The robot description as a plain value: the two six-joint legs of the biped
// read from a URDF, their roles from the role map beside it, and what URDF
// cannot hold (foot spring, drive speed limit). Shared by derive/ and runtime/,
// so neither reaches into the other. SI units and radians throughout.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include <bipedgen/model/axis.h>

namespace bipedgen::model {

enum class Side { kLeft = 0, kRight = 1 };

inline constexpr std::array<Side, 2> kSides = {Side::kLeft, Side::kRight};
// Where a side's entry is in arrays of both legs, left first.
constexpr int SideIndex(Side s) noexcept { return static_cast<int>(s); }
// sigma_L = +1, sigma_R = -1 (docs/model.md).
constexpr double SideSign(Side s) noexcept { return s == Side::kLeft ? 1.0 : -1.0; }

// The six joints of a leg in chain order, from the body to the foot.
enum class JointRole { kHipYaw = 0, kHipRoll, kHipPitch, kKnee, kAnklePitch, kAnkleRoll };
inline constexpr int kJointsPerLeg = 6;

// The unit vector of an elementary axis (model/axis.h).
Eigen::Vector3d UnitVector(Axis a) noexcept;

// A position servo of simulate/: tau = kp (q_ref - q) + kd (qd_ref - qd),
// clamped to the joint's effort limit. From the role map's "servo", else
// scaled to the joint's effort: full effort at kServoFullEffortError, damping
// kd = kp kServoDampingTime. A joint without an effort limit is scaled the
// same way to the robot's weight at its leg's reach (WeightServo).
struct ServoModel {
  double kp = 0.0;  // [N m / rad]
  double kd = 0.0;  // [N m s / rad]
};
inline constexpr double kServoFullEffortError = 0.015;  // [rad], 0.86 deg
inline constexpr double kServoDampingTime = 0.01;       // [s]

// The servo of a joint with this effort [N m].
inline constexpr ServoModel EffortServo(double effort) noexcept {
  return {.kp = effort / kServoFullEffortError, .kd = effort / kServoFullEffortError * kServoDampingTime};
}
// For a joint without an effort limit: the effort of the robot's whole weight
// [kg] at the leg's reach [m] (from its first joint to the sole centre), the
// largest static torque a leg joint carries (1.5 kg at 0.2 m: 2.9 N m).
ServoModel WeightServo(double mass, double reach) noexcept;

// Frames: every link's frame is taken parallel to the body's at the zero pose
// (the URDF's origin rotations folded in), with its origin at its joint. So a
// joint is an offset and an axis, both in the body's axes at the zero pose,
// and turning the joint by q turns its child about `axis_vector` by q, in the
// URDF's own sign convention.
struct JointModel {
  std::string name;               // URDF joint name
  JointRole role = JointRole::kHipYaw;
  Axis axis = Axis::kZ;           // the role's axis in the paper's layout (not the joint's: see axis_vector)
  Eigen::Vector3d axis_vector = Eigen::Vector3d::UnitZ();  // the joint's unit axis
  // From the previous joint along the leg (the body's R for the first) [m].
  Eigen::Vector3d origin_xyz = Eigen::Vector3d::Zero();
  double lower = 0.0, upper = 0.0;  // position limits [rad] (from the role map for a continuous joint)
  double velocity_limit = 0.0;      // URDF velocity limit [rad/s]
  double effort_limit = 0.0;        // URDF effort limit [N m]; 0: none given
  ServoModel servo;                 // the simulation's position servo on this joint
};

// A point mass: the paper's segments carry no rotational inertia. The URDF's
// inertia tensor is kept for the physics engine (simulate/), which needs one.
// A segment or the body lumps the links rigidly fixed to it (exactly: mass,
// centre of mass, and the inertia about it by parallel axes).
struct PointMass {
  std::string link;  // URDF link name
  double mass = 0.0;                            // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // in the link's model frame [m]
  // About the centre of mass, in the link's model axes [kg m^2]; zero for a point mass.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// The foot sole: a rectangle in the body's x-y plane at the zero pose (from the
// role map or the foot's box collisions) whose centre is S.
struct FootModel {
  std::string link;
  Eigen::Vector3d sole_center = Eigen::Vector3d::Zero();  // S in the foot's model frame [m]
  double length_x = 0.0;  // along x [m]
  double width_y = 0.0;   // along y [m]
};

struct LegModel {
  Side side = Side::kLeft;
  std::array<JointModel, kJointsPerLeg> joints;  // indexed by JointRole
  std::array<PointMass, kJointsPerLeg> segments;  // segment i is the child link of joint i
  // The roles in the URDF's order from the body to the foot; the paper's is yaw, roll, pitch, knee, ankle pitch, roll.
  std::array<JointRole, kJointsPerLeg> chain = {JointRole::kHipYaw,  JointRole::kHipRoll,    JointRole::kHipPitch,
                                                JointRole::kKnee,    JointRole::kAnklePitch, JointRole::kAnkleRoll};
  FootModel foot;
};

// The foot spring of eq. (21): R = k_S (h_max - h) for h_min < h < h_max.
struct SpringModel {
  double k_S = 0.0;    // [N/m]
  double h_min = 0.0;  // [m]
  double h_max = 0.0;  // [m]
};

struct RobotModel {
  std::string name;         // URDF robot name
  std::string urdf_path;    // as given to the loader
  std::string roles_path;
  PointMass body;           // the trunk at point R, with every link outside the legs lumped in
  std::vector<std::string> body_links;  // the URDF links lumped into body, the body link first
  std::array<LegModel, 2> legs;  // indexed by Side
  SpringModel spring;
  double drive_speed_limit = 0.0;  // largest joint speed the drives reach [rad/s]

  const LegModel& leg(Side s) const noexcept { return legs[static_cast<int>(s)]; }
  const JointModel& joint(Side s, JointRole r) const noexcept {
    return leg(s).joints[static_cast<int>(r)];
  }
  double TotalMass() const noexcept;
};

}  // namespace bipedgen::model
