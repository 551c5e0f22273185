#include "model/robot_loader.h"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <Eigen/Geometry>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "model/input_error.h"
#include "model/input_file.h"
#include "model/input_text.h"

namespace bipedgen::model {
namespace {

using Json = nlohmann::json;

constexpr std::string_view kRolesFormat = "bipedgen-roles/1";
constexpr double kAxisTolerance = 1e-12;
// On the quaternion urdfdom stores; a rotation of 2e-12 rad or less counts as none.
constexpr double kRotationTolerance = 1e-12;

// Physical plausibility (docs/robot-files.md gives the reasons): values
// outside these ranges are typing errors or placeholders, and in the dynamics
// (masses times lengths squared times accelerations, divided by the total
// mass) they overflow or underflow to inf, NaN or 0.
constexpr double kMinLinkMass = 1e-6;     // [kg] a milligram
constexpr double kMaxLinkMass = 1e4;      // [kg] ten tonnes
constexpr double kMinTotalMass = 1e-3;    // [kg] a gram
constexpr double kMaxTotalMass = 1e4;     // [kg]
constexpr double kMaxLength = 100.0;      // [m] |x|, |y|, |z| of an offset or a centre of mass
constexpr double kMinFootSize = 1e-3;     // [m] the sole's length and width
constexpr double kMaxFootSize = 10.0;     // [m] also the box's height
constexpr double kMaxInertia = 1e8;       // [kg m^2] 1e4 kg at 100 m

bool Plausible(const urdf::Vector3& v) {
  return std::abs(v.x) <= kMaxLength && std::abs(v.y) <= kMaxLength && std::abs(v.z) <= kMaxLength;
}

struct RoleSpec {
  JointRole role;
  const char* key;
  Axis axis;
};
constexpr std::array<RoleSpec, kJointsPerLeg> kRoles = {{
    {JointRole::kHipYaw, "hip_yaw", Axis::kZ},
    {JointRole::kHipRoll, "hip_roll", Axis::kX},
    {JointRole::kHipPitch, "hip_pitch", Axis::kY},
    {JointRole::kKnee, "knee", Axis::kY},
    {JointRole::kAnklePitch, "ankle_pitch", Axis::kY},
    {JointRole::kAnkleRoll, "ankle_roll", Axis::kX},
}};
constexpr std::array<const char*, 2> kSideKeys = {"left", "right"};
constexpr const char* kFootLinkKey = "foot_link";

[[noreturn]] void Fail(std::string where, std::string what, std::string expected, std::string got,
                       std::string hint) {
  throw InputError({.what = std::move(what),
                    .where = std::move(where),
                    .expected = std::move(expected),
                    .got = std::move(got),
                    .hint = std::move(hint)});
}

// Names come from the files: control characters in them are shown escaped.
// Built by appending: GCC 12's -Wrestrict misfires on "'" + std::string at -O2.
std::string Quote(const std::string& name) {
  std::string out = "'";
  out += EscapeForMessage(name);
  out += '\'';
  return out;
}

std::string Xyz(double x, double y, double z) { return fmt::format("{} {} {}", x, y, z); }
std::string Xyz(const urdf::Vector3& v) { return Xyz(v.x, v.y, v.z); }

bool Finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Eigen::Vector3d ToEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

const char* AxisName(Axis a) {
  switch (a) {
    case Axis::kX:
      return "+x";
    case Axis::kY:
      return "+y";
    case Axis::kZ:
      return "+z";
  }
  return "?";
}

Eigen::Vector3d AxisVector(Axis a) {
  switch (a) {
    case Axis::kX:
      return Eigen::Vector3d::UnitX();
    case Axis::kY:
      return Eigen::Vector3d::UnitY();
    case Axis::kZ:
      return Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::Zero();
}

std::string JointTypeName(const urdf::Joint& j) {
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    case urdf::Joint::UNKNOWN:
      break;
  }
  return "unknown";
}

bool HasRotation(const urdf::Rotation& r) {
  return std::abs(r.x) > kRotationTolerance || std::abs(r.y) > kRotationTolerance ||
         std::abs(r.z) > kRotationTolerance;
}

// urdfdom keeps a quaternion; six digits of the rpy it gives back read as typed.
std::string Rpy(const urdf::Rotation& r) {
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  r.getRPY(roll, pitch, yaw);
  return fmt::format("rpy=\"{:.6g} {:.6g} {:.6g}\"", roll + 0.0, pitch + 0.0, yaw + 0.0);
}

// --- files ---------------------------------------------------------------

// A robot's files are a few KB (the shipped URDF 8 KB); beyond these sizes a
// file is not one, and reading a device such as /dev/zero would never end.
constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;
constexpr std::size_t kMaxRolesBytes = std::size_t{1} << 20;

std::string ReadFile(const std::string& path, std::string_view kind, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  const std::string what = fmt::format("cannot read the {} file", kind);
  if (path.empty()) Fail("(no path)", what, "a file path", "an empty path", "");
  FileText f = ReadRegularFile(path, max_bytes);
  switch (f.problem) {
    case FileProblem::kNone:
      return std::move(f.text);
    case FileProblem::kMissing: {
      std::error_code ec;
      Fail(path, what, "an existing file", "no such file",
           fs::path(path).is_relative()
               ? "a relative path starts at the working directory " + fs::current_path(ec).string()
               : "check the path");
    }
    case FileProblem::kDirectory:
    case FileProblem::kSpecial:
      Fail(path, what, "a regular file", DescribeFileProblem(f), "");
    case FileProblem::kTooLarge:
      Fail(path, what, fmt::format("a file of at most {}", DescribeSize(max_bytes)), DescribeFileProblem(f),
           "a robot's URDF and role map are a few KB");
    case FileProblem::kUnreadable:
      Fail(path, what, "a readable file", f.detail, "check the file's permissions");
  }
  Fail(path, what, "a readable file", "a read error", "");
}

// --- URDF ----------------------------------------------------------------

// Collects urdfdom's error messages instead of printing them. Never destroyed, because
// console_bridge keeps a pointer to the last handler as its "previous" one.
class CaptureHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_.push_back(text);
  }
  std::vector<std::string> errors_;
};

