// The paper's named lengths and masses (docs/model.md) and g_Z, read from a robot:
// the parameter vector every kernel takes, in the order of kernels::kParameterNames.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::model {

enum Param : int { kD0 = 0, kL1, kL2, kL3, kL4, kL5, kH6, kM0, kM1, kM2, kM3, kM4, kM5, kM6, kGZ, kNumParams };
using ParameterVector = std::array<double, kNumParams>;

struct ParameterInfo {
  std::string name;  // d0, l1, ..., gZ
  std::string unit;
  std::string doc;
};
const std::array<ParameterInfo, kNumParams>& ParameterTable();

inline constexpr double kGravityZ = -9.81;  // g_Z in R [m/s^2] (docs/model.md)

// The joint whose origin's z carries each length: hip yaw l1, hip pitch l2,
// knee l3, ankle pitch l4, ankle roll l5 (-1: none, the hip roll).
inline constexpr std::array<int, kJointsPerLeg> kLengthOfJoint = {kL1, -1, kL2, kL3, kL4, kL5};

// What keeps the robot from the paper's joint layout, the one the kernels'
// derivation assumes (derive/biped/chain.h): each leg chained hip yaw, roll,
// pitch, knee, ankle pitch, roll from the body, turning about +z, +x, +y, +y,
// +y, +x of the body's axes at the zero pose. Empty when it has that layout;
// otherwise the first difference, naming the joint.
struct LayoutDifference {
  std::string joint;  // URDF joint name
  std::string what;   // e.g. "axis 0 0.17 0.98, not +z"
};
std::optional<LayoutDifference> PaperLayoutDifference(const RobotModel& robot);

// d0 = 2 y of the left hip yaw origin, l_k = -z of the joint origins, h6 = -z
// of the sole point, m0 the body, m1..m6 the segments, g_Z = kGravityZ.
// Throws InputError when the robot has not the paper's layout
// (PaperLayoutDifference), when the legs are not mirror images in these values (the
// kernels share one set of lengths and masses) or the left hip is not at y > 0.
ParameterVector PaperParameters(const RobotModel& robot);
// Whether PaperParameters accepts the robot (it throws exactly when not): the
// test for the shipped kernels (runtime::ShippedKernels) and the paper's
// parameter map (derive/biped/parameters.h).
bool HasPaperParameters(const RobotModel& robot);

}  // namespace bipedgen::model
