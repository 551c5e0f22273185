#include <bipedgen/model/leg_chain.h>

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <bipedgen/model/foot_sole.h>
#include <bipedgen/model/link_masses.h>
#include <bipedgen/model/loader_support.h>

namespace bipedgen::model::loader {
namespace {

// A role's joint turns within 45 degrees of the role's axis (either sign):
// further off, the role map has most likely named the wrong joint.
const double kMinRoleAlignment = std::cos(std::numbers::pi / 4);

class LegReader {
 public:
  LegReader(const urdf::ModelInterface& urdf, const Roles& roles, int side, const std::string& urdf_path)
      : urdf_(urdf), roles_(roles), side_(side), urdf_path_(urdf_path) {}

  LegModel Read(std::map<std::string, std::string>* used_joints) {
    LegModel leg;
    leg.side = static_cast<Side>(side_);
    std::array<urdf::JointConstSharedPtr, kJointsPerLeg> joints;
    for (const RoleSpec& spec : kRoles) joints[static_cast<int>(spec.role)] = Named(spec, used_joints);

    // Down the URDF from the body: each link's next role joint, whatever its role.
    std::string parent = roles_.body_link;
    std::string reason = "the body_link of the role map";
    std::array<bool, kJointsPerLeg> placed{};
    for (int step = 0; step < kJointsPerLeg; ++step) {
      int next = -1;
      for (int r = 0; r < kJointsPerLeg; ++r) {
        if (placed[r] || joints[r]->parent_link_name != parent) continue;
        if (next >= 0) OutOfOrder(*joints[r], parent, reason);  // a fork: two role joints on one link
        next = r;
      }
      if (next < 0)
        for (int r = 0; r < kJointsPerLeg; ++r)
          if (!placed[r]) OutOfOrder(*joints[r], parent, reason);
      placed[next] = true;
      leg.chain[step] = kRoles[next].role;
      parent = joints[next]->child_link_name;
      reason = fmt::format("the child of {} joint {}", kRoles[next].key, Quote(joints[next]->name));
    }

    // Along the chain: each joint's frame at the zero pose, in the body's axes.
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // the parent link's frame in the body's
    for (const JointRole role : leg.chain) {
      const int r = static_cast<int>(role);
      const RoleSpec& spec = kRoles[r];
      const urdf::Joint& j = *joints[r];
      leg.joints[r] = Joint(spec, j, axes);
      if (!(leg.joints[r].origin_xyz.cwiseAbs().maxCoeff() <= kMaxLength))  // turned, a component can grow
        Fail(JointWhere(j.name), "implausible joint offset",
             fmt::format("an offset within {:.6g} m along each of the body's axes", kMaxLength),
             Xyz(leg.joints[r].origin_xyz), "check the unit (m) and the digits");
      axes = axes * ToEigen(j.parent_to_joint_origin_transform.rotation);
      leg.joints[r].axis_vector = Turn(axes, ToEigen(j.axis).normalized());
      CheckRoleAxis(spec, j, leg.joints[r].axis_vector);
      leg.segments[r] = Segment(j.child_link_name, axes, joints);
    }

    const std::string foot_key = RoleKey(side_, kFootLinkKey);
    const std::string& foot = roles_.legs[side_].foot_link;
    if (!urdf_.getLink(foot))
      Fail(roles_.KeyWhere(foot_key), "no such link in the URDF", fmt::format("the name of a link in {}", urdf_path_),
           Quote(foot), "");
    if (foot != parent)
      Fail(roles_.KeyWhere(foot_key), "foot link is not the child of the ankle roll joint", Quote(parent), Quote(foot),
           "the foot is the link the last joint of the leg moves (the ankle roll joint in the paper's order)");
    leg.foot = ReadSole(urdf_, foot, axes, roles_.legs[side_], side_, roles_, urdf_path_);
    return leg;
  }

 private:
  std::string JointWhere(const std::string& name) const { return urdf_path_ + ": joint " + Quote(name); }