// console_bridge's handler and level are process-wide: one parse at a time swaps them.
urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& xml, std::vector<std::string>* errors) {
  static std::mutex mutex;
  static CaptureHandler* const handler = new CaptureHandler;
  const std::lock_guard<std::mutex> lock(mutex);

  struct Restore {
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::LogLevel level = console_bridge::getLogLevel();
    ~Restore() {
      console_bridge::useOutputHandler(previous);
      console_bridge::setLogLevel(level);
    }
  } restore;
  handler->errors_.clear();
  console_bridge::useOutputHandler(handler);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  *errors = std::move(handler->errors_);
  handler->errors_.clear();
  return model;
}

// --- role map --------------------------------------------------------------

struct LegRoles {
  std::array<std::string, kJointsPerLeg> joints;
  std::string foot_link;
};

struct Roles {
  std::string body_link;
  std::array<LegRoles, 2> legs;
  SpringModel spring;
  double drive_speed_limit = 0.0;  // [rad/s]
  std::optional<ServoModel> servo;  // the role map's, for every joint
};

std::string RoleKey(int side, const char* key) {
  return fmt::format("legs.{}.{}", kSideKeys[side], key);
}

class RolesReader {
 public:
  explicit RolesReader(const std::string& path) : path_(path) {}

  std::string Where(const std::string& key) const { return path_ + ": key " + key; }

  Json Parse(const std::string& text) const {
    try {
      return Json::parse(text);
    } catch (const Json::parse_error& e) {
      // e.byte counts the bytes read, the offending one included.
      const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
      const std::size_t line = 1 + std::count(text.begin(), text.begin() + at, '\n');
      const std::size_t line_start = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
      const std::size_t column = line_start == std::string::npos ? at + 1 : at - line_start;
      std::string detail = e.what();
      const std::size_t colon = detail.find(": ", detail.find("parse error"));
      if (colon != std::string::npos) detail = detail.substr(colon + 2);
      Fail(fmt::format("{}:{}:{} (byte {})", path_, line, column, e.byte), "invalid JSON",
           fmt::format("a JSON role map (format \"{}\")", kRolesFormat), detail,
           "see docs/robot-files.md for the role map format");
    } catch (const Json::exception& e) {  // out_of_range: a number beyond a double
      std::string detail = e.what();
      if (const std::size_t close = detail.find("] "); close != std::string::npos)
        detail = detail.substr(close + 2);
      Fail(path_, "invalid JSON", "numbers a double can hold", detail, "");
    }
  }

  const Json& Object(const Json& parent, const std::string& key, const std::string& dotted) const {
    const Json& v = Member(parent, key, dotted, "an object");
    if (!v.is_object()) Fail(Where(dotted), "not an object", "an object", v.dump(), "");
    return v;
  }

  std::string String(const Json& parent, const std::string& key, const std::string& dotted,
                     const std::string& expected) const {
    const Json& v = Member(parent, key, dotted, expected);
    if (!v.is_string() || v.get_ref<const std::string&>().empty())
      Fail(Where(dotted), "not a name", expected, v.dump(), "names are non-empty JSON strings");
    return v.get<std::string>();
  }

  double Number(const Json& parent, const std::string& key, const std::string& dotted,
                const std::string& expected) const {
    const Json& v = Member(parent, key, dotted, expected);
    if (!v.is_number()) Fail(Where(dotted), "not a number", expected, v.dump(), "");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(Where(dotted), "not a finite number", expected, v.dump(), "");
    return x;
  }

  // Unknown keys are typos more often than extensions; keys starting with '_' are comments.
  void OnlyKeys(const Json& obj, std::initializer_list<std::string_view> allowed,
                const std::string& prefix) const {
    for (const auto& [key, value] : obj.items()) {
      if (!key.empty() && key.front() == '_') continue;
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      Fail(Where(prefix + key), "unknown key", "one of " + list, Quote(key),
           "check the spelling; keys starting with '_' are ignored as comments");
    }
  }

 private:
  const Json& Member(const Json& parent, const std::string& key, const std::string& dotted,
                     const std::string& expected) const {
    const auto it = parent.find(key);
    if (it == parent.end())
      Fail(Where(dotted), "missing key", expected, "no such key",
           "every key of docs/robot-files.md is required");
    return *it;
  }

  const std::string& path_;
};

