#include <bipedgen/simulate/mjcf.h>

#include <fmt/format.h>

#include <cmath>
#include <string_view>

#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/rigid_inertia.h>

namespace bipedgen::simulate {
namespace {

using model::Side;

const char* SideTag(Side s) { return s == Side::kLeft ? "L" : "R"; }

// Names come from the URDF: escaped for an XML attribute.
std::string Xml(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Vec(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", v.x(), v.y(), v.z()); }

std::string Numbers(const std::vector<double>& v) {
  std::string s;
  for (const double x : v) {
    if (!s.empty()) s += ' ';
    s += fmt::format("{}", x);
  }
  return s;
}

// <inertial>: the URDF's tensor where it has one, else a small sphere's.
std::string Inertial(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia) {
  if (inertia.cwiseAbs().maxCoeff() > 0.0)
    return fmt::format(R"(<inertial pos="{}" mass="{}" fullinertia="{} {} {} {} {} {}"/>)", Vec(com), mass,
                       inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1), inertia(0, 2), inertia(1, 2));
  const double i = 0.4 * mass * kPointMassRadius * kPointMassRadius;
  return fmt::format(R"(<inertial pos="{}" mass="{}" diaginertia="{} {} {}"/>)", Vec(com), mass, i, i, i);
}

// A thin capsule from the body's origin to the next joint, and a sphere at
// the centre of mass: for MuJoCo's viewer only (they collide with nothing).
std::string Visuals(const Eigen::Vector3d& next, const Eigen::Vector3d& com, std::string_view indent) {
  std::string s;
  if (next.norm() > 1e-9)
    s += fmt::format("{}<geom type=\"capsule\" fromto=\"0 0 0 {}\" size=\"0.004\" class=\"visual\"/>\n", indent,
                     Vec(next));
  s += fmt::format("{}<geom type=\"sphere\" pos=\"{}\" size=\"{}\" class=\"visual\"/>\n", indent, Vec(com),
                   kPointMassRadius);
  return s;
}

// inertias: the segments' tensors a body can have (model::RigidInertias); an
// implausible one is simulated as the point mass the derivation takes.
std::string Leg(const model::RobotModel& robot, Side side, const MjcfOptions& o,
                const model::SegmentInertias& inertias) {
  const model::LegModel& leg = robot.leg(side);
  std::string s;
  std::string indent = "      ";
  // Along the URDF's chain, whatever the roles' order (the G1: hip pitch first).
  for (int k = 0; k < model::kJointsPerLeg; ++k) {
    const int role = static_cast<int>(leg.chain[k]);
    const model::JointModel& j = leg.joints[role];
    const model::PointMass& seg = leg.segments[role];
    const Eigen::Matrix3d& inertia = inertias.tensor[model::SideIndex(side)][role];
    const bool foot = k == model::kJointsPerLeg - 1;
    const Eigen::Vector3d next =
        foot ? leg.foot.sole_center : leg.joints[static_cast<int>(leg.chain[k + 1])].origin_xyz;
    s += fmt::format("{}<body name=\"{}\" pos=\"{}\">\n", indent, Xml(seg.link), Vec(j.origin_xyz));
    indent += "  ";
    s += fmt::format("{}<joint name=\"{}\" type=\"hinge\" axis=\"{}\" limited=\"true\" range=\"{} {}\"/>\n", indent,
                     Xml(j.name), Vec(j.axis_vector), j.lower, j.upper);
    if (!foot) {
      s += indent + Inertial(seg.mass, seg.com, inertia) + "\n";
      s += Visuals(next, seg.com, indent);
      continue;
    }
    // The foot: F at its origin; the sole plate below it on the spring.
    const model::FootModel& f = leg.foot;
    const double m_sole = kSoleMassFraction * seg.mass, m_foot = seg.mass - m_sole;
    const Eigen::Vector3d com = (seg.mass * seg.com - m_sole * f.sole_center) / m_foot;
    const double travel = robot.spring.h_max - robot.spring.h_min;
    s += indent + Inertial(m_foot, com, inertia) + "\n";
    s += Visuals(next, com, indent);
    s += fmt::format("{}<site name=\"{}\"/>\n", indent, FSiteName(side));
    s += fmt::format("{}<body name=\"{}\" pos=\"{}\">\n", indent, SoleBodyName(side), Vec(f.sole_center));
    const std::string in2 = indent + "  ";
    // Sliding down from the compressed stop (0) to the spring's rest length
    // (travel): eq. (21), R = k_S (h_max - h); critically damped on the plate.
    s += fmt::format(
        "{}<joint name=\"{}\" type=\"slide\" axis=\"0 0 -1\" limited=\"true\" range=\"0 {}\" stiffness=\"{}\" "
        "springref=\"{}\" damping=\"{}\" solreflimit=\"{} 1\"/>\n",
        in2, SpringJointName(side), travel, robot.spring.k_S, travel, 2.0 * std::sqrt(robot.spring.k_S * m_sole),
        2.0 * o.timestep);
    s += in2 + Inertial(m_sole, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()) + "\n";
    s += fmt::format("{}<site name=\"{}\"/>\n", in2, SSiteName(side));
    s += fmt::format(
        "{}<geom name=\"{}\" type=\"box\" pos=\"0 0 {}\" size=\"{} {} {}\" contype=\"2\" conaffinity=\"1\" "
        "condim=\"3\" friction=\"{} 0.005 0.0001\" solref=\"{} {}\" rgba=\"0.2 0.4 0.8 1\"/>\n",
        in2, SoleGeomName(side), kSoleThickness / 2, f.length_x / 2, f.width_y / 2, kSoleThickness / 2, o.friction,
        o.contact_time_constant, o.contact_damping_ratio);
    s += indent + "</body>\n";
  }
  for (int i = 0; i < model::kJointsPerLeg; ++i) {
    indent.resize(indent.size() - 2);
    s += indent + "</body>\n";
  }
  return s;
}

}  // namespace

std::string SoleBodyName(Side side) { return fmt::format("{}_sole", SideTag(side)); }
std::string SoleGeomName(Side side) { return fmt::format("{}_sole_plate", SideTag(side)); }
std::string SpringJointName(Side side) { return fmt::format("{}_foot_spring", SideTag(side)); }
std::string FSiteName(Side side) { return fmt::format("F_{}", SideTag(side)); }
std::string SSiteName(Side side) { return fmt::format("S_{}", SideTag(side)); }

std::string BuildMjcf(const model::RobotModel& robot, const MjcfOptions& o, const std::vector<Keyframe>& keyframes) {
  std::string s;
  s += fmt::format("<mujoco model=\"{}\">\n", Xml(robot.name));
  s += "  <!-- Written by bipedgen simulate from the robot's URDF and role map (docs/simulate.md). -->\n";
  s += "  <compiler angle=\"radian\" balanceinertia=\"true\"/>\n";
  s += fmt::format("  <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"implicit\" cone=\"pyramidal\"/>\n",
                   o.timestep, model::kGravityZ);
  s += "  <default>\n";
  s += "    <default class=\"visual\"><geom contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\"0.7 0.7 0.7 1\"/></default>\n";
  s += "  </default>\n";
  s += "  <worldbody>\n";
  s += "    <light pos=\"0 0 3\" dir=\"0 0 -1\"/>\n";
  s += fmt::format(
      "    <geom name=\"floor\" type=\"plane\" size=\"0 0 0.05\" contype=\"1\" conaffinity=\"2\" condim=\"3\" "
      "friction=\"{} 0.005 0.0001\" solref=\"{} {}\" rgba=\"0.8 0.8 0.8 1\"/>\n",
      o.friction, o.contact_time_constant, o.contact_damping_ratio);
  const model::PointMass& body = robot.body;
  s += fmt::format("    <body name=\"{}\">\n", Xml(body.link));
  s += fmt::format("      <freejoint name=\"{}\"/>\n", kBaseJointName);
  s += "      " + Inertial(body.mass, body.com, body.inertia) + "\n";
  const auto hip = [&robot](Side s) { return robot.leg(s).joints[static_cast<int>(robot.leg(s).chain[0])].origin_xyz; };
  const Eigen::Vector3d hip_l = hip(Side::kLeft), hip_r = hip(Side::kRight);
  s += fmt::format("      <geom type=\"capsule\" fromto=\"{} {}\" size=\"0.006\" class=\"visual\"/>\n", Vec(hip_l),
                   Vec(hip_r));
  s += Visuals(Eigen::Vector3d::Zero(), body.com, "      ");
  const model::SegmentInertias inertias = model::RigidInertias(robot);
  s += Leg(robot, Side::kLeft, o, inertias);
  s += Leg(robot, Side::kRight, o, inertias);
  s += "    </body>\n";
  s += "  </worldbody>\n";
  // Position servos: kp ctrl - kp q - kd qd, within the URDF's effort limit.
  s += "  <actuator>\n";
  for (const model::LegModel& leg : robot.legs)
    for (const model::JointModel& j : leg.joints) {
      const model::ServoModel& sv = j.servo;
      std::string limit = j.effort_limit > 0.0
                              ? fmt::format(" forcelimited=\"true\" forcerange=\"{} {}\"", -j.effort_limit, j.effort_limit)
                              : std::string();
      s += fmt::format(
          "    <general name=\"{}\" joint=\"{}\" gaintype=\"fixed\" gainprm=\"{}\" biastype=\"affine\" "
          "biasprm=\"0 {} {}\"{}/>\n",
          Xml(j.name), Xml(j.name), sv.kp, -sv.kp, -sv.kd, limit);
    }
  s += "  </actuator>\n";
  if (!keyframes.empty()) {
    s += "  <keyframe>\n";
    for (const Keyframe& k : keyframes)
      s += fmt::format("    <key time=\"{}\" qpos=\"{}\" qvel=\"{}\" ctrl=\"{}\"/>\n", k.time, Numbers(k.qpos),
                       Numbers(k.qvel), Numbers(k.ctrl));
    s += "  </keyframe>\n";
  }
  s += "</mujoco>\n";
  return s;
}

}  // namespace bipedgen::simulate
