#include <bipedgen/derive/biped/double_support.h>

#include <cmath>
#include <stdexcept>

#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/zero_test.h>

namespace bipedgen::biped {
namespace {

using symbolic::LinearSolution;
using symbolic::SolveLinear;
using symbolic::SubstitutionMap;
using symbolic::TestZero;

Expr Sym(const char* name) { return Expr::Symbol(name); }

// Cofactor expansion along the first row; the systems here are 5 x 5 and sparse.
Expr Determinant(const std::vector<std::vector<Expr>>& a) {
  const std::size_t n = a.size();
  if (n == 1) return a[0][0];
  Expr det = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    if (a[0][c].IsZero()) continue;
    std::vector<std::vector<Expr>> minor;
    for (std::size_t r = 1; r < n; ++r) {
      std::vector<Expr> row;
      for (std::size_t k = 0; k < n; ++k)
        if (k != c) row.push_back(a[r][k]);
      minor.push_back(std::move(row));
    }
    const Expr term = a[0][c] * Determinant(minor);
    det = c % 2 == 0 ? det + term : det - term;
  }
  return det;
}

std::vector<Expr> Solve(std::vector<Expr> equations, std::vector<Expr> unknowns) {
  return SolveLinear(equations, unknowns).values;
}

}  // namespace

DoubleSupportStage DoubleSupportStage::Make() {
  DoubleSupportStage s;
  s.x_zmp = Sym("x_ZMP");
  s.y_zmp = Sym("y_ZMP");
  s.xdd = Sym("xdd_CG");
  s.ydd = Sym("ydd_CG");
  s.zdd = Sym("zdd_CG");
  s.x_cg = Sym("x_CG");
  s.y_cg = Sym("y_CG");
  s.xF = {Sym("x_Fs1"), Sym("x_Fs2")};
  s.yF = {Sym("y_Fs1"), Sym("y_Fs2")};
  s.zF = {Sym("z_Fs1"), Sym("z_Fs2")};
  s.m = Sym("m");
  s.gZ = Sym("gZ");
  s.h6 = Sym("h6");
  return s;
}

std::vector<Expr> DoubleSupportStage::All() const {
  return {x_zmp, y_zmp, xdd, ydd, zdd, x_cg, y_cg, xF[0], xF[1], yF[0], yF[1], zF[0], zF[1], m, gZ, h6};
}

std::vector<Expr> DoubleSupportSolution::All() const {
  std::vector<Expr> v;
  for (const auto* a : {&RZ, &RX, &RY, &x_moment, &y_moment, &dx, &dy, &contact_ok}) v.insert(v.end(), a->begin(), a->end());
  v.push_back(mu);
  return v;
}