Roles ParseRoles(const std::string& path, const std::string& text) {
  const RolesReader r(path);
  const Json root = r.Parse(text);
  if (!root.is_object())
    Fail(path, "not a role map", "a JSON object", std::string(root.type_name()),
         "see docs/robot-files.md for the role map format");

  const auto format_it = root.find("format");
  if (format_it == root.end() || !format_it->is_string() ||
      format_it->get_ref<const std::string&>() != kRolesFormat)
    Fail(r.Where("format"), "wrong format tag", fmt::format("\"{}\"", kRolesFormat),
         format_it == root.end() ? "no such key" : format_it->dump(),
         "this loader reads role maps of format bipedgen-roles/1");
  r.OnlyKeys(root, {"format", "body_link", "legs", "spring", "drive_speed_limit_deg_s", "servo"}, "");

  Roles roles;
  roles.body_link = r.String(root, "body_link", "body_link", "the name of the body (trunk) link");

  const Json& legs = r.Object(root, "legs", "legs");
  r.OnlyKeys(legs, {"left", "right"}, "legs.");
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = fmt::format("legs.{}", kSideKeys[side]);
    const Json& leg = r.Object(legs, kSideKeys[side], prefix);
    r.OnlyKeys(
        leg,
        {"hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll", kFootLinkKey},
        prefix + ".");
    for (const RoleSpec& spec : kRoles)
      roles.legs[side].joints[static_cast<int>(spec.role)] =
          r.String(leg, spec.key, RoleKey(side, spec.key),
                   fmt::format("the name of the {} {} joint", kSideKeys[side], spec.key));
    roles.legs[side].foot_link =
        r.String(leg, kFootLinkKey, RoleKey(side, kFootLinkKey),
                 fmt::format("the name of the {} foot link", kSideKeys[side]));
  }

  const Json& spring = r.Object(root, "spring", "spring");
  r.OnlyKeys(spring, {"k_S", "h_min", "h_max"}, "spring.");
  SpringModel& s = roles.spring;
  s.k_S = r.Number(spring, "k_S", "spring.k_S", "the foot spring constant k_S [N/m]");
  s.h_min = r.Number(spring, "h_min", "spring.h_min", "h_min [m]");
  s.h_max = r.Number(spring, "h_max", "spring.h_max", "h_max [m]");
  if (!(s.k_S > 0.0))
    Fail(r.Where("spring.k_S"), "non-positive spring constant", "k_S > 0 [N/m]",
         fmt::format("{}", s.k_S), "eq. (21): R = k_S (h_max - h)");
  if (!(s.h_min > 0.0))
    Fail(r.Where("spring.h_min"), "non-positive spring height", "h_min > 0 [m]",
         fmt::format("{}", s.h_min), "the spring works for 0 < h_min < h < h_max (eq. 21)");
  if (!(s.h_min < s.h_max))
    Fail(r.Where("spring.h_max"), "empty spring range",
         fmt::format("h_max > h_min = {} [m]", s.h_min), fmt::format("{}", s.h_max),
         "the spring works for h_min < h < h_max (eq. 21)");

  const double deg_s = r.Number(root, "drive_speed_limit_deg_s", "drive_speed_limit_deg_s",
                                "the drives' speed limit [deg/s]");
  if (!(deg_s > 0.0))
    Fail(r.Where("drive_speed_limit_deg_s"), "non-positive speed limit", "a speed > 0 [deg/s]",
         fmt::format("{}", deg_s), "");
  roles.drive_speed_limit = deg_s * std::numbers::pi / 180.0;

  // Optional: the simulation's servo gains (docs/simulate.md has the defaults).
  if (root.contains("servo")) {
    const Json& servo = r.Object(root, "servo", "servo");
    r.OnlyKeys(servo, {"kp_Nm_rad", "kd_Nm_s_rad"}, "servo.");
    ServoModel g;
    g.kp = r.Number(servo, "kp_Nm_rad", "servo.kp_Nm_rad", "the servos' stiffness kp [N m/rad]");
    g.kd = r.Number(servo, "kd_Nm_s_rad", "servo.kd_Nm_s_rad", "the servos' damping kd [N m s/rad]");
    if (!(g.kp > 0.0))
      Fail(r.Where("servo.kp_Nm_rad"), "non-positive servo stiffness", "kp > 0 [N m/rad]", fmt::format("{}", g.kp),
           "a position servo needs a stiffness; leave \"servo\" out for gains scaled to each joint's effort");
    if (!(g.kd >= 0.0))
      Fail(r.Where("servo.kd_Nm_s_rad"), "negative servo damping", "kd >= 0 [N m s/rad]", fmt::format("{}", g.kd), "");
    roles.servo = g;
  }
  return roles;
}

// --- the model ---------------------------------------------------------------

class Builder {
 public:
  Builder(const urdf::ModelInterface& urdf, const Roles& roles, const std::string& urdf_path,
          const std::string& roles_path)
      : urdf_(urdf), roles_(roles), urdf_path_(urdf_path), roles_path_(roles_path) {}

  RobotModel Build() {
    RobotModel m;
    m.name = urdf_.getName();
    m.body = Body();
    for (int side = 0; side < 2; ++side) m.legs[side] = Leg(side);
    CheckNothingElseMoves();
    CheckNoStrayMass(m);
    CheckTotalMass(m);
    m.spring = roles_.spring;
    m.drive_speed_limit = roles_.drive_speed_limit;
    return m;
  }

