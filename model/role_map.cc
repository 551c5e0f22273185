#include <bipedgen/model/role_map.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string_view>

#include <bipedgen/model/loader_support.h>

namespace bipedgen::model::loader {
namespace {

using Json = nlohmann::json;

constexpr std::string_view kRolesFormat = "bipedgen-roles/1";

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


Eigen::Vector3d Vector(const RolesReader& r, const Json& parent, const std::string& key, const std::string& dotted,
                       const std::string& expected) {
  const auto it = parent.find(key);
  if (it == parent.end() || !it->is_array() || it->size() != 3 ||
      !std::all_of(it->begin(), it->end(), [](const Json& v) { return v.is_number(); }))
    Fail(r.Where(dotted), "not a vector", expected, it == parent.end() ? "no such key" : it->dump(),
         "write three numbers, [x, y, z]");
  const Eigen::Vector3d v((*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>());
  if (!v.allFinite()) Fail(r.Where(dotted), "not a vector", expected, it->dump(), "");
  return v;
}

// The sole: its size, and its centre (and normal) or a link marking it.
RoleSole ParseSole(const RolesReader& r, const Json& leg, int side) {
  const std::string key = RoleKey(side, "sole");
  const Json& j = r.Object(leg, "sole", key);
  r.OnlyKeys(j, {"length_m", "width_m", "center_m", "normal", "link"}, key + ".");
  RoleSole s;
  s.length = r.Number(j, "length_m", key + ".length_m", "the sole's length along x [m]");
  s.width = r.Number(j, "width_m", key + ".width_m", "the sole's width along y [m]");
  const bool has_center = j.contains("center_m"), has_link = j.contains("link");
  if (has_center == has_link)
    Fail(r.Where(key), "sole needs its centre or its link", "one of center_m or link",
         has_center ? "both" : "neither", "center_m is S in the foot link's frame; link names a link fixed at S");
  if (has_center) {
    s.center = Vector(r, j, "center_m", key + ".center_m", "S in the foot link's frame [m], [x, y, z]");
    if (j.contains("normal")) s.normal = Vector(r, j, "normal", key + ".normal", "the sole's normal, [x, y, z]");
    if (!(s.normal.norm() > 0.0))
      Fail(r.Where(key + ".normal"), "not a vector", "a non-zero normal", Xyz(s.normal), "");
    s.normal.normalize();
  } else {
    if (j.contains("normal"))
      Fail(r.Where(key + ".normal"), "unknown key", "no normal beside link (the link's z is the normal)", "normal",
           "");
    s.link = r.String(j, "link", key + ".link", "the name of a link fixed to the foot at the sole");
  }
  return s;
}

}  // namespace

std::string RoleKey(int side, const char* key) { return fmt::format("legs.{}.{}", kSideKeys[side], key); }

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
  r.OnlyKeys(root, {"format", "body_link", "legs", "spring", "drive_speed_limit_deg_s", "servo", "pose", "limits"},
             "");

  Roles roles;
  roles.path = path;
  roles.body_link = r.String(root, "body_link", "body_link", "the name of the body (trunk) link");

  const Json& legs = r.Object(root, "legs", "legs");
  r.OnlyKeys(legs, {"left", "right"}, "legs.");
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = fmt::format("legs.{}", kSideKeys[side]);
    const Json& leg = r.Object(legs, kSideKeys[side], prefix);
    r.OnlyKeys(
        leg,
        {"hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll", kFootLinkKey, "sole"},
        prefix + ".");
    for (const RoleSpec& spec : kRoles)
      roles.legs[side].joints[static_cast<int>(spec.role)] =
          r.String(leg, spec.key, RoleKey(side, spec.key),
                   fmt::format("the name of the {} {} joint", kSideKeys[side], spec.key));
    roles.legs[side].foot_link =
        r.String(leg, kFootLinkKey, RoleKey(side, kFootLinkKey),
                 fmt::format("the name of the {} foot link", kSideKeys[side]));
    if (leg.contains("sole")) roles.legs[side].sole = ParseSole(r, leg, side);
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
  if (root.contains("pose")) {
    const Json& pose = r.Object(root, "pose", "pose");
    for (const auto& [joint, value] : pose.items()) {
      if (!joint.empty() && joint.front() == '_') continue;
      roles.pose[joint] = r.Number(pose, joint, "pose." + joint, "the joint's angle [rad] (or position [m])");
    }
  }
  if (root.contains("limits")) {
    const Json& limits = r.Object(root, "limits", "limits");
    for (const auto& [joint, value] : limits.items()) {
      if (!joint.empty() && joint.front() == '_') continue;
      const std::string key = "limits." + joint;
      const Json& l = r.Object(limits, joint, key);
      r.OnlyKeys(l, {"lower", "upper", "velocity", "effort"}, key + ".");
      RoleLimits out;
      out.lower = r.Number(l, "lower", key + ".lower", "the lower position limit [rad]");
      out.upper = r.Number(l, "upper", key + ".upper", "the upper position limit [rad]");
      out.velocity = r.Number(l, "velocity", key + ".velocity", "the velocity limit [rad/s]");
      if (l.contains("effort")) out.effort = r.Number(l, "effort", key + ".effort", "the effort limit [N m]");
      roles.limits[joint] = out;
    }
  }
  return roles;
}


}  // namespace bipedgen::model::loader
