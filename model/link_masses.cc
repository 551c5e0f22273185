#include <bipedgen/model/link_masses.h>

#include <fmt/format.h>

#include <cmath>
#include <functional>

namespace bipedgen::model::loader {
namespace {

std::string LinkWhere(const std::string& urdf_path, const std::string& name) {
  return urdf_path + ": link " + Quote(name);
}

}  // namespace

PointMass LinkMass(const urdf::ModelInterface& urdf, const std::string& link_name, const std::string& urdf_path,
                   bool required, const std::string& what_for) {
  const urdf::LinkConstSharedPtr link = urdf.getLink(link_name);
  const std::string where = LinkWhere(urdf_path, link_name);
  if (!link->inertial) {
    if (!required) return {.link = link_name};
    Fail(where, "link has no inertial", fmt::format("an <inertial> with mass > 0 ({})", what_for), "no <inertial>",
         "add <inertial><origin xyz=\"<CoM>\"/><mass value=\"<kg>\"/>...; the inertia tensor "
         "is used only by simulate, the derivation takes a point mass");
  }
  const urdf::Inertial& in = *link->inertial;
  if (!std::isfinite(in.mass))
    Fail(where, "mass is not finite", "a finite mass > 0 [kg]", fmt::format("{}", in.mass), "");
  if (in.mass < 0.0 || (required && in.mass == 0.0))
    Fail(where, in.mass == 0.0 ? "zero mass" : "negative mass", required ? "mass > 0 [kg]" : "mass >= 0 [kg]",
         fmt::format("{}", in.mass), "every segment of the model is a point mass; give it the segment's mass");
  if (in.mass == 0.0) return {.link = link_name};
  if (!(in.mass >= kMinLinkMass && in.mass <= kMaxLinkMass))
    Fail(where, "implausible mass", fmt::format("a link mass from {:.6g} to {:.6g} kg", kMinLinkMass, kMaxLinkMass),
         fmt::format("{:.6g} kg", in.mass),
         "check the unit (kg) and the digits; a massless link is 0 (allowed only off the model's 13 links)");
  if (!Finite(in.origin.position))
    Fail(where, "centre of mass is not finite", "a finite inertial origin xyz", Xyz(in.origin.position), "");
  if (!Plausible(in.origin.position))
    Fail(where, "implausible centre of mass",
         fmt::format("an inertial origin xyz within {:.6g} m of the link frame", kMaxLength),
         fmt::format("xyz=\"{:.6g} {:.6g} {:.6g}\"", in.origin.position.x, in.origin.position.y,
                     in.origin.position.z),
         "check the unit (m) and the digits");
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!inertia.allFinite())
    Fail(where, "inertia is not finite", "finite ixx..izz [kg m^2]",
         fmt::format("ixx={} iyy={} izz={} ixy={} ixz={} iyz={}", in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz),
         "write 0 for a point mass");
  if (inertia.cwiseAbs().maxCoeff() > kMaxInertia)
    Fail(where, "implausible inertia", fmt::format("|ixx..izz| at most {:.6g} kg m^2", kMaxInertia),
         fmt::format("ixx={:.6g} iyy={:.6g} izz={:.6g} ixy={:.6g} ixz={:.6g} iyz={:.6g}", in.ixx, in.iyy, in.izz,
                     in.ixy, in.ixz, in.iyz),
         "check the unit (kg m^2) and the digits; write 0 for a point mass");
  // The tensor is given in the inertial origin's axes; the model keeps the link's.
  const Eigen::Matrix3d axes = ToEigen(in.origin.rotation);
  return {.link = link_name,
          .mass = in.mass,
          .com = ToEigen(in.origin.position),
          .inertia = axes * inertia * axes.transpose()};
}

PointMass Moved(const PointMass& m, const Frame& f) {
  if (f.rotation == Eigen::Matrix3d::Identity() && f.translation == Eigen::Vector3d::Zero()) return m;
  return {.link = m.link,
          .mass = m.mass,
          .com = f * m.com,
          .inertia = f.rotation * m.inertia * f.rotation.transpose()};
}