 private:
  std::string JointWhere(const std::string& name) const {
    return urdf_path_ + ": joint " + Quote(name);
  }
  std::string LinkWhere(const std::string& name) const {
    return urdf_path_ + ": link " + Quote(name);
  }
  std::string KeyWhere(const std::string& key) const { return roles_path_ + ": key " + key; }

  std::string MovableJointList() const {
    std::string list;
    for (const auto& [name, j] : urdf_.joints_)
      if (j->type != urdf::Joint::FIXED) list += (list.empty() ? "" : ", ") + name;
    return list;
  }

  PointMass Mass(const std::string& link_name, const std::string& what_for) const {
    const urdf::LinkConstSharedPtr link = urdf_.getLink(link_name);
    if (!link->inertial)
      Fail(LinkWhere(link_name), "link has no inertial",
           fmt::format("an <inertial> with mass > 0 ({})", what_for), "no <inertial>",
           "add <inertial><origin xyz=\"<CoM>\"/><mass value=\"<kg>\"/>...; the inertia tensor "
           "is used only by simulate, the derivation takes a point mass");
    const urdf::Inertial& in = *link->inertial;
    if (!std::isfinite(in.mass))
      Fail(LinkWhere(link_name), "mass is not finite", "a finite mass > 0 [kg]",
           fmt::format("{}", in.mass), "");
    if (!(in.mass > 0.0))
      Fail(LinkWhere(link_name), in.mass == 0.0 ? "zero mass" : "negative mass", "mass > 0 [kg]",
           fmt::format("{}", in.mass),
           "every segment of the model is a point mass; give it the segment's mass");
    if (!(in.mass >= kMinLinkMass && in.mass <= kMaxLinkMass))
      Fail(LinkWhere(link_name), "implausible mass",
           fmt::format("a link mass from {:.6g} to {:.6g} kg", kMinLinkMass, kMaxLinkMass),
           fmt::format("{:.6g} kg", in.mass),
           "check the unit (kg) and the digits; a massless link is 0 (allowed only off the model's 13 links)");
    if (!Finite(in.origin.position))
      Fail(LinkWhere(link_name), "centre of mass is not finite", "a finite inertial origin xyz",
           Xyz(in.origin.position), "");
    if (!Plausible(in.origin.position))
      Fail(LinkWhere(link_name), "implausible centre of mass",
           fmt::format("an inertial origin xyz within {:.6g} m of the link frame", kMaxLength),
           fmt::format("xyz=\"{:.6g} {:.6g} {:.6g}\"", in.origin.position.x, in.origin.position.y,
                       in.origin.position.z),
           "check the unit (m) and the digits");
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!inertia.allFinite())
      Fail(LinkWhere(link_name), "inertia is not finite", "finite ixx..izz [kg m^2]",
           fmt::format("ixx={} iyy={} izz={} ixy={} ixz={} iyz={}", in.ixx, in.iyy, in.izz, in.ixy,
                       in.ixz, in.iyz),
           "write 0 for a point mass");
    if (inertia.cwiseAbs().maxCoeff() > kMaxInertia)
      Fail(LinkWhere(link_name), "implausible inertia",
           fmt::format("|ixx..izz| at most {:.6g} kg m^2", kMaxInertia),
           fmt::format("ixx={:.6g} iyy={:.6g} izz={:.6g} ixy={:.6g} ixz={:.6g} iyz={:.6g}", in.ixx, in.iyy, in.izz,
                       in.ixy, in.ixz, in.iyz),
           "check the unit (kg m^2) and the digits; write 0 for a point mass");
    // The tensor is given in the inertial origin's axes; the model keeps the link's.
    double qx, qy, qz, qw;
    in.origin.rotation.getQuaternion(qx, qy, qz, qw);
    const Eigen::Matrix3d axes = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    return {.link = link_name,
            .mass = in.mass,
            .com = ToEigen(in.origin.position),
            .inertia = axes * inertia * axes.transpose()};
  }

  PointMass Body() const {
    const std::string& name = roles_.body_link;
    if (!urdf_.getLink(name))
      Fail(KeyWhere("body_link"), "no such link in the URDF",
           fmt::format("the name of a link in {}", urdf_path_), Quote(name),
           fmt::format("the URDF's root link is {}", Quote(urdf_.getRoot()->name)));
    return Mass(name, "the body's point mass at R");
  }

  JointModel Joint(int side, const RoleSpec& spec, const std::string& expected_parent,
                   const std::string& parent_reason) {
    const std::string key = RoleKey(side, spec.key);
    const std::string& name = roles_.legs[side].joints[static_cast<int>(spec.role)];
    const urdf::JointConstSharedPtr j = urdf_.getJoint(name);
    if (!j)
      Fail(KeyWhere(key), "no such joint in the URDF",
           fmt::format("the name of a joint in {}", urdf_path_), Quote(name),
           "joint names are case-sensitive; the URDF's movable joints are: " + MovableJointList());
    if (const auto [it, inserted] = used_joints_.emplace(name, key); !inserted)
      Fail(KeyWhere(key), "joint used for two roles",
           fmt::format("a joint not already used by {}", it->second), Quote(name),
           "each of the 12 roles needs a joint of its own");

    if (j->type != urdf::Joint::REVOLUTE)
      Fail(JointWhere(name), "joint is not revolute", "type=\"revolute\"",
           fmt::format("type=\"{}\"", JointTypeName(*j)),
           j->type == urdf::Joint::CONTINUOUS
               ? "a continuous joint has no position limits; make it revolute with a <limit>"
               : fmt::format("the {} role needs a revolute joint", spec.key));

    const Eigen::Vector3d axis = ToEigen(j->axis);
    const Eigen::Vector3d want = AxisVector(spec.axis);
    if (!axis.allFinite() || (axis - want).cwiseAbs().maxCoeff() > kAxisTolerance)
      Fail(JointWhere(name), "wrong axis",
           fmt::format("axis xyz=\"{}\" ({} for {})", Xyz(want.x(), want.y(), want.z()),
                       AxisName(spec.axis), spec.key),
           fmt::format("xyz=\"{}\"", Xyz(j->axis)),
           (axis + want).cwiseAbs().maxCoeff() <= kAxisTolerance
               ? fmt::format("a reversed axis flips the joint's sign convention (docs/model.md); use "
                             "{} and negate and swap the limits",
                             AxisName(spec.axis))
               : "yaw joints turn about +z, roll about +x, pitch about +y of the parent frame; "
                 "check the axis and the role map");

    const urdf::Pose& origin = j->parent_to_joint_origin_transform;
    if (HasRotation(origin.rotation))
      Fail(JointWhere(name), "non-zero origin rpy", "rpy=\"0 0 0\"", Rpy(origin.rotation),
           "the model's link frames stay parallel to the body's at zero angles; put the offset "
           "in xyz only");
    if (!Finite(origin.position))
      Fail(JointWhere(name), "origin is not finite", "a finite origin xyz", Xyz(origin.position),
           "");
    if (!Plausible(origin.position))
      Fail(JointWhere(name), "implausible joint offset",
           fmt::format("an origin xyz within {:.6g} m of the parent joint", kMaxLength),
           fmt::format("xyz=\"{:.6g} {:.6g} {:.6g}\"", origin.position.x, origin.position.y, origin.position.z),
           "check the unit (m) and the digits");

    if (j->parent_link_name != expected_parent)
      Fail(JointWhere(name), "joint out of chain order",
           fmt::format("parent link {} ({})", Quote(expected_parent), parent_reason),
           fmt::format("parent link {}", Quote(j->parent_link_name)),
           "each leg runs body -> hip_yaw -> hip_roll -> hip_pitch -> knee -> ankle_pitch -> "
           "ankle_roll -> foot; check the role map and the joints' <parent>");

    if (!j->limits)
      Fail(JointWhere(name), "joint has no limits", "a <limit lower upper velocity>", "none", "");
    const urdf::JointLimits& lim = *j->limits;
    if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper) || !(lim.lower < lim.upper))
      Fail(JointWhere(name), "empty or inverted limits", "lower < upper [rad]",
           fmt::format("lower=\"{}\" upper=\"{}\"", lim.lower, lim.upper),
           "lower and upper bound the joint angle [rad]; the range must not be empty");
    if (!std::isfinite(lim.velocity) || !(lim.velocity > 0.0))
      Fail(JointWhere(name), "non-positive velocity limit", "velocity > 0 [rad/s]",
           fmt::format("velocity=\"{}\"", lim.velocity), "");

    const double effort = std::isfinite(lim.effort) && lim.effort > 0.0 ? lim.effort : 0.0;
    return {.name = name,
            .role = spec.role,
            .axis = spec.axis,
            .origin_xyz = ToEigen(origin.position),
            .lower = lim.lower,
            .upper = lim.upper,
            .velocity_limit = lim.velocity,
            .effort_limit = effort,
            .servo = roles_.servo ? *roles_.servo
                     : effort > 0.0
                         ? ServoModel{.kp = effort / kServoFullEffortError,
                                      .kd = effort / kServoFullEffortError * kServoDampingTime}
                         : kFallbackServo};
  }

  FootModel Foot(const std::string& link_name) const {
    const urdf::Link& link = *urdf_.getLink(link_name);
    const std::string where = LinkWhere(link_name);
    const std::string expected = "one <collision> with a <box> geometry (the sole)";
    if (link.collision_array.empty() && !link.collision)
      Fail(where, "foot has no collision box", expected, "no <collision>",
           "the sole is the lower face of the foot's collision box");
    if (link.collision_array.size() > 1)
      Fail(where, "foot has several collisions", expected,
           fmt::format("{} <collision> elements", link.collision_array.size()),
           "keep one box: the loader cannot tell which is the sole");
    const urdf::Collision& c = *link.collision;
    if (!c.geometry || c.geometry->type != urdf::Geometry::BOX)
      Fail(where, "foot collision is not a box", expected, "another geometry",
           "the sole is the lower face of a <box>");
    const urdf::Vector3& size = static_cast<const urdf::Box&>(*c.geometry).dim;
    if (HasRotation(c.origin.rotation))
      Fail(where, "foot box is rotated", "collision origin rpy=\"0 0 0\"", Rpy(c.origin.rotation),
           "the sole lies in the foot frame's x-y plane");
    if (!Finite(size) || !Finite(c.origin.position) || !(size.x > 0.0) || !(size.y > 0.0) ||
        size.z < 0.0)
      Fail(where, "foot box has no area", "box size x > 0, y > 0, z >= 0 [m]",
           fmt::format("size=\"{}\"", Xyz(size)), "x is the sole's length, y its width");
    if (!(size.x >= kMinFootSize && size.x <= kMaxFootSize && size.y >= kMinFootSize && size.y <= kMaxFootSize &&
          size.z <= kMaxFootSize))
      Fail(where, "implausible foot size",
           fmt::format("a sole from {:.6g} to {:.6g} m long and wide, a box at most {:.6g} m high", kMinFootSize,
                       kMaxFootSize, kMaxFootSize),
           fmt::format("size=\"{:.6g} {:.6g} {:.6g}\"", size.x, size.y, size.z),
           "check the unit (m) and the digits; x is the sole's length, y its width");
    if (!Plausible(c.origin.position))
      Fail(where, "implausible foot box origin",
           fmt::format("a collision origin xyz within {:.6g} m of the foot link", kMaxLength),
           fmt::format("xyz=\"{:.6g} {:.6g} {:.6g}\"", c.origin.position.x, c.origin.position.y,
                       c.origin.position.z),
           "check the unit (m) and the digits");
    const Eigen::Vector3d sole = ToEigen(c.origin.position) - Eigen::Vector3d(0, 0, size.z / 2);
    if (!(sole.z() < 0.0))
      Fail(where, "sole not below F", "the box's lower face below the foot link origin (z < 0)",
           fmt::format("lower face at z={}", sole.z()),
           "the foot link origin is F, on the ankle roll axis; S lies h6 below it");
    return {.link = link_name, .sole_center = sole, .length_x = size.x, .width_y = size.y};
  }

  LegModel Leg(int side) {
    LegModel leg;
    leg.side = static_cast<Side>(side);
    std::string parent = roles_.body_link;
    std::string reason = "the body_link of the role map";
    const char* previous_key = "body";
    for (const RoleSpec& spec : kRoles) {
      const int i = static_cast<int>(spec.role);
      JointModel joint = Joint(side, spec, parent, reason);
      // Below the hip the joints are apart along the leg: those offsets are l2..l5.
      if (spec.role >= JointRole::kHipPitch && !(joint.origin_xyz.norm() > 0.0))
        Fail(JointWhere(joint.name), "zero-length segment",
             fmt::format("a non-zero origin xyz (the segment from the {} joint)", previous_key),
             fmt::format("xyz=\"{}\"",
                         Xyz(joint.origin_xyz.x(), joint.origin_xyz.y(), joint.origin_xyz.z())),
             "two joints at one point leave a segment of zero length; merge or move them");
      parent = urdf_.getJoint(joint.name)->child_link_name;
      reason = fmt::format("the child of {} joint {}", spec.key, Quote(joint.name));
      previous_key = spec.key;
      leg.segments[i] =
          Mass(parent, fmt::format("the point mass of the segment after {}", joint.name));
      leg.joints[i] = std::move(joint);
    }
    const std::string foot_key = RoleKey(side, kFootLinkKey);
    const std::string& foot = roles_.legs[side].foot_link;
    if (!urdf_.getLink(foot))
      Fail(KeyWhere(foot_key), "no such link in the URDF",
           fmt::format("the name of a link in {}", urdf_path_), Quote(foot), "");
    if (foot != parent)
      Fail(KeyWhere(foot_key), "foot link is not the child of the ankle roll joint", Quote(parent),
           Quote(foot), "the foot is the link the ankle_roll joint moves");
    leg.foot = Foot(foot);
    return leg;
  }

  void CheckNothingElseMoves() const {
    std::vector<std::string> extra;
    for (const auto& [name, j] : urdf_.joints_)
      if (j->type != urdf::Joint::FIXED && !used_joints_.contains(name)) extra.push_back(name);
    if (extra.empty()) return;
    std::string got;
    for (const std::string& n : extra) got += (got.empty() ? "" : ", ") + Quote(n);
    Fail(JointWhere(extra.front()), "movable joint outside the two legs",
         "only the 12 joints of the role map movable, all others fixed", got,
         "make it type=\"fixed\" or remove it");
  }

  // The model keeps only the body and the 12 segments; mass elsewhere would vanish silently.
  void CheckNoStrayMass(const RobotModel& m) const {
    std::set<std::string> kept = {m.body.link};
    for (const LegModel& leg : m.legs)
      for (const PointMass& s : leg.segments) kept.insert(s.link);
    for (const auto& [name, link] : urdf_.links_)
      if (!kept.contains(name) && link->inertial && link->inertial->mass != 0.0)
        Fail(LinkWhere(name), "mass outside the model",
             "no mass on links other than the body and the 12 leg segments",
             fmt::format("mass {}", link->inertial->mass),
             "merge it into the inertial of the link it is fixed to, or set it to 0");
  }

  void CheckTotalMass(const RobotModel& m) const {
    double total = m.body.mass;
    for (const LegModel& leg : m.legs)
      for (const PointMass& s : leg.segments) total += s.mass;
    if (!(total >= kMinTotalMass && total <= kMaxTotalMass))
      Fail(urdf_path_, "implausible total mass",
           fmt::format("a robot of {:.6g} to {:.6g} kg (the body and the 12 segments)", kMinTotalMass, kMaxTotalMass),
           fmt::format("{:.6g} kg", total), "check the links' masses (kg)");
  }

  const urdf::ModelInterface& urdf_;
  const Roles& roles_;
  const std::string& urdf_path_;
  const std::string& roles_path_;
  std::map<std::string, std::string> used_joints_;  // joint name -> role key
};

