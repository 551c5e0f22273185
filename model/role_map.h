// The role map (`bipedgen-roles/1`, docs/robot-files.md): which URDF joint plays
// which role in each leg, the foot links, what URDF cannot hold (spring, drive
// speed limit, servo gains), and what a real robot's URDF may lack: limits of
// continuous joints, the pose of the joints outside the legs, the sole.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::model::loader {

struct RoleSpec {
  JointRole role;
  const char* key;
  Axis axis;
};
inline constexpr std::array<RoleSpec, kJointsPerLeg> kRoles = {{
    {JointRole::kHipYaw, "hip_yaw", Axis::kZ},
    {JointRole::kHipRoll, "hip_roll", Axis::kX},
    {JointRole::kHipPitch, "hip_pitch", Axis::kY},
    {JointRole::kKnee, "knee", Axis::kY},
    {JointRole::kAnklePitch, "ankle_pitch", Axis::kY},
    {JointRole::kAnkleRoll, "ankle_roll", Axis::kX},
}};
inline constexpr std::array<const char*, 2> kSideKeys = {"left", "right"};
inline constexpr const char* kFootLinkKey = "foot_link";

// "legs.<side>.<key>".
std::string RoleKey(int side, const char* key);

// A joint's limits given in the role map (a continuous joint has none in URDF).
struct RoleLimits {
  double lower = 0.0, upper = 0.0;  // [rad]
  double velocity = 0.0;            // [rad/s]
  std::optional<double> effort;     // [N m]
};

// The sole given in the role map, in the foot link's own frame: its centre S
// and normal, or a link fixed to the foot whose origin is S and whose z is the normal.
struct RoleSole {
  double length = 0.0, width = 0.0;  // [m]
  std::optional<Eigen::Vector3d> center;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  std::string link;  // empty: center is given
};

struct LegRoles {
  std::array<std::string, kJointsPerLeg> joints;  // indexed by JointRole
  std::string foot_link;
  std::optional<RoleSole> sole;
};

struct Roles {
  std::string path;
  std::string body_link;
  std::array<LegRoles, 2> legs;
  SpringModel spring;
  double drive_speed_limit = 0.0;                // [rad/s]
  std::optional<ServoModel> servo;               // the role map's, for every joint
  std::map<std::string, double> pose;            // joint -> angle [rad] for joints outside the legs
  std::map<std::string, RoleLimits> limits;      // joint -> limits replacing the URDF's

  std::string KeyWhere(const std::string& key) const { return path + ": key " + key; }
};

Roles ParseRoles(const std::string& path, const std::string& text);

}  // namespace bipedgen::model::loader
