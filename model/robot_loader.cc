#include <bipedgen/model/robot_loader.h>

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <set>
#include <string_view>
#include <vector>

#include <bipedgen/model/input_file.h>
#include <bipedgen/model/leg_chain.h>
#include <bipedgen/model/link_masses.h>
#include <bipedgen/model/loader_support.h>
#include <bipedgen/model/robot_kinematics.h>
#include <bipedgen/model/role_map.h>
#include <bipedgen/model/urdf_checks.h>

namespace bipedgen::model {
namespace {

using loader::Fail;
using loader::Quote;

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


// The body, both legs, the links outside the legs lumped into the body.
RobotModel Assemble(const urdf::ModelInterface& urdf, const loader::Roles& roles, const std::string& urdf_name,
                    const std::string& roles_name) {
  RobotModel m;
  m.name = urdf.getName();
  m.urdf_path = urdf_name;
  m.roles_path = roles_name;
  if (!urdf.getLink(roles.body_link))
    Fail(roles.KeyWhere("body_link"), "no such link in the URDF", fmt::format("the name of a link in {}", urdf_name),
         Quote(roles.body_link), fmt::format("the URDF's root link is {}", Quote(urdf.getRoot()->name)));
  std::map<std::string, std::string> used_joints;
  for (int side = 0; side < 2; ++side) m.legs[side] = loader::ReadLeg(urdf, roles, side, urdf_name, &used_joints);
  // y points to the left (docs/model.md): the kernels' left and right legs, and
  // the sway's sign, rest on it.
  const auto hip = [&m](int side) -> const JointModel& { return m.legs[side].joints[static_cast<int>(m.legs[side].chain[0])]; };
  if (!(hip(0).origin_xyz.y() > hip(1).origin_xyz.y()))
    Fail(urdf_name + ": joint '" + hip(0).name + "'", "the left hip is not on the left",
         "the left leg's first joint at a larger y than the right's (y points to the left, docs/model.md)",
         fmt::format("y = {} (left, '{}') and {} (right, '{}')", hip(0).origin_xyz.y(), hip(0).name,
                     hip(1).origin_xyz.y(), hip(1).name),
         "swap the legs in the role map");
  std::set<std::string> leg_roots, leg_joints;
  for (const LegModel& leg : m.legs) leg_roots.insert(leg.joints[static_cast<int>(leg.chain[0])].name);
  // A leg's joints: its first one and every joint below it.
  for (const std::string& root : leg_roots) {
    std::vector<std::string> todo = {root};
    while (!todo.empty()) {
      const urdf::JointConstSharedPtr j = urdf.getJoint(todo.back());
      todo.pop_back();
      leg_joints.insert(j->name);
      for (const urdf::JointSharedPtr& below : urdf.getLink(j->child_link_name)->child_joints)
        todo.push_back(below->name);
    }
  }
  for (const auto& [name, angle] : roles.limits)
    if (!used_joints.contains(name))
      Fail(roles.KeyWhere("limits." + name), "limits for a joint outside the legs' roles",
           "the name of one of the 12 role joints", Quote(name),
           "the role map's limits replace those of the legs' joints; the other joints keep their pose");
  m.body = loader::LumpBody(urdf, roles.body_link, leg_roots, leg_joints, roles.pose, roles_name, urdf_name,
                            &m.body_links);
  const double total = m.TotalMass();
  if (!(total >= loader::kMinTotalMass && total <= loader::kMaxTotalMass))
    Fail(urdf_name, "implausible total mass",
         fmt::format("a robot of {:.6g} to {:.6g} kg (the body and the 12 segments)", loader::kMinTotalMass,
                     loader::kMaxTotalMass),
         fmt::format("{:.6g} kg", total), "check the links' masses (kg)");
  for (LegModel& leg : m.legs) {
    // From the leg's first joint to its sole centre, at the zero pose.
    const double reach =
        (LegForward(leg, LegAngles{}).S - leg.joints[static_cast<int>(leg.chain[0])].origin_xyz).norm();
    for (JointModel& j : leg.joints)
      if (j.servo.kp == 0.0) j.servo = WeightServo(total, reach);
  }
  m.spring = roles.spring;
  m.drive_speed_limit = roles.drive_speed_limit;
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
  const urdf::ModelInterfaceSharedPtr urdf = loader::CheckedUrdf(ReadFile(urdf_path, "URDF", kMaxUrdfBytes), urdf_path);
  const loader::Roles roles = loader::ParseRoles(roles_file, ReadFile(roles_file, "role map", kMaxRolesBytes));
  return Assemble(*urdf, roles, urdf_path, roles_file);
}

RobotModel ParseRobot(std::string_view urdf_xml, std::string_view roles_json,
                      const std::string& urdf_name, const std::string& roles_name) {
  const urdf::ModelInterfaceSharedPtr urdf = loader::CheckedUrdf(std::string(urdf_xml), urdf_name);
  const loader::Roles roles = loader::ParseRoles(roles_name, std::string(roles_json));
  return Assemble(*urdf, roles, urdf_name, roles_name);
}

}  // namespace bipedgen::model
