// An independent implementation of the leg kinematics for the tests: Eigen 4x4
// transforms built straight from the loaded URDF values (no parameter map, no
// templates), as a robotics library would do it.
#pragma once

#include <Eigen/Geometry>

#include <array>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::testing {

struct ReferenceLeg {
  std::array<Eigen::Vector3d, 6> joint;  // joint origins in R; joint[5] is F
  std::array<Eigen::Vector3d, 6> com;
  Eigen::Vector3d S;
};

inline Eigen::Vector3d AxisVector(model::Axis a) {
  switch (a) {
    case model::Axis::kX: return Eigen::Vector3d::UnitX();
    case model::Axis::kY: return Eigen::Vector3d::UnitY();
    case model::Axis::kZ: return Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::UnitZ();
}

inline ReferenceLeg ReferenceForwardKinematics(const model::LegModel& leg, const std::array<double, 6>& th) {
  ReferenceLeg out;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 6; ++k) {
    Eigen::Isometry3d joint = Eigen::Isometry3d::Identity();
    joint.translate(leg.joints[k].origin_xyz);
    joint.rotate(Eigen::AngleAxisd(th[k], AxisVector(leg.joints[k].axis)));
    T = T * joint;
    out.joint[k] = T.translation();
    out.com[k] = T * leg.segments[k].com;
  }
  out.S = T * leg.foot.sole_center;
  return out;
}

}  // namespace bipedgen::testing