DoubleSupportDerivation DeriveDoubleSupport() {
  DoubleSupportDerivation d;
  const DoubleSupportStage& s = d.stage = DoubleSupportStage::Make();
  const Expr load = s.zdd - s.gZ;  // zdd_CG - g_Z > 0 while the robot stands
  const std::array<Expr, 2> zc = {s.zF[0] - s.h6, s.zF[1] - s.h6};  // contact heights (eq. 13)

  // Unknowns of the staged solution as symbols, so each stage reads like the paper.
  const std::array<Expr, 2> RZ = {Sym("R_Zs1"), Sym("R_Zs2")};
  const std::array<Expr, 2> RX = {Sym("R_Xs1"), Sym("R_Xs2")};
  const std::array<Expr, 2> RY = {Sym("R_Ys1"), Sym("R_Ys2")};
  const std::array<Expr, 2> X = {Sym("X_s1"), Sym("X_s2")};  // R_Zk dx_k
  const std::array<Expr, 2> Y = {Sym("Y_s1"), Sym("Y_s2")};  // R_Zk dy_k
  const Expr P = Sym("P");                                    // sum_k R_Zk y_k

  // Equations, each "== 0". Reactions on the legs, positive up (the convention
  // of (16)); (7) is written with F_k = -R_k.
  const Expr eq7x = RX[0] + RX[1] - s.m * s.xdd;
  const Expr eq7y = RY[0] + RY[1] - s.m * s.ydd;
  const Expr eq7z = RZ[0] + RZ[1] - s.m * load;
  const Expr eq12b_F = RZ[0] * (s.yF[0] - s.y_zmp) + RZ[1] * (s.yF[1] - s.y_zmp);
  std::array<Expr, 2> eq15x, eq15y;
  for (int k = 0; k < 2; ++k) {
    eq15x[k] = RX[k] * load - s.xdd * RZ[k];
    eq15y[k] = RY[k] * load - s.ydd * RZ[k];
  }
  const Expr eq12a = RZ[0] * (s.xF[0] - s.x_zmp) + X[0] + RZ[1] * (s.xF[1] - s.x_zmp) + X[1];
  const Expr eq9x = RZ[0] * s.yF[0] + Y[0] - zc[0] * RY[0] + RZ[1] * s.yF[1] + Y[1] - zc[1] * RY[1] +
                    s.m * s.gZ * s.y_cg;
  const Expr eq9y = zc[0] * RX[0] - (RZ[0] * s.xF[0] + X[0]) + zc[1] * RX[1] - (RZ[1] * s.xF[1] + X[1]) -
                    s.m * s.gZ * s.x_cg;
  const Expr eq9z = (RZ[0] * s.xF[0] + X[0]) * RY[0] / RZ[0] - (RZ[0] * s.yF[0] + Y[0]) * RX[0] / RZ[0] +
                    (RZ[1] * s.xF[1] + X[1]) * RY[1] / RZ[1] - (RZ[1] * s.yF[1] + Y[1]) * RX[1] / RZ[1];

  // --- The paper's finding: the simultaneous solve is singular on flat ground.
  // (15y) normalised (R_Yk - ydd/(zdd - g_Z) R_Zk = 0), so the product of the
  // pivots is the system's determinant.
  {
    const Expr ky = s.ydd / load;
    const Expr eq12b_P = P - s.y_zmp * (RZ[0] + RZ[1]);
    const Expr eq9x_P = P - zc[0] * RY[0] - zc[1] * RY[1] + s.m * s.gZ * s.y_cg;
    const LinearSolution sol = SolveLinear(
        std::vector<Expr>{eq7z, RY[0] - ky * RZ[0], RY[1] - ky * RZ[1], eq12b_P, eq9x_P},
        std::vector<Expr>{RZ[0], RZ[1], RY[0], RY[1], P});
    d.determinant_vanishes_on_flat_ground = false;
    d.simultaneous_denominators = sol.denominators;
    symbolic::ZeroTestOptions flat;
    flat.assumptions[s.zF[1]] = s.zF[0];
    for (const symbolic::Denominator& den : sol.denominators) {
      const bool zero = TestZero(den.expr, flat).identically_zero;
      d.vanishes_on_flat_ground.push_back(zero);
      if (zero && d.singular_denominator.IsZero()) d.singular_denominator = den.expr;
    }
    const std::vector<Expr> unknowns = {RZ[0], RZ[1], RY[0], RY[1], P};
    const std::vector<Expr> equations = {eq7z, RY[0] - ky * RZ[0], RY[1] - ky * RZ[1], eq12b_P, eq9x_P};
    const Expr determinant = d.determinant = Determinant(symbolic::Jacobian(equations, unknowns));
    // Proportional to (z_s1 - z_s2) ydd / (zdd - g_Z)? The ratio is constant
    // when its derivative along every stage symbol vanishes identically.
    const Expr ratio = determinant / ((s.zF[0] - s.zF[1]) * ky);
    d.singular_proportional = true;
    for (const Expr& x : s.All())
      d.singular_proportional = d.singular_proportional && TestZero(symbolic::Differentiate(ratio, x)).identically_zero;
    symbolic::Environment<double> at;
    double v = 0.3;
    for (const Expr& x : s.All()) at[x] = (v += 0.173);
    d.singular_ratio = symbolic::Evaluate(ratio, at);
    d.determinant_vanishes_on_flat_ground = TestZero(determinant, flat).identically_zero;
  }

  // --- The staged, singularity-free form.
  // (16): (7z) and (12b) with the vertical forces at the F points.
  const std::vector<Expr> rz = Solve({eq7z, eq12b_F}, {RZ[0], RZ[1]});
  // (17): the force directions (15).
  const std::vector<Expr> rxy = Solve({eq15x[0], eq15x[1], eq15y[0], eq15y[1]}, {RX[0], RX[1], RY[0], RY[1]});
  // (18)-(20a): (12a) with x_k = x_Fk + dx_k and the moment split equally.
  const std::vector<Expr> xm = Solve({eq12a, X[0] - X[1]}, {X[0], X[1]});
  // (20b) derived: (9x) with y_k = y_Fk + dy_k, z_k = z_Fk - h6, split equally.
  const std::vector<Expr> ym = Solve({eq9x, Y[0] - Y[1]}, {Y[0], Y[1]});

  SubstitutionMap forces;
  for (int k = 0; k < 2; ++k) forces[RZ[k]] = rz[k];
  DoubleSupportSolution& out = d.staged;
  for (int k = 0; k < 2; ++k) {
    out.RZ[k] = rz[k];
    out.RX[k] = symbolic::Substitute(rxy[k], forces);
    out.RY[k] = symbolic::Substitute(rxy[2 + k], forces);
  }
  for (int k = 0; k < 2; ++k) {
    forces[RX[k]] = out.RX[k];
    forces[RY[k]] = out.RY[k];
  }
  for (int k = 0; k < 2; ++k) {
    out.x_moment[k] = symbolic::Substitute(xm[k], forces);
    out.y_moment[k] = symbolic::Substitute(ym[k], forces);
    out.contact_ok[k] = symbolic::less(Expr(kContactLoadThreshold), out.RZ[k]);
    // Guarded: the divisor is replaced by 1 where the load is below threshold,
    // so no infinity is ever formed, and the offset is reported as 0.
    const Expr safe_load = symbolic::select(out.contact_ok[k], out.RZ[k], Expr(1.0));
    out.dx[k] = symbolic::select(out.contact_ok[k], out.x_moment[k] / safe_load, Expr(0.0));
    out.dy[k] = symbolic::select(out.contact_ok[k], out.y_moment[k] / safe_load, Expr(0.0));
  }
  // (22) with (17): sqrt(R_X^2 + R_Y^2) / |R_Z| = sqrt(xdd^2 + ydd^2) / (zdd - g_Z).
  out.mu = symbolic::sqrt(s.xdd * s.xdd + s.ydd * s.ydd) / load;

  // (20b) as printed, with the F of (16)-(20) read as the reactions.
  for (int k = 0; k < 2; ++k)
    d.dy_printed[k] = (-(RY[0] * zc[0] + RY[1] * zc[1] + RZ[0] * s.yF[0]) + RZ[1] * s.yF[1] + s.m * s.gZ * s.ydd) /
                      (Expr(2.0) * RZ[k]);
  for (auto& e : d.dy_printed) e = symbolic::Substitute(e, forces);

  // --- Substitution checks of every equation, claimed or not.
  SubstitutionMap all = forces;
  for (int k = 0; k < 2; ++k) {
    all[X[k]] = out.x_moment[k];
    all[Y[k]] = out.y_moment[k];
  }
  const auto check = [&](std::string eq, std::string statement, bool claimed, const Expr& residual) {
    const symbolic::ZeroTestResult z = TestZero(symbolic::Substitute(residual, all));
    d.checks.push_back({std::move(eq), std::move(statement), claimed, z.identically_zero, z.max_abs});
  };
  check("(7x)", "horizontal force balance along x", true, eq7x);
  check("(7y)", "horizontal force balance along y", true, eq7y);
  check("(7z)", "vertical force balance", true, eq7z);
  check("(12a)", "ZMP balance along x, at the contact points", true, eq12a);
  check("(12b)", "ZMP balance along y, at the F points", true, eq12b_F);
  check("(12b')", "ZMP balance along y, at the contact points y_k = y_Fk + dy_k", false,
        eq12b_F + Y[0] + Y[1]);
  check("(14)", "same direction of the contact offsets: dx1 dy2 = dx2 dy1", true,
        X[0] / RZ[0] * (Y[1] / RZ[1]) - X[1] / RZ[1] * (Y[0] / RZ[0]));
  for (int k = 0; k < 2; ++k) {
    check(k == 0 ? "(15x) s1" : "(15x) s2", "force along the resultant of gravity and inertia, x", true, eq15x[k]);
    check(k == 0 ? "(15y) s1" : "(15y) s2", "force along the resultant of gravity and inertia, y", true, eq15y[k]);
  }
  check("(9x)", "moment balance about x of R", true, eq9x);
  check("(9y)", "moment balance about y of R (static, as printed)", false, eq9y);
  check("(9z)", "moment balance about z of R", false, eq9z);
  check("(22)", "mu^2 R_Z^2 = R_X^2 + R_Y^2 for each leg", true,
        out.mu * out.mu * RZ[0] * RZ[0] - RX[0] * RX[0] - RY[0] * RY[0]);
  return d;
}

DoubleSupportSolution Compose(const DoubleSupportDerivation& d, const SubstitutionMap& stage_values) {
  DoubleSupportSolution out;
  const std::vector<Expr> staged = d.staged.All();
  const std::vector<Expr> composed = symbolic::Substitute(staged, stage_values);
  std::size_t i = 0;
  for (auto* a : {&out.RZ, &out.RX, &out.RY, &out.x_moment, &out.y_moment, &out.dx, &out.dy, &out.contact_ok})
    for (Expr& e : *a) e = composed[i++];
  out.mu = composed[i++];
  return out;
}

}  // namespace bipedgen::biped
