// Which inertia the derivation gives the leg segments (`--inertia`): point
// masses (the paper's eq. 5) or rigid bodies with the URDF's tensors, each
// checked to be one a body can have before it is used.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::model {

enum class InertiaModel { kPoint, kRigid };

// "point" or "rigid"; throws InputError naming `where` otherwise.
InertiaModel ParseInertiaModel(std::string_view text, const std::string& where);
const char* InertiaModelName(InertiaModel m) noexcept;

// A radius of gyration this much beyond the segment's reach is implausible [m]:
// the reach counts the joints and the sole, not the link's shell around them.
inline constexpr double kGyrationSlack = 0.05;

// The tensors the rigid model uses, per side and role, about each segment's
// centre of mass in its model axes. A tensor is kept when it is positive
// definite, its principal moments obey the triangle inequality, and its
// largest radius of gyration sqrt(I_max / m) is within the segment's reach
// (the farthest of its joint, the next joint and, for the foot, the sole's
// corners from its centre of mass) plus kGyrationSlack; otherwise the segment
// stays a point mass and a warning says why. A zero tensor is a point mass
// without a warning (the paper's robot).
struct SegmentInertias {
  SegmentInertias() {
    for (auto& leg : tensor)
      for (Eigen::Matrix3d& t : leg) t.setZero();
  }
  std::array<std::array<Eigen::Matrix3d, kJointsPerLeg>, 2> tensor;
  std::vector<std::string> warnings;
  bool any() const noexcept;  // some segment has a non-zero tensor
};
SegmentInertias RigidInertias(const RobotModel& robot);

}  // namespace bipedgen::model