PointMass Lumped(const std::string& link, const std::vector<PointMass>& parts) {
  std::vector<const PointMass*> massive;
  for (const PointMass& p : parts)
    if (p.mass > 0.0) massive.push_back(&p);
  if (massive.size() == 1) {
    PointMass only = *massive.front();
    only.link = link;
    return only;
  }
  PointMass out{.link = link};
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const PointMass* p : massive) out.mass += p->mass, moment += p->mass * p->com;
  if (!(out.mass > 0.0)) return out;
  out.com = moment / out.mass;
  // Parallel axes: each part's tensor moved from its centre of mass to the whole's.
  for (const PointMass* p : massive) {
    const Eigen::Vector3d d = p->com - out.com;
    out.inertia += p->inertia + p->mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

PointMass PlausiblyPlaced(PointMass m, const std::string& urdf_path) {
  if (!(m.com.cwiseAbs().maxCoeff() <= kMaxLength))
    Fail(LinkWhere(urdf_path, m.link), "implausible centre of mass",
         fmt::format("the lumped centre of mass within {:.6g} m of the link's joint", kMaxLength), Xyz(m.com),
         "check the unit (m) and the digits of the links lumped into it");
  return m;
}

std::vector<std::pair<std::string, Frame>> FixedDescendants(const urdf::ModelInterface& urdf,
                                                           const std::string& link,
                                                           const std::set<std::string>& stop_at_joints,
                                                           const std::string& urdf_path) {
  std::vector<std::pair<std::string, Frame>> out;
  const std::function<void(const urdf::Link&, const Frame&)> walk = [&](const urdf::Link& l, const Frame& f) {
    for (const urdf::JointSharedPtr& j : l.child_joints) {
      if (stop_at_joints.contains(j->name)) continue;
      if (Movable(*j))
        Fail(urdf_path + ": joint " + Quote(j->name), "movable joint on a leg outside its six roles",
             "only fixed joints below a leg's joints besides the six of the role map",
             fmt::format("type=\"{}\" below link {}", JointTypeName(*j), Quote(l.name)),
             "make it type=\"fixed\" (its links are then lumped into the segment) or remove it");
      const Frame child = f * ToFrame(j->parent_to_joint_origin_transform);
      out.emplace_back(j->child_link_name, child);
      walk(*urdf.getLink(j->child_link_name), child);
    }
  };
  walk(*urdf.getLink(link), Frame{});
  return out;
}

PointMass LumpBody(const urdf::ModelInterface& urdf, const std::string& body_link,
                   const std::set<std::string>& leg_roots, const std::set<std::string>& leg_joints,
                   const std::map<std::string, double>& pose, const std::string& roles_path,
                   const std::string& urdf_path, std::vector<std::string>* body_links) {
  for (const auto& [name, angle] : pose) {
    const std::string where = roles_path + ": key pose." + name;
    const urdf::JointConstSharedPtr j = urdf.getJoint(name);
    if (!j)
      Fail(where, "no such joint in the URDF", fmt::format("the name of a joint in {}", urdf_path), Quote(name),
           "joint names are case-sensitive");
    const bool turns_or_slides = j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS ||
                                 j->type == urdf::Joint::PRISMATIC;
    if (leg_joints.contains(name) || !turns_or_slides)
      Fail(where, "pose of a joint that is not a movable joint outside the legs",
           "a revolute, continuous or prismatic joint outside the two legs",
           leg_joints.contains(name) ? "a joint of a leg" : fmt::format("type=\"{}\"", JointTypeName(*j)),
           "the pose places the links joined to the body; the legs' joints move in the gait");
    if (j->type != urdf::Joint::CONTINUOUS && j->limits && !(angle >= j->limits->lower && angle <= j->limits->upper))
      Fail(where, "pose outside the joint's limits",
           fmt::format("{} to {} (the joint's <limit>)", j->limits->lower, j->limits->upper),
           fmt::format("{}", angle), "");
  }
  // Every link's frame in the root's, walking down from the root; legs left out.
  std::map<std::string, Frame> in_root;
  const std::function<void(const urdf::Link&, const Frame&)> walk = [&](const urdf::Link& l, const Frame& f) {
    in_root[l.name] = f;
    for (const urdf::JointSharedPtr& j : l.child_joints) {
      if (leg_roots.contains(j->name)) continue;
      const auto it = pose.find(j->name);
      walk(*urdf.getLink(j->child_link_name), f * JointFrame(*j, it == pose.end() ? 0.0 : it->second));
    }
  };
  walk(*urdf.getRoot(), Frame{});
  const Frame body_from_root = in_root.at(body_link).Inverse();
  std::vector<PointMass> parts = {LinkMass(urdf, body_link, urdf_path, true, "the body's point mass at R")};
  body_links->assign({body_link});
  for (const auto& [name, f] : in_root) {
    if (name == body_link) continue;
    body_links->push_back(name);
    parts.push_back(Moved(LinkMass(urdf, name, urdf_path, false, ""), body_from_root * f));
  }
  return PlausiblyPlaced(Lumped(body_link, parts), urdf_path);
}

}  // namespace bipedgen::model::loader