// "<name>:<line>:<column> (byte <n>)" for the byte at text[i].
std::string TextWhere(std::string_view text, std::size_t i, const std::string& name) {
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + i, '\n');
  const std::size_t line_start = text.rfind('\n', i == 0 ? 0 : i - 1);
  const std::size_t column = line_start == std::string_view::npos || i == 0 ? i + 1 : i - line_start;
  return fmt::format("{}:{}:{} (byte {})", name, line, column, i + 1);
}

// XML text is UTF-8 unless it says otherwise, and TinyXml (urdfdom's parser)
// steps over a character by the length its first byte announces: a URDF that
// ends in the middle of a character (a file cut off, or in another encoding)
// makes it read past the end of the text (AddressSanitizer, fuzz/). So the
// text is checked to be UTF-8, without NUL bytes, before any XML parser sees it.
void CheckUtf8Text(std::string_view text, const std::string& urdf_name) {
  for (std::size_t i = 0; i < text.size();) {
    if (const std::size_t n = Utf8CharLength(text, i); n > 0) {
      i += n;
      continue;
    }
    const unsigned char lead = static_cast<unsigned char>(text[i]);
    const std::size_t more = Utf8LeadLength(lead);
    Fail(TextWhere(text, i, urdf_name), "not UTF-8 text", "a URDF in UTF-8, the encoding of XML, without NUL bytes",
         lead == 0 ? "a NUL byte"
                   : fmt::format("byte 0x{:02X}{}", lead,
                                 more > 0 && i + more > text.size() ? ", a character cut off by the end of the file"
                                                                    : ""),
         "save the URDF as UTF-8 text; a file that was cut off ends in a partial character");
  }
}

