// Forward kinematics of a loaded RobotModel, as the model states it (each
// joint an offset then a turn about its axis, in the body's axes at the zero
// pose), with the body's frame R as the reference. For checks against other
// readings of the same URDF (tests/model/) and for code that needs positions
// without the derived kernels.
#pragma once

#include <Eigen/Core>
#include <array>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::model {

// Joint angles of one leg [rad], indexed by JointRole, in the URDF's convention.
using LegAngles = std::array<double, kJointsPerLeg>;

struct LegPoint {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();  // the foot link's origin, in R [m]
  Eigen::Vector3d S = Eigen::Vector3d::Zero();  // the sole point, in R [m]
  Eigen::Matrix3d foot_axes = Eigen::Matrix3d::Identity();  // the foot's model frame in R
  std::array<Eigen::Vector3d, kJointsPerLeg> segment_com{};  // indexed by JointRole, in R [m]
};

LegPoint LegForward(const LegModel& leg, const LegAngles& q);

// The whole robot's centre of mass in R [m] (the body lumped as loaded).
Eigen::Vector3d CenterOfMass(const RobotModel& robot, const std::array<LegAngles, 2>& q);

}  // namespace bipedgen::model
