#include <bipedgen/model/foot_sole.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <bipedgen/model/link_masses.h>
#include <bipedgen/model/loader_support.h>

namespace bipedgen::model::loader {
namespace {

// Two lower faces within this of each other lie in one sole plane (printed digits).
constexpr double kPlaneTolerance = 1e-9;

struct Rectangle {
  Eigen::Vector3d center;  // of the lower face
  double length = 0.0, width = 0.0;
};

// Each column of `m` along a positive or negative axis: the box's edges along the model's axes.
bool AlongTheAxes(const Eigen::Matrix3d& m) {
  for (int c = 0; c < 3; ++c) {
    Eigen::Index at = 0;
    m.col(c).cwiseAbs().maxCoeff(&at);
    for (int r = 0; r < 3; ++r)
      if (std::abs(std::abs(m(r, c)) - (r == at ? 1.0 : 0.0)) > kDirectionTolerance) return false;
  }
  return true;
}

void CheckSoleSize(const std::string& where, double length, double width, double height, const std::string& got) {
  if (!(length >= kMinFootSize && length <= kMaxFootSize && width >= kMinFootSize && width <= kMaxFootSize &&
        height <= kMaxFootSize))
    Fail(where, "implausible foot size",
         fmt::format("a sole from {:.6g} to {:.6g} m long and wide, a box at most {:.6g} m high", kMinFootSize,
                     kMaxFootSize, kMaxFootSize),
         got, "check the unit (m) and the digits; the length is along the body's x, the width along y");
}

// A box's lower face in the model's foot frame.
Rectangle BoxSole(const urdf::Collision& c, const Eigen::Matrix3d& foot_axes, const std::string& where) {
  const std::string expected = "<collision> elements with a <box> geometry (the sole)";
  if (!c.geometry || c.geometry->type != urdf::Geometry::BOX)
    Fail(where, "foot collision is not a box", expected, "another geometry",
         "the sole is the lower face of a <box>, or give it in the role map (legs.<side>.sole)");
  const urdf::Vector3& size = static_cast<const urdf::Box&>(*c.geometry).dim;
  const Eigen::Matrix3d axes = foot_axes * ToEigen(c.origin.rotation);
  if (!AlongTheAxes(axes))
    Fail(where, "foot box is rotated", "a box whose edges lie along the body's x, y and z at the zero pose",
         Rpy(c.origin.rotation), "the sole lies in the body's x-y plane; give it in the role map (legs.<side>.sole)");
  if (!Finite(size) || !Finite(c.origin.position) || size.x < 0.0 || size.y < 0.0 || size.z < 0.0)
    Fail(where, "foot box has no area", "box size x, y, z >= 0 with an area in the sole plane [m]",
         fmt::format("size=\"{}\"", Xyz(size)), "the box's extents along the body's x and y are the sole's");
  const Eigen::Vector3d extent = axes.cwiseAbs() * ToEigen(size);
  if (!(extent.x() > 0.0) || !(extent.y() > 0.0))
    Fail(where, "foot box has no area", "box size x, y, z >= 0 with an area in the sole plane [m]",
         fmt::format("size=\"{}\"", Xyz(size)), "the box's extents along the body's x and y are the sole's");
  CheckSoleSize(where, extent.x(), extent.y(), extent.z(),
                fmt::format("size=\"{:.6g} {:.6g} {:.6g}\"", size.x, size.y, size.z));
  if (!Plausible(c.origin.position))
    Fail(where, "implausible foot box origin",
         fmt::format("a collision origin xyz within {:.6g} m of the foot link", kMaxLength),
         fmt::format("xyz=\"{:.6g} {:.6g} {:.6g}\"", c.origin.position.x, c.origin.position.y, c.origin.position.z),
         "check the unit (m) and the digits");
  const Eigen::Vector3d center = Turn(foot_axes, ToEigen(c.origin.position));
  return {.center = center - Eigen::Vector3d(0, 0, extent.z() / 2), .length = extent.x(), .width = extent.y()};
}

// The rectangle around the lowest boxes' lower faces (the others do not touch the floor).
Rectangle BoxesSole(const urdf::Link& link, const Eigen::Matrix3d& foot_axes, const std::string& where) {
  std::vector<Rectangle> faces;
  for (const urdf::CollisionSharedPtr& c : link.collision_array) faces.push_back(BoxSole(*c, foot_axes, where));
  if (faces.empty() && link.collision) faces.push_back(BoxSole(*link.collision, foot_axes, where));
  double lowest = faces.front().center.z();
  for (const Rectangle& f : faces) lowest = std::min(lowest, f.center.z());
  if (faces.size() == 1) return faces.front();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const Rectangle& f : faces) {
    if (f.center.z() > lowest + kPlaneTolerance) continue;
    const Eigen::Vector2d half(f.length / 2, f.width / 2);
    lo = lo.cwiseMin(f.center.head<2>() - half);
    hi = hi.cwiseMax(f.center.head<2>() + half);
  }
  const Eigen::Vector2d mid = (lo + hi) / 2;
  CheckSoleSize(where, hi.x() - lo.x(), hi.y() - lo.y(), 0.0,
                fmt::format("{:.6g} x {:.6g} m around {} boxes", hi.x() - lo.x(), hi.y() - lo.y(), faces.size()));
  return {.center = {mid.x(), mid.y(), lowest}, .length = hi.x() - lo.x(), .width = hi.y() - lo.y()};
}

Rectangle RoleMapSole(const urdf::ModelInterface& urdf, const std::string& foot_link, const Eigen::Matrix3d& foot_axes,
                      const RoleSole& s, int side, const Roles& roles, const std::string& urdf_path) {
  const std::string key = RoleKey(side, "sole");
  Eigen::Vector3d center, normal;
  if (s.link.empty()) {
    center = *s.center;
    normal = s.normal;
  } else {
    std::optional<Frame> at;
    for (const auto& [name, f] : FixedDescendants(urdf, foot_link, {}, urdf_path))
      if (name == s.link) at = f;
    if (!at)
      Fail(roles.KeyWhere(key + ".link"), "sole link is not fixed to the foot",
           fmt::format("a link joined to {} by fixed joints", Quote(foot_link)), Quote(s.link),
           "the sole link marks S (its origin) and the sole's normal (its z axis)");
    center = at->translation;
    normal = at->rotation.col(2);
  }
  if (!(center.cwiseAbs().maxCoeff() <= kMaxLength))
    Fail(roles.KeyWhere(key), "implausible foot box origin",
         fmt::format("a sole centre within {:.6g} m of the foot link", kMaxLength), Xyz(center),
         "check the unit (m) and the digits");
  const Eigen::Vector3d up = foot_axes * normal;
  if (!((up - Eigen::Vector3d::UnitZ()).cwiseAbs().maxCoeff() <= kDirectionTolerance))
    Fail(roles.KeyWhere(key), "sole not level at the zero pose",
         "a sole normal along the body's +z at zero joint angles",
         fmt::format("normal {} in the body's axes", Xyz(up)),
         "the normal is given in the foot link's frame and points from the floor into the foot");
  CheckSoleSize(roles.KeyWhere(key), s.length, s.width, 0.0, fmt::format("{:.6g} x {:.6g} m", s.length, s.width));
  return {.center = Turn(foot_axes, center), .length = s.length, .width = s.width};
}

}  // namespace