// TinyXml (urdfdom's parser) parses nested elements by recursion: 10,000
// levels take seconds, 50,000 overflow the stack. A URDF nests five deep.
constexpr int kMaxXmlDepth = 256;

// Before any XML parser sees the text: the elements' nesting depth, bounded;
// no document type declaration (its entities can expand a few lines to
// gigabytes, the "billion laughs"); no xacro, which urdfdom cannot expand.
// Comments, CDATA sections, processing instructions and quoted attribute
// values are skipped; what cannot be scanned (an unterminated tag) is left
// for the parser to report.
void CheckXmlStructure(std::string_view xml, const std::string& urdf_name) {
  const auto starts = [&](std::size_t at, std::string_view s) { return xml.substr(at, s.size()) == s; };
  const auto xacro = [&](std::size_t at, const std::string& got) {
    Fail(TextWhere(xml, at, urdf_name), "unexpanded xacro", "a plain URDF", got,
         "the file is a xacro template: expand it with xacro first (xacro robot.urdf.xacro > robot.urdf)");
  };
  int depth = 0;
  for (std::size_t i = xml.find('<'); i != std::string_view::npos; i = xml.find('<', i)) {
    std::string_view end_mark;
    if (starts(i, "<!--")) end_mark = "-->";
    else if (starts(i, "<![CDATA[")) end_mark = "]]>";
    else if (starts(i, "<?")) end_mark = "?>";
    if (!end_mark.empty()) {
      const std::size_t end = xml.find(end_mark, i + 2);
      if (end == std::string_view::npos) return;
      i = end + end_mark.size();
      continue;
    }
    if (starts(i, "<!"))
      Fail(TextWhere(xml, i, urdf_name), "document type declaration in the URDF",
           "a URDF without <!DOCTYPE> or <!ENTITY> declarations", QuoteForMessage(xml.substr(i, 40), 20),
           "entities expand inside the parser (a few lines can expand to gigabytes); write their values out");
    const bool closing = starts(i, "</");
    const std::size_t name_begin = i + (closing ? 2 : 1);
    const std::size_t name_end = std::min(xml.find_first_of(" \t\r\n/>", name_begin), xml.size());
    const std::string_view name = xml.substr(name_begin, name_end - name_begin);
    if (name.starts_with("xacro:")) xacro(i, fmt::format("a <{}> element", EscapeForMessage(name, 40)));
    // To the tag's end, over quoted attribute values (which may hold '>').
    std::size_t k = name_end;
    for (char quote = 0; k < xml.size(); ++k) {
      const char c = xml[k];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        break;
      }
    }
    if (k >= xml.size()) return;
    if (!closing && xml.substr(name_end, k - name_end).find("xmlns:xacro") != std::string_view::npos)
      xacro(i, "the xmlns:xacro namespace");
    if (closing) {
      --depth;
    } else if (xml[k - 1] != '/' && ++depth > kMaxXmlDepth) {
      Fail(TextWhere(xml, i, urdf_name), "XML nested too deeply",
           fmt::format("elements nested at most {} deep (a URDF nests five)", kMaxXmlDepth),
           fmt::format("a <{}> element at depth {}", EscapeForMessage(name, 40), depth),
           "the file is not a URDF, or was generated wrongly");
    }
    i = k + 1;
  }
}

