#include <bipedgen/model/loader_support.h>

#include <fmt/format.h>

#include <cmath>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/input_text.h>

namespace bipedgen::model::loader {
namespace {
// On the quaternion urdfdom stores; a rotation of 2e-12 rad or less counts as none.
constexpr double kRotationTolerance = 1e-12;
}  // namespace

void Fail(std::string where, std::string what, std::string expected, std::string got, std::string hint) {
  throw InputError({.what = std::move(what),
                    .where = std::move(where),
                    .expected = std::move(expected),
                    .got = std::move(got),
                    .hint = std::move(hint)});
}

// Built by appending: GCC 12's -Wrestrict misfires on "'" + std::string at -O2.
std::string Quote(const std::string& name) {
  std::string out = "'";
  out += EscapeForMessage(name);
  out += '\'';
  return out;
}

std::string Xyz(double x, double y, double z) { return fmt::format("{} {} {}", x, y, z); }
std::string Xyz(const urdf::Vector3& v) { return Xyz(v.x, v.y, v.z); }
std::string Xyz(const Eigen::Vector3d& v) { return fmt::format("{:.6g} {:.6g} {:.6g}", v.x(), v.y(), v.z()); }

bool Finite(const urdf::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool Plausible(const urdf::Vector3& v) {
  return std::abs(v.x) <= kMaxLength && std::abs(v.y) <= kMaxLength && std::abs(v.z) <= kMaxLength;
}

Eigen::Vector3d ToEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Matrix3d ToEigen(const urdf::Rotation& r) {
  double qx, qy, qz, qw;
  r.getQuaternion(qx, qy, qz, qw);
  return Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
}

std::string Rpy(const urdf::Rotation& r) {
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  r.getRPY(roll, pitch, yaw);
  return fmt::format("rpy=\"{:.6g} {:.6g} {:.6g}\"", roll + 0.0, pitch + 0.0, yaw + 0.0);
}

bool HasRotation(const urdf::Rotation& r) {
  return std::abs(r.x) > kRotationTolerance || std::abs(r.y) > kRotationTolerance ||
         std::abs(r.z) > kRotationTolerance;
}

std::string JointTypeName(const urdf::Joint& j) {
  switch (j.type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    case urdf::Joint::UNKNOWN: break;
  }
  return "unknown";
}

bool Movable(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

Eigen::Vector3d Turn(const Eigen::Matrix3d& r, const Eigen::Vector3d& v) {
  return r == Eigen::Matrix3d::Identity() ? v : Eigen::Vector3d(r * v);
}

Frame ToFrame(const urdf::Pose& p) { return {ToEigen(p.rotation), ToEigen(p.position)}; }

Frame JointFrame(const urdf::Joint& j, double q) {
  Frame motion;
  const Eigen::Vector3d axis = ToEigen(j.axis);
  if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
    motion.rotation = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
  else if (j.type == urdf::Joint::PRISMATIC)
    motion.translation = q * axis.normalized();
  return ToFrame(j.parent_to_joint_origin_transform) * motion;
}

}  // namespace bipedgen::model::loader
