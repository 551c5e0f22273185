// The paper's equations derived from the robot description with the symbolic
// engine: kinematics (eq. 2), CG (eq. 4), absolute accelerations with the
// supporting foot fixed (section 4.5), ZMP (eq. 5, 6), single support (eq. 10)
// and the staged double-support distribution (eq. 16-20, 20b derived), the
// spring (eq. 21) and the least friction coefficient (eq. 22).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <bipedgen/derive/biped/chain.h>
#include <bipedgen/derive/biped/double_support.h>
#include <bipedgen/derive/biped/parameters.h>
#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::biped {

using symbolic::Expr;

inline constexpr int kQ = 12;  // thL1..thL6, thR1..thR6

// The kernels' input symbols.
struct BipedSymbols {
  std::array<Expr, kQ> q, qd, qdd;
  std::array<Expr, kNumParams> params;
  std::array<Expr, kQ> dq, dqd, dqdd;  // a direction in (q, qd, qdd) for the sensitivities
  symbolic::RateMap rates;             // q -> qd, qd -> qdd

  static BipedSymbols Make();
  std::vector<Expr> Q() const { return {q.begin(), q.end()}; }
};

// Quantities that depend on which foot stands still (s1).
struct SupportQuantities {
  model::Side s1 = model::Side::kLeft;
  Vec3<Expr> a_R;           // absolute acceleration of R = -(relative acceleration of F_s1)
  Vec3<Expr> v_cg, a_cg;    // absolute velocity and acceleration of the CG
  Expr Oz_R;                // height of R above the ground: h6 - R z_Fs1
  Expr vertical_load;       // m (zdd_CG - g_Z): eq. (5)'s denominator, > 0 on the valid domain
  Expr zdd_cg_minus_gZ;     // zdd_CG - g_Z: eq. (6)'s and (15)'s denominator
  std::array<Expr, 2> zmp5, zmp6;  // in R
  Vec3<Expr> single_support_reaction;  // (eq. 10), at the ZMP (eq. 11)
  DoubleSupportSolution double_support;  // both legs, composed into (q, qd, qdd, params)
  std::array<Expr, 2> mu;          // (eq. 22) per leg in support, L then R
};

struct BipedDerivation {
  BipedSymbols symbols;
  RobotParameters parameters;
  BipedGeometry<Expr> geometry;
  std::array<LegPoints<Expr>, 2> points;   // in R, L then R
  std::array<std::array<Vec3<Expr>, kJoints>, 2> com_velocity, com_acceleration;  // relative to R
  std::array<Vec3<Expr>, 2> F_velocity, F_acceleration;                          // relative to R
  // Rigid segments' rates of angular momentum about their CoMs (chain.h), by chain position.
  std::array<std::array<std::optional<Vec3<Expr>>, kJoints>, 2> spin_rate;
  Vec3<Expr> r_cg;        // (eq. 4) in R
  Vec3<Expr> v_cg_rel, a_cg_rel;
  std::array<SupportQuantities, 2> support;  // s1 = L, s1 = R
  DoubleSupportDerivation double_support;    // on stage symbols, with the singular form
};

// Any robot the loader accepts: the paper's with its named parameters, any
// other with its numbers as constants (parameters.h, docs/derivation.md).
// kRigid: eq. (5) and the joint torques with the segments' rotational inertia
// where the URDF gives a plausible one (model/rigid_inertia.h).
BipedDerivation DeriveBiped(const model::RobotModel& robot,
                            model::InertiaModel inertia = model::InertiaModel::kPoint);

}  // namespace bipedgen::biped