// urdfdom links each joint's parent link to its child with a shared pointer and
// never checks that the joints form a tree: a link with two parent joints is
// kept with one of them, and a loop of joints (a link its own parent, say)
// leaks every link of the loop, whether urdfdom then rejects the URDF for
// something else or returns it. So the joints are checked here first, read
// from the XML with TinyXml as urdfdom reads them (the first <parent link> and
// <child link> of each <joint> of the <robot>). Whatever cannot be read this
// way is left for urdfdom to report.
void CheckJointsFormATree(const std::string& xml, const std::string& urdf_name) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (!robot) return;
  struct Edge {
    std::string joint, parent;
  };
  std::map<std::string, Edge> parent_of;  // child link -> its parent joint and link
  std::vector<std::string> children;      // in the file's order, for the first loop
  const auto link_of = [](const TiXmlElement& joint, const char* tag) -> const char* {
    const TiXmlElement* e = joint.FirstChildElement(tag);
    return e ? e->Attribute("link") : nullptr;
  };
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* parent = link_of(*j, "parent");
    const char* child = link_of(*j, "child");
    if (!name || !parent || !child) continue;
    const auto [it, inserted] = parent_of.emplace(child, Edge{name, parent});
    if (!inserted)
      Fail(urdf_name + ": link " + Quote(child), "link with two parent joints",
           "each link the child of one joint at most (a URDF is a tree)",
           fmt::format("the child of joints {} and {}", Quote(it->second.joint), Quote(name)),
           "remove one of the joints, or give it a link of its own");
    children.push_back(child);
  }
  // With one parent each, walking up from a link ends at a root, at a link an
  // earlier walk went through, or at a link of this walk: a loop. Each link is
  // walked through once.
  std::map<std::string, std::size_t> walked;  // link -> the walk that went through it
  for (std::size_t walk = 0; walk < children.size(); ++walk) {
    std::string at = children[walk];
    while (!walked.contains(at)) {
      walked.emplace(at, walk);
      const auto it = parent_of.find(at);
      if (it == parent_of.end()) break;
      at = it->second.parent;
    }
    if (walked.at(at) != walk || !parent_of.contains(at)) continue;
    // `at` is on the loop: go round it once for the message.
    std::string chain = Quote(at), joints;
    int count = 0;
    std::string link = at;
    do {
      const Edge& up = parent_of.at(link);
      joints = Quote(up.joint) + (count++ ? ", " : "") + joints;
      link = up.parent;
      chain = Quote(link) + " -> " + chain;
    } while (link != at);
    Fail(urdf_name + ": joint " + Quote(parent_of.at(at).joint), "joints form a loop",
         "a tree of links, none below itself",
         fmt::format("the links {} ({} {})", chain, count == 1 ? "joint" : "joints", joints),
         "a URDF is a tree from one root link; remove the joint that closes the loop");
  }
}

