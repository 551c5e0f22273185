// The paper's balance formulas over any scalar: CG (eq. 4), ZMP from all point
// masses (eq. 5) and from the CG alone (eq. 6), single support (eq. 10-11) and
// the Newton-Euler residuals (eq. 7, 9). Positions are in R; accelerations are
// absolute (R does not rotate, so R's axes are O's).
#pragma once

#include <array>
#include <vector>

#include <bipedgen/derive/biped/spatial.h>

namespace bipedgen::biped {

template <typename T>
struct PointMassState {
  T m{};
  Vec3<T> p;  // position in R [m]
  Vec3<T> a;  // absolute acceleration [m/s^2]
};

// (eq. 5) The point on the ground where the horizontal moment of gravity and
// inertia forces vanishes. Oz_R: height of R above the ground; den: the
// vertical force m (zdd_CG - g_Z), passed in so that every kernel divides by
// the one audited node.
template <typename T>
std::array<T, 2> ZmpFromPointMasses(const std::vector<PointMassState<T>>& masses, const T& Oz_R, const T& gZ,
                                    const T& den) {
  T num_x{}, num_y{};
  for (const PointMassState<T>& pm : masses) {
    const T w = pm.m * (pm.a.z - gZ);
    const T height = Oz_R + pm.p.z;
    num_x = num_x + w * pm.p.x - pm.m * pm.a.x * height;
    num_y = num_y + w * pm.p.y - pm.m * pm.a.y * height;
  }
  return {num_x / den, num_y / den};
}

// (eq. 5) rearranged for the kernels, the same value: with a_i = a_R + r_i
// (r_i relative to R) and the CG's sums m r_CG = sum m_i p_i and
// m a_CG = sum m_i a_i, the numerator of x is
//   sum m_i (r_iz p_ix - r_ix p_iz) + (a_Rz - g_Z) m x_CG - a_Rx m z_CG - Oz_R m a_CGx
// (y likewise), so that per mass only its relative acceleration's moment is
// summed. relative: the masses with r_i in place of a_i. spin: the rigid
// segments' summed rate of angular momentum about their CoMs, if any; its
// horizontal moment moves the ZMP by (-spin_y, spin_x) / den.
template <typename T>
std::array<T, 2> ZmpFromPointMassMoments(const std::vector<PointMassState<T>>& relative, const Vec3<T>& m_r_cg,
                                         const Vec3<T>& m_a_cg, const Vec3<T>& a_R, const T& Oz_R, const T& gZ,
                                         const T& den, const Vec3<T>* spin = nullptr) {
  T num_x{}, num_y{};
  for (const PointMassState<T>& pm : relative) {
    num_x = num_x + pm.m * (pm.a.z * pm.p.x - pm.a.x * pm.p.z);
    num_y = num_y + pm.m * (pm.a.z * pm.p.y - pm.a.y * pm.p.z);
  }
  const T lift = a_R.z - gZ;
  num_x = num_x + lift * m_r_cg.x - a_R.x * m_r_cg.z - Oz_R * m_a_cg.x;
  num_y = num_y + lift * m_r_cg.y - a_R.y * m_r_cg.z - Oz_R * m_a_cg.y;
  if (spin) {
    num_x = num_x - spin->y;
    num_y = num_y + spin->x;
  }
  return {num_x / den, num_y / den};
}

// (eq. 6) The CG-only form; it drops the point masses' angular momentum about
// the CG. den: zdd_CG - g_Z.
template <typename T>
std::array<T, 2> ZmpFromCg(const Vec3<T>& r_cg, const Vec3<T>& a_cg, const T& Oz_cg, const T& den) {
  return {r_cg.x - a_cg.x * Oz_cg / den, r_cg.y - a_cg.y * Oz_cg / den};
}

// (eq. 10) Single support: the reaction on the standing leg, R = m a_CG - m g.
template <typename T>
Vec3<T> SingleSupportReaction(const T& m, const Vec3<T>& a_cg, const T& gZ) {
  return {m * a_cg.x, m * a_cg.y, m * (a_cg.z - gZ)};
}

// (eq. 7) m a_CG - (R_1 + R_2) - m g with R_k = -F_k the reactions: zero when
// the forces balance.
template <typename T>
Vec3<T> ForceResidual(const T& m, const Vec3<T>& a_cg, const T& gZ, const Vec3<T>& r1, const Vec3<T>& r2) {
  return {m * a_cg.x - r1.x - r2.x, m * a_cg.y - r1.y - r2.y, m * (a_cg.z - gZ) - r1.z - r2.z};
}

// (eq. 9) Moment about R with the body not rotating:
// sum_k r_k x R_k + r_CG x m g (R_k = -F_k), zero when it balances.
template <typename T>
Vec3<T> MomentResidual(const T& m, const Vec3<T>& r_cg, const T& gZ, const Vec3<T>& c1, const Vec3<T>& r1,
                       const Vec3<T>& c2, const Vec3<T>& r2) {
  const Vec3<T> g{T(0.0), T(0.0), m * gZ};
  Vec3<T> s = Cross(c1, r1);
  s += Cross(c2, r2);
  s += Cross(r_cg, g);
  return s;
}

}  // namespace bipedgen::biped