FootModel ReadSole(const urdf::ModelInterface& urdf, const std::string& foot_link, const Eigen::Matrix3d& foot_axes,
                   const LegRoles& roles, int side, const Roles& all_roles, const std::string& urdf_path) {
  const urdf::Link& link = *urdf.getLink(foot_link);
  const std::string where = urdf_path + ": link " + Quote(foot_link);
  Rectangle sole;
  if (roles.sole) {
    sole = RoleMapSole(urdf, foot_link, foot_axes, *roles.sole, side, all_roles, urdf_path);
  } else {
    if (link.collision_array.empty() && !link.collision)
      Fail(where, "foot has no collision box", "a <collision> with a <box> geometry, or the sole in the role map",
           "no <collision>",
           "the sole is the lower face of the foot's collision box(es), or give legs.<side>.sole in the role map");
    sole = BoxesSole(link, foot_axes, where);
  }
  if (!(sole.center.z() < 0.0))
    Fail(where, "sole not below F", "the sole below the foot link origin (z < 0)",
         fmt::format("lower face at z={}", sole.center.z()),
         "the foot link origin is F, on the ankle roll axis; S lies h6 below it");
  return {.link = foot_link, .sole_center = sole.center, .length_x = sole.length, .width_y = sole.width};
}

}  // namespace bipedgen::model::loader