  std::string MovableJointList() const {
    std::string list;
    for (const auto& [name, j] : urdf_.joints_)
      if (Movable(*j)) list += (list.empty() ? "" : ", ") + name;
    return list;
  }

  urdf::JointConstSharedPtr Named(const RoleSpec& spec, std::map<std::string, std::string>* used_joints) const {
    const std::string key = RoleKey(side_, spec.key);
    const std::string& name = roles_.legs[side_].joints[static_cast<int>(spec.role)];
    const urdf::JointConstSharedPtr j = urdf_.getJoint(name);
    if (!j)
      Fail(roles_.KeyWhere(key), "no such joint in the URDF", fmt::format("the name of a joint in {}", urdf_path_),
           Quote(name), "joint names are case-sensitive; the URDF's movable joints are: " + MovableJointList());
    if (const auto [it, inserted] = used_joints->emplace(name, key); !inserted)
      Fail(roles_.KeyWhere(key), "joint used for two roles", fmt::format("a joint not already used by {}", it->second),
           Quote(name), "each of the 12 roles needs a joint of its own");
    return j;
  }

  [[noreturn]] void OutOfOrder(const urdf::Joint& j, const std::string& parent, const std::string& reason) const {
    Fail(JointWhere(j.name), "joint out of chain order",
         fmt::format("parent link {} ({})", Quote(parent), reason),
         fmt::format("parent link {}", Quote(j.parent_link_name)),
         "each leg is one chain of its six role joints (in any order) from the body to the foot, "
         "each joint's <parent> the previous one's <child>; check the role map and the joints' <parent>");
  }

  // The joint's checks and values; `axes` is its parent link's frame in the body's.
  JointModel Joint(const RoleSpec& spec, const urdf::Joint& j, const Eigen::Matrix3d& axes) const {
    const std::string& name = j.name;
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS)
      Fail(JointWhere(name), "joint is not revolute", "type=\"revolute\" or type=\"continuous\"",
           fmt::format("type=\"{}\"", JointTypeName(j)), fmt::format("the {} role needs a turning joint", spec.key));
    const Eigen::Vector3d axis = ToEigen(j.axis);
    if (!axis.allFinite() || std::abs(axis.norm() - 1.0) > kDirectionTolerance)
      Fail(JointWhere(name), "wrong axis", "a unit axis xyz", fmt::format("xyz=\"{}\"", Xyz(j.axis)),
           "write the axis as a unit vector");
    const urdf::Pose& origin = j.parent_to_joint_origin_transform;
    if (!Finite(origin.position))
      Fail(JointWhere(name), "origin is not finite", "a finite origin xyz", Xyz(origin.position), "");
    if (!Plausible(origin.position))
      Fail(JointWhere(name), "implausible joint offset",
           fmt::format("an origin xyz within {:.6g} m of the parent joint", kMaxLength),
           fmt::format("xyz=\"{:.6g} {:.6g} {:.6g}\"", origin.position.x, origin.position.y, origin.position.z),
           "check the unit (m) and the digits");