// The URDF as urdfdom reads it, or an InputError naming `urdf_name`.
urdf::ModelInterfaceSharedPtr CheckedUrdf(const std::string& xml, const std::string& urdf_name) {
  CheckUtf8Text(xml, urdf_name);
  CheckXmlStructure(xml, urdf_name);
  CheckJointsFormATree(xml, urdf_name);
  std::vector<std::string> errors;
  urdf::ModelInterfaceSharedPtr urdf = ParseUrdf(xml, &errors);
  std::string got;
  for (const std::string& e : errors) got += (got.empty() ? "" : "; ") + e;
  if (!urdf)
    Fail(urdf_name, "urdfdom rejected the URDF", "a valid URDF <robot>",
         got.empty() ? "a parse failure" : got,
         "check that the file is well-formed XML and that every joint names existing links");
  // urdfdom logs some bad values (a mass of "nan") and goes on with 0 in their place.
  if (!errors.empty())
    Fail(urdf_name, "urdfdom reported errors", "a URDF urdfdom reads without errors", got,
         "urdfdom replaces a value it cannot read by 0; fix the values it names");
  return urdf;
}

RobotModel Assemble(const urdf::ModelInterface& urdf, const Roles& roles,
                    const std::string& urdf_name, const std::string& roles_name) {
  RobotModel m = Builder(urdf, roles, urdf_name, roles_name).Build();
  m.urdf_path = urdf_name;
  m.roles_path = roles_name;
  return m;
}

}  // namespace

std::string DefaultRolesPath(const std::string& urdf_path) {
  return std::filesystem::path(urdf_path).replace_extension(".roles.json").string();
}

// The role map is read only once the URDF has parsed, so a broken URDF is the
// error reported even when the role map is missing too.
RobotModel LoadRobot(const std::string& urdf_path, const std::string& roles_path) {
  const std::string roles_file = roles_path.empty() ? DefaultRolesPath(urdf_path) : roles_path;
  const urdf::ModelInterfaceSharedPtr urdf = CheckedUrdf(ReadFile(urdf_path, "URDF", kMaxUrdfBytes), urdf_path);
  const Roles roles = ParseRoles(roles_file, ReadFile(roles_file, "role map", kMaxRolesBytes));
  return Assemble(*urdf, roles, urdf_path, roles_file);
}

RobotModel ParseRobot(std::string_view urdf_xml, std::string_view roles_json,
                      const std::string& urdf_name, const std::string& roles_name) {
  const urdf::ModelInterfaceSharedPtr urdf = CheckedUrdf(std::string(urdf_xml), urdf_name);
  const Roles roles = ParseRoles(roles_name, std::string(roles_json));
  return Assemble(*urdf, roles, urdf_name, roles_name);
}

}  // namespace bipedgen::model
