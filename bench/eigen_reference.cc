#include "bench/eigen_reference.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>

namespace bipedgen::bench {
namespace {

using Eigen::Matrix4d;
using Eigen::Vector3d;
using Jacobian = Eigen::Matrix<double, 3, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Matrix4d Trans(double x, double y, double z) {
  Matrix4d T = Matrix4d::Identity();
  T(0, 3) = x, T(1, 3) = y, T(2, 3) = z;
  return T;
}
Matrix4d Rot(int axis, double a) {  // 0 x, 1 y, 2 z: right-handed elementary rotations
  const double c = std::cos(a), s = std::sin(a);
  Matrix4d T = Matrix4d::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  T(i, i) = c, T(i, j) = -s, T(j, i) = s, T(j, j) = c;
  return T;
}
Vector3d Apply(const Matrix4d& T, double z) { return (T * Eigen::Vector4d(0, 0, z, 1)).head<3>(); }

// A point of the leg with the number of joints it moves with.
struct LegPoint {
  Vector3d p;
  int joints;
};

// One leg (MODEL.md): T_F = Trans(0, sigma d0/2, -l1) Rz(th1) Rx(th2) Trans(0,0,-l2)
// Ry(th3) Trans(0,0,-l3) Ry(th4) Trans(0,0,-l4) Ry(th5) Trans(0,0,-l5); T_S = T_F Rx(th6) Trans(0,0,-h6).
// Points: com1..com6 (0..5), F (6), S (7); positions, velocities, accelerations in R.
struct Leg {
  std::array<Vector3d, 8> p, v, a;
};

Leg Kinematics(double sigma, const double* q, const double* qd, const double* qdd, const double* P) {
  const double d0 = P[0], l1 = P[1], l2 = P[2], l3 = P[3], l4 = P[4], l5 = P[5], h6 = P[6];
  static constexpr int kAxis[6] = {2, 0, 1, 1, 1, 0};  // z x y y y x
  const double pre[6] = {0.0, 0.0, -l2, -l3, -l4, -l5};  // Trans(0,0,pre) before joint k
  std::array<Matrix4d, 6> T;  // the frame after joint k
  std::array<Vector3d, 6> axis, origin;
  Matrix4d parent = Trans(0, sigma * d0 / 2, -l1);
  for (int k = 0; k < 6; ++k) {
    const Matrix4d before = parent * Trans(0, 0, pre[k]);
    origin[k] = before.block<3, 1>(0, 3);
    axis[k] = before.block<3, 1>(0, kAxis[k]);
    T[k] = before * Rot(kAxis[k], q[k]);
    parent = T[k];
  }
  const double seg[6] = {0.0, -l2 / 2, -l3 / 2, -l4 / 2, -l5 / 2, -h6 / 2};
  std::array<LegPoint, 8> pts;
  for (int i = 0; i < 6; ++i) pts[i] = {Apply(T[i], seg[i]), i + 1};
  pts[6] = {origin[5], 5};           // F: the ankle roll axis
  pts[7] = {Apply(T[5], -h6), 6};    // S under F

  // Angular velocity of the body each axis is fixed in, and the joint origins' velocities.
  const Eigen::Map<const Vector6d> qd6(qd), qdd6(qdd);
  std::array<Vector3d, 6> omega, v_origin;
  Vector3d w = Vector3d::Zero();
  for (int k = 0; k < 6; ++k) {
    omega[k] = w;
    Vector3d v = Vector3d::Zero();
    for (int i = 0; i < k; ++i) v += axis[i].cross(origin[k] - origin[i]) * qd[i];
    v_origin[k] = v;
    w += axis[k] * qd[k];
  }
  Leg leg;
  for (int n = 0; n < 8; ++n) {
    const Vector3d& p = pts[n].p;
    Jacobian J = Jacobian::Zero();
    for (int k = 0; k < pts[n].joints; ++k) J.col(k) = axis[k].cross(p - origin[k]);
    const Vector3d v = J * qd6;
    // d/dt [a_k x (p - o_k)] = (w_k x a_k) x (p - o_k) + a_k x (v_p - v_ok)
    Jacobian dJ = Jacobian::Zero();
    for (int k = 0; k < pts[n].joints; ++k)
      dJ.col(k) = omega[k].cross(axis[k]).cross(p - origin[k]) + axis[k].cross(v - v_origin[k]);
    leg.p[n] = p;
    leg.v[n] = v;
    leg.a[n] = J * qdd6 + dJ * qd6;
  }
  return leg;
}

}  // namespace

void EigenCoreLeft(const double* q, const double* qd, const double* qdd, const double* params,
                   double* out) noexcept {
  const double h6 = params[6], m0 = params[7], gZ = params[14];
  const double* m = params + 8;  // m1..m6
  const Leg legs[2] = {Kinematics(1.0, q, qd, qdd, params), Kinematics(-1.0, q + 6, qd + 6, qdd + 6, params)};
  double mass = m0;
  for (int i = 0; i < 6; ++i) mass += 2 * m[i];

  // The left foot's F stands still in O: R moves opposite to F_L's motion in R.
  const Vector3d vR = -legs[0].v[6], aR = -legs[0].a[6];
  Vector3d cg = Vector3d::Zero(), vcg = Vector3d::Zero(), acg = Vector3d::Zero();
  for (const Leg& leg : legs)
    for (int i = 0; i < 6; ++i) {
      cg += m[i] * leg.p[i];
      vcg += m[i] * leg.v[i];
      acg += m[i] * leg.a[i];
    }
  cg /= mass;
  vcg = vR + vcg / mass;
  acg = aR + acg / mass;

  // ZMP (eq. 6) from the CG; (eq. 5) from the body at R and the 12 segment masses,
  // heights above the ground O z = Oz_R + R z.
  const double Oz_R = h6 - legs[0].p[6].z();
  const double Oz_cg = Oz_R + cg.z();
  const double zmp6_x = cg.x() - acg.x() * Oz_cg / (acg.z() - gZ);
  const double zmp6_y = cg.y() - acg.y() * Oz_cg / (acg.z() - gZ);
  double den = m0 * (aR.z() - gZ);
  double num_x = -m0 * aR.x() * Oz_R, num_y = -m0 * aR.y() * Oz_R;
  for (const Leg& leg : legs)
    for (int i = 0; i < 6; ++i) {
      const Vector3d a = aR + leg.a[i];
      const double w = m[i] * (a.z() - gZ);
      den += w;
      num_x += w * leg.p[i].x() - m[i] * a.x() * (Oz_R + leg.p[i].z());
      num_y += w * leg.p[i].y() - m[i] * a.y() * (Oz_R + leg.p[i].z());
    }

  const Vector3d* blocks[7] = {&legs[0].p[6], &legs[1].p[6], &legs[0].p[7], &legs[1].p[7], &cg, &vcg, &acg};
  for (int b = 0; b < 7; ++b)
    for (int c = 0; c < 3; ++c) out[3 * b + c] = (*blocks[b])(c);
  out[21] = zmp6_x;
  out[22] = zmp6_y;
  out[23] = num_x / den;
  out[24] = num_y / den;
}

}  // namespace bipedgen::bench
