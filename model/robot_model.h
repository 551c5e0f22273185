// The robot description as a plain value: the two six-joint legs of the biped
// read from a URDF, their roles from the role map beside it, and what URDF
// cannot hold (foot spring, drive speed limit). Shared by derive/ and runtime/,
// so neither reaches into the other. SI units and radians throughout.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

namespace bipedgen::model {

enum class Side { kLeft = 0, kRight = 1 };

// sigma_L = +1, sigma_R = -1 (docs/model.md).
constexpr double SideSign(Side s) noexcept { return s == Side::kLeft ? 1.0 : -1.0; }

// The six joints of a leg in chain order, from the body to the foot.
enum class JointRole { kHipYaw = 0, kHipRoll, kHipPitch, kKnee, kAnklePitch, kAnkleRoll };
inline constexpr int kJointsPerLeg = 6;

// The elementary axis each role must turn about: yaw z, roll x, pitch y.
enum class Axis { kX, kY, kZ };

// A position servo of simulate/: tau = kp (q_ref - q) + kd (qd_ref - qd),
// clamped to the joint's effort limit. From the role map's "servo", else
// scaled to the joint's effort: full effort at kServoFullEffortError, damping
// kd = kp kServoDampingTime; a joint without an effort limit gets kFallbackServo.
struct ServoModel {
  double kp = 0.0;  // [N m / rad]
  double kd = 0.0;  // [N m s / rad]
};
inline constexpr double kServoFullEffortError = 0.015;  // [rad], 0.86 deg
inline constexpr double kServoDampingTime = 0.01;       // [s]
inline constexpr ServoModel kFallbackServo{.kp = 100.0, .kd = 1.0};

struct JointModel {
  std::string name;               // URDF joint name
  JointRole role = JointRole::kHipYaw;
  Axis axis = Axis::kZ;           // +x, +y or +z of the parent frame
  Eigen::Vector3d origin_xyz = Eigen::Vector3d::Zero();  // in the parent link frame [m]
  double lower = 0.0, upper = 0.0;  // position limits [rad]
  double velocity_limit = 0.0;      // URDF velocity limit [rad/s]
  double effort_limit = 0.0;        // URDF effort limit [N m]; 0: none given
  ServoModel servo;                 // the simulation's position servo on this joint
};

// A point mass: the paper's segments carry no rotational inertia. The URDF's
// inertia tensor is kept for the physics engine (simulate/), which needs one.
struct PointMass {
  std::string link;  // URDF link name
  double mass = 0.0;                            // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // in the link's frame [m]
  // About the centre of mass, in the link's axes [kg m^2]; zero for a point mass.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// The foot sole: a rectangle (URDF box collision) whose lower face carries S.
struct FootModel {
  std::string link;
  Eigen::Vector3d sole_center = Eigen::Vector3d::Zero();  // S in the foot link frame [m]
  double length_x = 0.0;  // along x [m]
  double width_y = 0.0;   // along y [m]
};

struct LegModel {
  Side side = Side::kLeft;
  std::array<JointModel, kJointsPerLeg> joints;  // indexed by JointRole
  std::array<PointMass, kJointsPerLeg> segments;  // segment i is the child link of joint i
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
  PointMass body;           // the trunk, at point R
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
