#include <bipedgen/runtime/bvh_reader.h>

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/bvh_skeleton.h>
#include <bipedgen/runtime/gait_text.h>

namespace bipedgen::runtime {
namespace {

using gait_text::EqualsIgnoringCase;
using gait_text::Quote;

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr std::size_t kMaxNameListChars = 80;
constexpr double kDegToRad = std::numbers::pi / 180.0;
// The legs at rest point down within 45 degrees of one of the axes.
constexpr double kUprightShare = 0.7071;
// The thighs side by side: their join at least this far off the vertical (sin 0.06 deg).
constexpr double kMinLateralShare = 1e-3;

// The roles of the decomposition, in the order of BvhJointNames; sides 0 left, 1 right.
enum Role { kPelvis, kLeftThigh, kLeftShank, kLeftFoot, kRightThigh, kRightShank, kRightFoot };
constexpr int kRoles = 7;
constexpr std::array<const char*, kRoles> kRoleKeys = {
    "pelvis", "left_thigh", "left_shank", "left_foot", "right_thigh", "right_shank", "right_foot"};

// The common skeletons' joint names for each role (docs/gait-files.md keeps the same
// table): CMU and Mixamo (LeftUpLeg, LeftLeg, LeftFoot), 3ds Max Biped and others
// (LeftThigh, LeftShin), SMPL-style exports (L_Hip, L_Knee, L_Ankle), DAZ/Poser
// (hip, lThigh, lShin, lFoot). Compared case-insensitively with the name after its
// namespace prefix ("mixamorig:LeftUpLeg" is LeftUpLeg).
constexpr std::array<std::array<std::string_view, 8>, kRoles> kCommonNames = {{
    {"Hips", "Pelvis", "Hip"},
    {"LeftUpLeg", "LeftThigh", "LeftUpperLeg", "LeftHip", "L_Hip", "L_Thigh", "lThigh"},
    {"LeftLeg", "LeftShin", "LeftLowerLeg", "LeftKnee", "L_Knee", "L_Shin", "L_Calf", "lShin"},
    {"LeftFoot", "LeftAnkle", "L_Ankle", "L_Foot", "lFoot"},
    {"RightUpLeg", "RightThigh", "RightUpperLeg", "RightHip", "R_Hip", "R_Thigh", "rThigh"},
    {"RightLeg", "RightShin", "RightLowerLeg", "RightKnee", "R_Knee", "R_Shin", "R_Calf", "rShin"},
    {"RightFoot", "RightAnkle", "R_Ankle", "R_Foot", "rFoot"},
}};

const std::string& GivenName(const BvhJointNames& n, int role) {
  const std::array<const std::string*, kRoles> names = {
      &n.pelvis,      &n.left_thigh,  &n.left_shank, &n.left_foot,
      &n.right_thigh, &n.right_shank, &n.right_foot};
  return *names[role];
}

std::string CommonNamesList(int role) {
  std::string list;
  for (const std::string_view name : kCommonNames[role]) {
    if (name.empty()) break;
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

bool IsCommonName(std::string_view joint, int role) {
  const std::size_t colon = joint.rfind(':');
  if (colon != std::string_view::npos) joint.remove_prefix(colon + 1);
  for (const std::string_view name : kCommonNames[role])
    if (!name.empty() && EqualsIgnoringCase(joint, name)) return true;
  return false;
}

// Into (-pi, pi], the range every gait reader promises (fuzz/gait_check.h).
double Wrap(double a) {
  double w = std::remainder(a, 2.0 * std::numbers::pi);
  if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
  return w;
}

// The sagittal angle of a segment's direction from the pelvis's down, positive
// towards its forward.
double SagittalAngle(const Vector3d& segment, const Vector3d& up, const Vector3d& forward) {
  return std::atan2(segment.dot(forward), -segment.dot(up));
}

// The roles' joints found and checked in the skeleton, then each frame's
// hip and knee angles from the segments' directions.
class BvhAngles {
 public:
  BvhAngles(std::string_view text, const std::string& path, const BvhJointNames& names)
      : path_(path), names_(names), s_(ReadBvhSkeleton(text, path)) {}

  GaitRecording Read() {
    FindRoles();
    CheckChains();
    FindRestFrame();
    return ReadFrames();
  }

 private:
  [[noreturn]] void Fail(InputError::Parts parts) const { throw InputError(std::move(parts)); }
  std::string Where(std::size_t line, std::size_t column) const { return BvhWhere(path_, line, column); }

  // --- roles and the rest pose ----------------------------------------------------

  std::string JointList() const {
    std::string got;
    std::size_t listed = 0;
    for (; listed < s_.joints.size(); ++listed) {
      const std::size_t extra = (listed ? 2 : 0) + s_.joints[listed].name.size();
      if (got.size() + extra > kMaxNameListChars) break;
      if (listed) got += ", ";
      got += s_.joints[listed].name;
    }
    if (listed < s_.joints.size()) got += fmt::format(", ... ({} joints)", s_.joints.size());
    return got;
  }

  std::string MapSource() const {
    return names_.source.empty() ? std::string("GaitReadOptions::bvh_joints")
                                 : fmt::format("the role map {}", names_.source);
  }

  void FindRoles() {
    for (int role = 0; role < kRoles; ++role) {
      const std::string& given = GivenName(names_, role);
      std::vector<int> found;
      for (int j = 0; j < static_cast<int>(s_.joints.size()); ++j) {
        const bool match =
            given.empty() ? IsCommonName(s_.joints[j].name, role) : s_.joints[j].name == given;
        if (match) found.push_back(j);
      }
      if (found.empty()) FailNoJoint(role, given);
      if (found.size() > 1) {
        Fail({.what = fmt::format("two joints for role {}", kRoleKeys[role]),
              .where = Where(s_.joints[found[1]].line, 1),
              .expected = fmt::format("one joint for the {} role", kRoleKeys[role]),
              .got = fmt::format("{} (line {}) and {} (line {})", Quote(s_.joints[found[0]].name),
                                 s_.joints[found[0]].line + 1, Quote(s_.joints[found[1]].name),
                                 s_.joints[found[1]].line + 1),
              .hint = fmt::format("name the one meant for {} in a role map (--bvh-map, "
                                  "docs/gait-files.md)",
                                  kRoleKeys[role])});
      }
      role_[role] = found[0];
    }
  }

  [[noreturn]] void FailNoJoint(int role, const std::string& given) const {
    std::string hint;
    if (given.empty()) {
      hint = fmt::format(
          "the names tried (any case, after a prefix such as mixamorig:) are {}; "
          "name the joint in a role map (--bvh-map, docs/gait-files.md)",
          CommonNamesList(role));
    } else {
      hint = fmt::format("{} names {}: correct it to one of the file's joints", MapSource(),
                         Quote(given));
      for (const BvhJoint& j : s_.joints) {
        if (EqualsIgnoringCase(j.name, given)) {
          hint = fmt::format("the file has {}; joint names in a role map are case-sensitive",
                             Quote(j.name));
          break;
        }
      }
    }
    Fail({.what = fmt::format("no joint for role {}", kRoleKeys[role]),
          .where = path_,
          .expected = given.empty() ? fmt::format("a joint named like {} ({})",
                                                  kCommonNames[role][0], kRoleKeys[role])
                                    : fmt::format("a joint named {}", Quote(given)),
          .got = JointList(),
          .hint = hint});
  }

  bool IsBelow(int lower, int upper) const {
    for (int j = s_.joints[lower].parent; j >= 0; j = s_.joints[j].parent)
      if (j == upper) return true;
    return false;
  }

  void CheckChains() {
    constexpr std::array<std::pair<int, int>, 6> kChains = {{{kLeftThigh, kPelvis},
                                                             {kLeftShank, kLeftThigh},
                                                             {kLeftFoot, kLeftShank},
                                                             {kRightThigh, kPelvis},
                                                             {kRightShank, kRightThigh},
                                                             {kRightFoot, kRightShank}}};
    for (const auto& [lower, upper] : kChains) {
      if (IsBelow(role_[lower], role_[upper])) continue;
      Fail({.what = fmt::format("the {} joint is not below the {} joint", kRoleKeys[lower],
                                kRoleKeys[upper]),
            .where = Where(s_.joints[role_[lower]].line, 1),
            .expected = fmt::format("{} ({}) inside the block of {} ({})",
                                    Quote(s_.joints[role_[lower]].name), kRoleKeys[lower],
                                    Quote(s_.joints[role_[upper]].name), kRoleKeys[upper]),
            .got = s_.joints[role_[lower]].parent < 0
                       ? std::string("the root")
                       : fmt::format("its parent {}",
                                     Quote(s_.joints[s_.joints[role_[lower]].parent].name)),
            .hint = "each leg is a chain pelvis > thigh > shank > foot; map the roles to such "
                    "joints (--bvh-map, docs/gait-files.md)"});
    }
    const int left = role_[kLeftThigh], right = role_[kRightThigh];
    if (left == right || IsBelow(left, right) || IsBelow(right, left)) {
      Fail({.what = "the left and right legs share a joint",
            .where = Where(s_.joints[std::max(left, right)].line, 1),
            .expected = "left_thigh and right_thigh on two separate branches below the pelvis",
            .got = fmt::format("left_thigh {}, right_thigh {}", Quote(s_.joints[left].name),
                               Quote(s_.joints[right].name)),
            .hint = "map each thigh role to its own leg's joint (--bvh-map, docs/gait-files.md)"});
    }
  }

  // From `upper` to `lower` (below it) at rest: the offsets on the way, summed.
  Vector3d RestVector(int upper, int lower) const {
    Vector3d v = Vector3d::Zero();
    for (int j = lower; j != upper; j = s_.joints[j].parent) v += s_.joints[j].offset;
    return v;
  }

  // The same in one frame: each offset turned by its parent's global rotation.
  Vector3d FrameVector(int upper, int lower) const {
    Vector3d v = Vector3d::Zero();
    for (int j = lower; j != upper; j = s_.joints[j].parent)
      v += global_[s_.joints[j].parent] * s_.joints[j].offset;
    return v;
  }

  // The pelvis's up and left axes at rest (BVH's rest pose, every rotation zero, is
  // upright), from the geometry rather than assumed: up is the axis the legs point
  // down along, left the join of the thighs' joints.
  void FindRestFrame() {
    Vector3d legs = Vector3d::Zero();
    for (const auto& [upper, lower] :
         {std::pair{kLeftThigh, kLeftShank}, std::pair{kLeftShank, kLeftFoot},
          std::pair{kRightThigh, kRightShank}, std::pair{kRightShank, kRightFoot}}) {
      const Vector3d segment = RestVector(role_[upper], role_[lower]);
      if (!(segment.squaredNorm() > 0.0)) {
        const bool thigh = upper == kLeftThigh || upper == kRightThigh;
        Fail({.what = fmt::format("zero-length {} segment", thigh ? "thigh" : "shank"),
              .where = Where(s_.joints[role_[lower]].line, 1),
              .expected = fmt::format("{} ({}) away from {} ({}) at rest",
                                      Quote(s_.joints[role_[lower]].name), kRoleKeys[lower],
                                      Quote(s_.joints[role_[upper]].name), kRoleKeys[upper]),
              .got = fmt::format("offsets summing to ({:g}, {:g}, {:g})", segment.x(), segment.y(),
                                 segment.z()),
              .hint = "the segment's direction is the offset between the joints: map the role to "
                      "the joint at the segment's end (--bvh-map)"});
      }
      legs += segment;
    }
    int axis = 0;
    legs.cwiseAbs().maxCoeff(&axis);
    if (!(std::abs(legs[axis]) > 0.0 && std::abs(legs[axis]) >= kUprightShare * legs.norm())) {
      Fail({.what = "no vertical axis in the rest pose",
            .where = path_,
            .expected = "the legs at rest pointing down along one of the axes (within 45 deg)",
            .got = fmt::format("thighs and shanks summing to ({:g}, {:g}, {:g})", legs.x(),
                               legs.y(), legs.z()),
            .hint = "the BVH rest pose (every rotation zero) must stand upright; check the "
                    "OFFSETs of the roles' joints"});
    }
    up_rest_ = Vector3d::Zero();
    up_rest_[axis] = legs[axis] > 0.0 ? -1.0 : 1.0;

    const Vector3d across = RestVector(role_[kPelvis], role_[kLeftThigh]) -
                            RestVector(role_[kPelvis], role_[kRightThigh]);
    const Vector3d lateral = across - across.dot(up_rest_) * up_rest_;
    if (!(lateral.norm() > kMinLateralShare * across.norm())) {
      Fail({.what = "the thighs are not side by side",
            .where = Where(s_.joints[role_[kLeftThigh]].line, 1),
            .expected = "the left thigh's joint beside the right one at rest, across the up axis",
            .got = fmt::format("right to left ({:g}, {:g}, {:g}), up {}", across.x(), across.y(),
                               across.z(), "XYZ"[axis]),
            .hint = "the pelvis's left axis comes from the thighs' positions: check their OFFSETs "
                    "and the thigh roles (--bvh-map)"});
    }
    left_rest_ = lateral.normalized();

    // Only the joints from the root down to the roles' need rotations in each frame.
    needed_.assign(s_.joints.size(), false);
    for (const int r : role_)
      for (int j = r; j >= 0 && !needed_[j]; j = s_.joints[j].parent) needed_[j] = true;
  }

  // --- frames ---------------------------------------------------------------------

  // The joints' global rotations for one row: parent's global * local, the local one
  // composed from the rotation channels in the order they are listed.
  void Pose(const std::vector<double>& values) {
    for (std::size_t j = 0; j < s_.joints.size(); ++j) {
      if (!needed_[j]) continue;
      const BvhJoint& joint = s_.joints[j];
      Matrix3d local = Matrix3d::Identity();
      for (std::size_t k = 0; k < joint.channels.size(); ++k) {
        const BvhChannel& c = joint.channels[k];
        if (!c.rotation) continue;  // translations turn no segment
        const double angle = values[joint.first_channel + k] * kDegToRad;
        local = local * Eigen::AngleAxisd(angle, Vector3d::Unit(c.axis)).toRotationMatrix();
      }
      global_[j] = joint.parent < 0 ? local : Matrix3d(global_[joint.parent] * local);
    }
  }

  GaitRecording ReadFrames() {
    GaitRecording rec;
    const std::size_t rows = s_.lines.size() - s_.first_row;
    const std::size_t expected = std::min<std::size_t>(rows, static_cast<std::size_t>(s_.frames));
    for (auto* v : {&rec.time, &rec.hip_flexion_left, &rec.hip_flexion_right, &rec.knee_angle_left,
                    &rec.knee_angle_right})
      v->reserve(expected);
    global_.assign(s_.joints.size(), Matrix3d::Identity());
    ReadBvhFrames(s_, path_, [&](std::size_t r, const std::vector<double>& values) {
      Pose(values);
      AddFrame(rec, r);
    });
    return rec;
  }

  void AddFrame(GaitRecording& rec, std::size_t r) const {
    const Matrix3d& pelvis = global_[role_[kPelvis]];
    const Vector3d up = pelvis * up_rest_;
    const Vector3d left = pelvis * left_rest_;
    const Vector3d forward = left.cross(up);
    rec.time.push_back(static_cast<double>(r) * s_.frame_time);
    for (const int side : {0, 1}) {
      const int thigh = role_[side == 0 ? kLeftThigh : kRightThigh];
      const int shank = role_[side == 0 ? kLeftShank : kRightShank];
      const int foot = role_[side == 0 ? kLeftFoot : kRightFoot];
      const double hip = SagittalAngle(FrameVector(thigh, shank), up, forward);
      const double shank_angle = SagittalAngle(FrameVector(shank, foot), up, forward);
      // Flexion turns the shank backwards from the thigh; Gait2392's knee_angle is its negative.
      const double knee_flexion = Wrap(hip - shank_angle);
      (side == 0 ? rec.hip_flexion_left : rec.hip_flexion_right).push_back(Wrap(hip));
      (side == 0 ? rec.knee_angle_left : rec.knee_angle_right).push_back(Wrap(-knee_flexion));
    }
  }

  const std::string& path_;
  const BvhJointNames& names_;
  const BvhSkeleton s_;
  std::array<int, kRoles> role_{};  // joint index of each Role
  Vector3d up_rest_, left_rest_;    // the pelvis's axes at rest
  std::vector<bool> needed_;        // joints whose rotation a frame needs
  std::vector<Matrix3d> global_;    // this frame's global rotations
};

}  // namespace

GaitRecording ParseBvhAngles(std::string_view text, const std::string& path,
                             const BvhJointNames& joints) {
  return BvhAngles(text, path, joints).Read();
}

}  // namespace bipedgen::runtime
