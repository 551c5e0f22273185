// The double-support force distribution (section 5.3), derived with the
// engine's linear solver on stage symbols (ZMP, CG acceleration, F points,
// mass), then composed into the kernels' inputs.
//
// First the paper's finding: solving (7), (9) about x, (12b) and (15)
// simultaneously for the vertical components divides by a term proportional
// to (z_s1 - z_s2) ydd_CG / (zdd_CG - g_Z), which vanishes on flat ground.
// Then the staged form: (16) from (7z) and (12b) at the F points, (17) from
// (15), (18-20a) from (12a) with the moment split equally, and (20b) from (9x)
// likewise. Where a foot's load goes to zero the contact offset divides by
// F_Zk, so the moment form F_Zk dx_k is an output of its own and the contact
// point is guarded, with a status flag.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/derive/symbolic/solve.h>
#include <bipedgen/derive/symbolic/substitute.h>

namespace bipedgen::biped {

using symbolic::Expr;

// Below this vertical load a foot's contact point is not reported (its offset
// would divide by a vanishing load): dx = dy = 0 and the flag is 0. The moment
// form stays exact. 1 mN is 7e-5 of the default robot's weight.
inline constexpr double kContactLoadThreshold = 1e-3;  // [N]

// The stage's inputs, as symbols. Leg 1 is s1 (standing still in O), leg 2 s2.
struct DoubleSupportStage {
  Expr x_zmp, y_zmp;       // ZMP in R
  Expr xdd, ydd, zdd;      // absolute CG acceleration
  Expr x_cg, y_cg;         // CG in R
  std::array<Expr, 2> xF, yF, zF;  // F points in R
  Expr m, gZ, h6;

  static DoubleSupportStage Make();
  std::vector<Expr> All() const;
};

// Per leg, index 0 = s1, 1 = s2. Reactions on the legs, positive up.
struct DoubleSupportSolution {
  std::array<Expr, 2> RZ, RX, RY;   // (16), (17)
  std::array<Expr, 2> x_moment;     // R_Zk dx_k (18-20a), the same for both legs
  std::array<Expr, 2> y_moment;     // R_Zk dy_k (20b derived)
  std::array<Expr, 2> dx, dy;       // contact point - F_k, guarded
  std::array<Expr, 2> contact_ok;   // 1 where R_Zk > kContactLoadThreshold, else 0
  Expr mu;                          // (22): the same for both legs, from (17)
  std::vector<Expr> All() const;
};

// One equation checked by substitution: does the solution satisfy it identically?
struct EquationCheck {
  std::string equation;   // "(7z)", "(9y)", ...
  std::string statement;  // what it says, in words
  bool claimed = false;   // the staged form is derived from it
  bool holds = false;     // zero test of the residual
  long double max_abs = 0;
};

struct DoubleSupportDerivation {
  DoubleSupportStage stage;
  DoubleSupportSolution staged;  // on the stage symbols

  // The simultaneous solve of (7z), (15y), (12b), (9x) in R_Z1, R_Z2, R_Y1, R_Y2
  // and the lateral moment P = sum R_Zk y_k, (15y) normalised.
  std::vector<symbolic::Denominator> simultaneous_denominators;
  std::vector<bool> vanishes_on_flat_ground;  // zero test under z_F1 = z_F2, per denominator
  Expr singular_denominator;                  // the one that vanishes there
  Expr determinant;                           // of the system, by cofactors of its Jacobian
  bool determinant_vanishes_on_flat_ground = false;
  // determinant == ratio * (z_F1 - z_F2) ydd / (zdd - g_Z), ratio a constant
  double singular_ratio = 0.0;
  bool singular_proportional = false;

  // (20b) as printed, on the same symbols with F = -R, for the comparison.
  std::array<Expr, 2> dy_printed;

  std::vector<EquationCheck> checks;
};

DoubleSupportDerivation DeriveDoubleSupport();

// The staged solution with the stage symbols replaced by expressions.
DoubleSupportSolution Compose(const DoubleSupportDerivation& d, const symbolic::SubstitutionMap& stage_values);

}  // namespace bipedgen::biped
