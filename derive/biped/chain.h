// Forward kinematics of one leg in the body frame R (eq. 2 and its
// generalisation to any joint offsets), over any scalar type.
#pragma once

#include <array>

#include "derive/biped/spatial.h"

namespace bipedgen::biped {

inline constexpr int kJoints = 6;  // per leg: hip yaw, roll, pitch, knee, ankle pitch, roll

// One leg's geometry and masses, every entry a scalar so lengths and masses
// can be kernel parameters (symbols) or numbers.
template <typename T>
struct LegGeometry {
  std::array<Vec3<T>, kJoints> joint_origin;  // joint k's origin in its parent frame
  std::array<Axis3, kJoints> axis{};          // joint k turns about this axis of its own frame
  std::array<Vec3<T>, kJoints> com;           // segment k (child of joint k) CoM in its frame
  std::array<T, kJoints> mass{};              // segment k mass
  Vec3<T> sole;                               // S in the foot (segment 5) frame
};

// A leg's points in R.
template <typename T>
struct LegPoints {
  std::array<Vec3<T>, kJoints> joint;  // joint origins; joint[5] is F (ankle roll axis)
  std::array<Vec3<T>, kJoints> com;    // segment centres of mass
  Vec3<T> S;                           // sole point under F
  Rot3<T> foot;                        // orientation of the foot frame in R
  const Vec3<T>& F() const { return joint[kJoints - 1]; }
};

// T_k = T_{k-1} Trans(origin_k) Rot_axis_k(th_k); a point p of segment k is at
// T_k p. MODEL.md's chain is the case of purely vertical offsets.
template <typename T>
LegPoints<T> LegForwardKinematics(const LegGeometry<T>& g, const std::array<T, kJoints>& th) {
  LegPoints<T> out;
  Rot3<T> r = Rot3<T>::Identity();
  Vec3<T> p{T(0.0), T(0.0), T(0.0)};
  for (int k = 0; k < kJoints; ++k) {
    p = p + r * g.joint_origin[k];
    out.joint[k] = p;
    r = RotateAbout(r, g.axis[k], th[k]);
    out.com[k] = p + r * g.com[k];
  }
  out.S = out.joint[kJoints - 1] + r * g.sole;
  out.foot = r;
  return out;
}

}  // namespace bipedgen::biped