    double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
    if (j.limits && std::isfinite(j.limits->effort) && j.limits->effort > 0.0) effort = j.limits->effort;
    const std::string limits_key = "limits." + name;
    if (const auto it = roles_.limits.find(name); it != roles_.limits.end()) {
      const RoleLimits& l = it->second;
      if (!(l.lower < l.upper))
        Fail(roles_.KeyWhere(limits_key), "empty or inverted limits", "lower < upper [rad]",
             fmt::format("lower {} upper {}", l.lower, l.upper), "");
      if (!(l.velocity > 0.0))
        Fail(roles_.KeyWhere(limits_key + ".velocity"), "non-positive velocity limit", "velocity > 0 [rad/s]",
             fmt::format("{}", l.velocity), "");
      lower = l.lower, upper = l.upper, velocity = l.velocity;
      if (l.effort) effort = *l.effort > 0.0 ? *l.effort : 0.0;
    } else if (j.type == urdf::Joint::CONTINUOUS) {
      Fail(JointWhere(name), "continuous joint without limits",
           fmt::format("its limits in the role map, key {}", limits_key), "type=\"continuous\" and no limits there",
           fmt::format("add \"limits\": {{\"{}\": {{\"lower\": <rad>, \"upper\": <rad>, \"velocity\": <rad/s>}}}} "
                       "to the role map (docs/robot-files.md)",
                       name));
    } else {
      if (!j.limits) Fail(JointWhere(name), "joint has no limits", "a <limit lower upper velocity>", "none", "");
      const urdf::JointLimits& lim = *j.limits;
      if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper) || !(lim.lower < lim.upper))
        Fail(JointWhere(name), "empty or inverted limits", "lower < upper [rad]",
             fmt::format("lower=\"{}\" upper=\"{}\"", lim.lower, lim.upper),
             "lower and upper bound the joint angle [rad]; the range must not be empty");
      if (!std::isfinite(lim.velocity) || !(lim.velocity > 0.0))
        Fail(JointWhere(name), "non-positive velocity limit", "velocity > 0 [rad/s]",
             fmt::format("velocity=\"{}\"", lim.velocity), "");
      lower = lim.lower, upper = lim.upper, velocity = lim.velocity;
    }
    return {.name = name,
            .role = spec.role,
            .axis = spec.axis,
            .axis_vector = UnitVector(spec.axis),
            .origin_xyz = Turn(axes, ToEigen(origin.position)),
            .lower = lower,
            .upper = upper,
            .velocity_limit = velocity,
            .effort_limit = effort,
            // Without an effort limit, kp 0 here: the loader gives it WeightServo once the mass is known.
            .servo = roles_.servo ? *roles_.servo : effort > 0.0 ? EffortServo(effort) : ServoModel{}};
  }

  void CheckRoleAxis(const RoleSpec& spec, const urdf::Joint& j, const Eigen::Vector3d& axis) const {
    if (std::abs(axis.dot(UnitVector(spec.axis))) >= kMinRoleAlignment) return;
    const char* names[] = {"x", "y", "z"};
    Fail(JointWhere(j.name), "wrong axis",
         fmt::format("an axis within 45 deg of the body's {} at the zero pose (the {} role)",
                     names[static_cast<int>(spec.axis)], spec.key),
         fmt::format("xyz=\"{}\", {} in the body's axes", Xyz(j.axis), Xyz(axis)),
         "yaw joints turn about z, roll about x, pitch about y (either sign); check the role map");
  }

  // The child link of a role joint with the links fixed below it, in its model frame.
  PointMass Segment(const std::string& link, const Eigen::Matrix3d& axes,
                    const std::array<urdf::JointConstSharedPtr, kJointsPerLeg>& joints) const {
    std::set<std::string> role_joints;
    for (const urdf::JointConstSharedPtr& j : joints) role_joints.insert(j->name);
    std::vector<PointMass> parts = {
        Moved(LinkMass(urdf_, link, urdf_path_, true, fmt::format("the point mass of the segment {}", Quote(link))),
              Frame{axes, Eigen::Vector3d::Zero()})};
    for (const auto& [name, f] : FixedDescendants(urdf_, link, role_joints, urdf_path_))
      parts.push_back(Moved(LinkMass(urdf_, name, urdf_path_, false, ""), Frame{axes, Eigen::Vector3d::Zero()} * f));
    return PlausiblyPlaced(Lumped(link, parts), urdf_path_);
  }

  const urdf::ModelInterface& urdf_;
  const Roles& roles_;
  const int side_;
  const std::string& urdf_path_;
};

}  // namespace

LegModel ReadLeg(const urdf::ModelInterface& urdf, const Roles& roles, int side, const std::string& urdf_path,
                 std::map<std::string, std::string>* used_joints) {
  return LegReader(urdf, roles, side, urdf_path).Read(used_joints);
}

}  // namespace bipedgen::model::loader
