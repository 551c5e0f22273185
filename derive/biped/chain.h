// Forward kinematics of one leg in the body frame R (eq. 2 and its
// generalisation to any joint offsets), over any scalar type.
#pragma once

#include <array>
#include <optional>
#include <utility>

#include <bipedgen/derive/symbolic/expr.h>

#include <bipedgen/derive/biped/spatial.h>

namespace bipedgen::biped {

inline constexpr int kJoints = 6;  // per leg: hip yaw, roll, pitch, knee, ankle pitch, roll

// One leg's geometry and masses, every entry a scalar so lengths and masses
// can be kernel parameters (symbols) or numbers. Indexed by the position k
// along the chain from the body (the URDF's order); role[k] is the joint's
// role (model::JointRole), which indexes the kernels' q.
template <typename T>
struct LegGeometry {
  std::array<int, kJoints> role = {0, 1, 2, 3, 4, 5};
  std::array<Vec3<T>, kJoints> joint_origin;  // joint k's origin in its parent frame
  std::array<JointAxis, kJoints> axis{};      // joint k turns about this axis of its own frame
  std::array<Vec3<T>, kJoints> com;           // segment k (child of joint k) CoM in its frame
  std::array<T, kJoints> mass{};              // segment k mass
  std::array<Matrix3, kJoints> inertia{};     // segment k about its CoM, in its frame; zero: a point mass
  Vec3<T> sole;                               // S in the foot (segment 5) frame
};

// A leg's points in R.
template <typename T>
struct LegPoints {
  std::array<Vec3<T>, kJoints> joint;  // joint origins; joint[5] is F (ankle roll axis)
  std::array<Vec3<T>, kJoints> com;    // segment centres of mass
  Vec3<T> S;                           // sole point under F
  std::array<Rot3<T>, kJoints> frame;  // orientation of segment k in R
  const Rot3<T>& foot() const { return frame[kJoints - 1]; }
  const Vec3<T>& F() const { return joint[kJoints - 1]; }
};

// T_k = T_{k-1} Trans(origin_k) Rot_axis_k(th_k); a point p of segment k is at
// T_k p. The chain of docs/model.md is the case of purely vertical offsets.
template <typename T>
LegPoints<T> LegForwardKinematics(const LegGeometry<T>& g, const std::array<T, kJoints>& th) {
  LegPoints<T> out;
  Rot3<T> r = Rot3<T>::Identity();
  Vec3<T> p{T(0.0), T(0.0), T(0.0)};
  for (int k = 0; k < kJoints; ++k) {
    p = p + r * g.joint_origin[k];
    out.joint[k] = p;
    r = RotateAbout(r, g.axis[k], th[k]);
    out.frame[k] = r;
    out.com[k] = p + r * g.com[k];
  }
  out.S = out.joint[kJoints - 1] + r * g.sole;
  return out;
}

// A leg's velocities and accelerations relative to R (which does not rotate).
template <typename T>
struct LegRates {
  std::array<Vec3<T>, kJoints> com_velocity, com_acceleration;
  Vec3<T> F_velocity, F_acceleration;
  Vec3<T> momentum;  // sum_k m_k com_velocity[k]
  // Each segment's rate of angular momentum about its CoM, I al + w x I w in
  // R; set only for segments with an inertia (rigid bodies).
  std::array<std::optional<Vec3<T>>, kJoints> spin_rate;
};

// s with e = s d for a constant s, when that shows in the expressions (a CoM
// on the line to the next joint); nothing otherwise, which is always correct.
template <typename T>
std::optional<T> ConstantRatio(const Vec3<T>&, const Vec3<T>&) {
  return std::nullopt;
}
inline std::optional<symbolic::Expr> ConstantRatio(const Vec3<symbolic::Expr>& e, const Vec3<symbolic::Expr>& d) {
  std::optional<symbolic::Expr> s;
  for (const auto& [ec, dc] : {std::pair{e.x, d.x}, std::pair{e.y, d.y}, std::pair{e.z, d.z}}) {
    if (dc.IsZero()) {
      if (!ec.IsZero()) return std::nullopt;
      continue;
    }
    const symbolic::Expr r = ec / dc;
    if (!r.is_constant() || (s && !(*s == r))) return std::nullopt;
    s = r;
  }
  return s;
}

// The rates link by link, outward from R: with u_k joint k's axis in R,
//   w_k = w_{k-1} + u_k thd_k,   al_k = al_{k-1} + u_k thdd_k + (w_{k-1} x u_k) thd_k,
// and a point at e from a joint origin of segment k moving with
//   v + w_k x e,   a + al_k x e + w_k x (w_k x e).
// These are J thd and J thdd + dJ/dt thd of the positions, but every segment
// reuses its parent's motion, so the kernels carry a few vectors per link
// instead of each point's expanded time derivatives. A CoM at s times the
// offset to the next joint moves by s times that joint's relative motion.
// The momentum gathers each link's relative velocity once, weighted by the
// mass beyond it (and its own CoM's share), not each CoM's velocity.
template <typename T>
LegRates<T> LegRatesLinkByLink(const LegGeometry<T>& g, const LegPoints<T>& points,
                               const std::array<T, kJoints>& thd, const std::array<T, kJoints>& thdd) {
  const Vec3<T> zero{T(0.0), T(0.0), T(0.0)};
  // The motion of a point at e from the joint origin, relative to it.
  struct Relative {
    Vec3<T> v, a;
  };
  const auto relative = [](const Vec3<T>& w, const Vec3<T>& al, const Vec3<T>& e) {
    const Vec3<T> we = Cross(w, e);
    return Relative{we, Cross(al, e) + Cross(w, we)};
  };
  LegRates<T> out;
  std::array<T, kJoints> beyond{};  // the mass of the segments after k
  for (int k = kJoints - 1; k-- > 0;) beyond[k] = beyond[k + 1] + g.mass[k + 1];
  out.momentum = zero;
  Vec3<T> w = zero, al = zero;  // of segment k-1 (R: at rest)
  Vec3<T> v = zero, a = zero;   // of joint k's origin (the first is fixed in R)
  for (int k = 0; k < kJoints; ++k) {
    const Vec3<T> u = Column(points.frame[k], g.axis[k]);
    al += thdd[k] * u + thd[k] * Cross(w, u);
    w += thd[k] * u;
    if (!IsZero(g.inertia[k])) {
      // In the segment's own axes, where its tensor is constant.
      const Rot3<T>& f = points.frame[k];
      const Vec3<T> wb = TransposeTimes(f, w);
      out.spin_rate[k] = f * (Times(g.inertia[k], TransposeTimes(f, al)) + Cross(wb, Times(g.inertia[k], wb)));
    }
    const bool last = k + 1 == kJoints;
    const Relative next = last ? Relative{zero, zero} : relative(w, al, points.frame[k] * g.joint_origin[k + 1]);
    const std::optional<T> s = last ? std::nullopt : ConstantRatio(g.com[k], g.joint_origin[k + 1]);
    const Relative com = s ? Relative{*s * next.v, *s * next.a} : relative(w, al, points.frame[k] * g.com[k]);
    out.com_velocity[k] = v + com.v;
    out.com_acceleration[k] = a + com.a;
    if (s) {
      out.momentum += (beyond[k] + *s * g.mass[k]) * next.v;
    } else {
      out.momentum += beyond[k] * next.v;
      out.momentum += g.mass[k] * com.v;
    }
    v += next.v;
    a += next.a;
  }
  out.F_velocity = v;
  out.F_acceleration = a;
  return out;
}

}  // namespace bipedgen::biped
