// What the loader's readers share: the one way they raise an InputError, how
// they quote names and vectors from the files, the plausible ranges, and the
// pose arithmetic on urdfdom's types. Internal to model/ (robot_loader.h is the API).
#pragma once

#include <urdf_model/joint.h>
#include <urdf_model/pose.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace bipedgen::model::loader {

// Physical plausibility (docs/robot-files.md gives the reasons): values
// outside these ranges are typing errors or placeholders, and in the dynamics
// (masses times lengths squared times accelerations, divided by the total
// mass) they overflow or underflow to inf, NaN or 0.
inline constexpr double kMinLinkMass = 1e-6;   // [kg] a milligram
inline constexpr double kMaxLinkMass = 1e4;    // [kg] ten tonnes
inline constexpr double kMinTotalMass = 1e-3;  // [kg] a gram
inline constexpr double kMaxTotalMass = 1e4;   // [kg]
inline constexpr double kMaxLength = 100.0;    // [m] |x|, |y|, |z| of an offset or a centre of mass
inline constexpr double kMinFootSize = 1e-3;   // [m] the sole's length and width
inline constexpr double kMaxFootSize = 10.0;   // [m] also a box's height
inline constexpr double kMaxInertia = 1e8;     // [kg m^2] 1e4 kg at 100 m
// Axes and rotations are unit vectors and rotation matrices read as text:
// a 1e-9 slack takes their printed digits, not a different direction.
inline constexpr double kDirectionTolerance = 1e-9;

[[noreturn]] void Fail(std::string where, std::string what, std::string expected, std::string got,
                       std::string hint);

// 'name' with control characters escaped (names come from the files).
std::string Quote(const std::string& name);
std::string Xyz(double x, double y, double z);
std::string Xyz(const urdf::Vector3& v);
std::string Xyz(const Eigen::Vector3d& v);
bool Finite(const urdf::Vector3& v);
bool Plausible(const urdf::Vector3& v);
Eigen::Vector3d ToEigen(const urdf::Vector3& v);
Eigen::Matrix3d ToEigen(const urdf::Rotation& r);
// rpy="r p y" as urdfdom gives it back from its quaternion, six digits.
std::string Rpy(const urdf::Rotation& r);
bool HasRotation(const urdf::Rotation& r);
std::string JointTypeName(const urdf::Joint& j);
bool Movable(const urdf::Joint& j);

// A rigid transform: x_parent = rotation * x_child + translation.
struct Frame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Frame operator*(const Frame& o) const {
    return {rotation * o.rotation, rotation * o.translation + translation};
  }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  Frame Inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
};
Frame ToFrame(const urdf::Pose& p);
// r v, and v itself, digit for digit (a -0 kept), when r is exactly the identity:
// the paper's robot, whose frames are all parallel, loads as it did.
Eigen::Vector3d Turn(const Eigen::Matrix3d& r, const Eigen::Vector3d& v);
// The child link's frame in the parent's at joint angle q (revolute and continuous
// turn about the axis, prismatic slides along it, fixed ignores q).
Frame JointFrame(const urdf::Joint& j, double q);

}  // namespace bipedgen::model::loader
