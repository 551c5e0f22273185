#include "derive/biped/paper.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>

#include "derive/symbolic/differentiate.h"
#include "derive/symbolic/evaluate.h"
#include "derive/symbolic/substitute.h"
#include "derive/symbolic/zero_test.h"

namespace bipedgen::biped {
namespace {

using symbolic::Environment;
using symbolic::Evaluate;

constexpr double kAgree = 1e-12;  // [m] numeric agreement of printed and derived terms
constexpr int kStates = 200;

// Random states of the whole robot: q in +-0.8 rad, qd +-2 rad/s, qdd +-10 rad/s^2.
std::vector<Environment<double>> RandomStates(const BipedDerivation& d) {
  std::mt19937_64 rng(2011);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Environment<double>> out;
  for (int n = 0; n < kStates; ++n) {
    Environment<double> env;
    for (int i = 0; i < kQ; ++i) {
      env[d.symbols.q[i]] = 0.8 * u(rng);
      env[d.symbols.qd[i]] = 2.0 * u(rng);
      env[d.symbols.qdd[i]] = 10.0 * u(rng);
    }
    for (int p = 0; p < kNumParams; ++p) env[d.symbols.params[p]] = d.parameters.defaults[p];
    out.push_back(std::move(env));
  }
  return out;
}

// The printed terms of eq. (2) for leg sign sigma, by length; `printed`
// selects the print as it stands, else the correction of (2b) (docs/model.md, errata).
struct Eq2Terms {
  std::array<double, 6> x{}, y{}, z{};  // indexed d0, l1, l2, l3, l4, l5
};
Eq2Terms PrintedEq2(const std::array<double, 6>& th, double sigma, const std::array<double, kNumParams>& p,
                    bool printed) {
  const double s1 = std::sin(th[0]), c1 = std::cos(th[0]), s2 = std::sin(th[1]), c2 = std::cos(th[1]);
  const double s3 = std::sin(th[2]), c3 = std::cos(th[2]);
  const double s34 = std::sin(th[2] + th[3]), c34 = std::cos(th[2] + th[3]);
  const double s345 = std::sin(th[2] + th[3] + th[4]), c345 = std::cos(th[2] + th[3] + th[4]);
  Eq2Terms t;
  t.x = {0.0, 0.0, -p[kL2] * s1 * s2, -p[kL3] * (c1 * s3 + s1 * s2 * c3), -p[kL4] * (c1 * s34 + s1 * s2 * c34),
         -p[kL5] * (c1 * s345 + s1 * s2 * c345)};
  t.y = {sigma * p[kD0] / 2, 0.0, (printed ? sigma : 1.0) * p[kL2] * c1 * s2, -p[kL3] * (s1 * s3 - c1 * s2 * c3),
         -p[kL4] * (s1 * s34 - c1 * s2 * c34),
         -p[kL5] * (printed ? (s1 * s345 + c1 * s2 * c345) : (s1 * s345 - c1 * s2 * c345))};
  t.z = {0.0, -p[kL1], -p[kL2] * c2, -p[kL3] * c2 * c3, -p[kL4] * c2 * c34, -p[kL5] * c2 * c345};
  return t;
}

std::string Num(double v) { return fmt::format("{:.3g}", v); }

}  // namespace

PaperComparison ComparePaper(const BipedDerivation& d, const model::RobotModel& robot, const WalkSamples& walk) {
  PaperComparison out;
  const std::vector<Environment<double>> states = RandomStates(d);
  const auto& p = d.parameters.defaults;
  const auto add = [&](std::string eq, double max_abs, std::string note) {
    out.rows.push_back({std::move(eq), max_abs <= kAgree, max_abs, std::move(note)});
  };

  // --- (2a-c) term by term: a derived term is l * d(coordinate)/dl, exact
  // because each coordinate is linear in each length.
  const std::array<int, 6> length_param = {kD0, kL1, kL2, kL3, kL4, kL5};
  const std::array<const char*, 6> length_name = {"d0", "l1", "l2", "l3", "l4", "l5"};
  for (const bool printed : {true, false}) {
    for (int c = 0; c < 3; ++c) {
      for (int t = 0; t < 6; ++t) {
        std::array<double, 2> worst{};
        for (int j = 0; j < 2; ++j) {
          const Vec3<Expr>& F = d.points[j].F();
          const Expr coord = c == 0 ? F.x : c == 1 ? F.y : F.z;
          const Expr& l = d.symbols.params[length_param[t]];
          const Expr term = l * symbolic::Differentiate(coord, l);
          for (const Environment<double>& env : states) {
            std::array<double, 6> th;
            for (int k = 0; k < 6; ++k) th[k] = env.at(d.symbols.q[j * 6 + k]);
            const Eq2Terms e = PrintedEq2(th, j == 0 ? 1.0 : -1.0, p, printed);
            const double want = c == 0 ? e.x[t] : c == 1 ? e.y[t] : e.z[t];
            worst[j] = std::max(worst[j], std::abs(Evaluate(term, env) - want));
          }
        }
        const double w = std::max(worst[0], worst[1]);
        if (!printed && c != 1) continue;  // the correction concerns (2b) only
        // The print has no d0 term in (2a), (2c) and no l1 term in (2a), (2b).
        if ((t == 0 && c != 1) || (t == 1 && c != 2)) continue;
        std::string note;
        if (w > kAgree)
          note = fmt::format("disagrees: left leg {} m, right leg {} m", Num(worst[0]), Num(worst[1]));
        add(fmt::format("(2{}) {} term{}", "abc"[c], length_name[t], printed ? "" : ", corrected (docs/model.md)"), w,
            note);
      }
    }
  }

  // --- (5) and (6) as printed, evaluated from the derived point masses.
  double worst5 = 0.0, worst6 = 0.0;
  for (int s1 = 0; s1 < 2; ++s1) {
    const SupportQuantities& sq = d.support[s1];
    for (const Environment<double>& env : states) {
      const double gZ = p[kGZ], OzR = Evaluate(sq.Oz_R, env);
      const double a0x = Evaluate(sq.a_R.x, env), a0y = Evaluate(sq.a_R.y, env), a0z = Evaluate(sq.a_R.z, env);
      const Vec3<double> b{Evaluate(d.geometry.body_com.x, env), Evaluate(d.geometry.body_com.y, env),
                           Evaluate(d.geometry.body_com.z, env)};
      double nx = p[kM0] * (a0z - gZ) * b.x - p[kM0] * a0x * (OzR + b.z);
      double ny = p[kM0] * (a0z - gZ) * b.y - p[kM0] * a0y * (OzR + b.z);
      double den = p[kM0] * (a0z - gZ);
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 6; ++k) {
          const double m = p[kM1 + k];
          const double x = Evaluate(d.points[j].com[k].x, env), y = Evaluate(d.points[j].com[k].y, env);
          const double z = Evaluate(d.points[j].com[k].z, env);
          const double ax = a0x + Evaluate(d.com_acceleration[j][k].x, env);
          const double ay = a0y + Evaluate(d.com_acceleration[j][k].y, env);
          const double az = a0z + Evaluate(d.com_acceleration[j][k].z, env);
          nx += m * (az - gZ) * x - m * ax * (OzR + z);
          ny += m * (az - gZ) * y - m * ay * (OzR + z);
          den += m * (az - gZ);
        }
      worst5 = std::max({worst5, std::abs(nx / den - Evaluate(sq.zmp5[0], env)),
                         std::abs(ny / den - Evaluate(sq.zmp5[1], env))});
      const double xg = Evaluate(d.r_cg.x, env), yg = Evaluate(d.r_cg.y, env), zg = OzR + Evaluate(d.r_cg.z, env);
      const double xdd = Evaluate(sq.a_cg.x, env), ydd = Evaluate(sq.a_cg.y, env), zdd = Evaluate(sq.a_cg.z, env);
      worst6 = std::max({worst6, std::abs(xg - xdd / (zdd - gZ) * zg - Evaluate(sq.zmp6[0], env)),
                         std::abs(yg - ydd / (zdd - gZ) * zg - Evaluate(sq.zmp6[1], env))});
    }
  }
  add("(5a, 5b) ZMP from all point masses", worst5, worst5 > kAgree ? "disagrees" : "");
  add("(6) ZMP from the CG", worst6, worst6 > kAgree ? "disagrees" : "");

  // --- (16)-(20) on the stage symbols, with the F of (16)-(20) read as the reactions.
  const DoubleSupportDerivation& ds = d.double_support;
  const DoubleSupportStage& s = ds.stage;
  const DoubleSupportSolution& st = ds.staged;
  const Expr load = s.zdd - s.gZ;
  const auto zero_test = [](const Expr& e) {
    const symbolic::ZeroTestResult z = symbolic::TestZero(e);
    return z.identically_zero ? 0.0 : static_cast<double>(z.max_abs);
  };
  const std::array<Expr, 2> p16 = {s.m * load * (s.y_zmp - s.yF[1]) / (s.yF[0] - s.yF[1]),
                                   s.m * load * (s.yF[0] - s.y_zmp) / (s.yF[0] - s.yF[1])};
  add("(16) F_Zs1, F_Zs2 as reactions (positive up)",
      std::max(zero_test(p16[0] - st.RZ[0]), zero_test(p16[1] - st.RZ[1])), "");
  add("(16) against (7)'s F (the force a leg exerts on the ground, F = -R)",
      std::max(zero_test(p16[0] + st.RZ[0]), zero_test(p16[1] + st.RZ[1])),
      "disagrees in sign: (7) makes the vertical components of F negative, (16) positive; (16)-(20) use the "
      "reactions");
  double w17 = 0.0;
  for (int k = 0; k < 2; ++k) {
    w17 = std::max(w17, zero_test(s.xdd / load * st.RZ[k] - st.RX[k]));
    w17 = std::max(w17, zero_test(s.ydd / load * st.RZ[k] - st.RY[k]));
  }
  add("(17) F_Xk, F_Yk", w17, "");
  const Expr moment = st.RZ[0] * (s.xF[0] - s.x_zmp) + st.RZ[1] * (s.xF[1] - s.x_zmp);
  const Expr dx1 = -moment / (Expr(2.0) * st.RZ[0]);
  // (12a) solved for dx_s2 given dx_s1, against (18) as printed.
  const Expr dx2_12a = -(moment + st.RZ[0] * dx1) / st.RZ[1];
  const Expr dx2_18 = -moment / st.RZ[1];
  add("(18) dx_s2 given dx_s1", zero_test(dx2_18 - dx2_12a),
      "disagrees: the print omits the F_Zs1 dx_s1 term of (12a); it is dx_s2 for dx_s1 = 0 (the two moments "
      "then add to the whole), and (19)-(20a) follow from splitting that moment equally");
  add("(19) dx_s1", zero_test(dx1 - st.x_moment[0] / st.RZ[0]), "");
  add("(20a) dx_k", std::max(zero_test(-moment / (Expr(2.0) * st.RZ[0]) - st.x_moment[0] / st.RZ[0]),
                             zero_test(-moment / (Expr(2.0) * st.RZ[1]) - st.x_moment[1] / st.RZ[1])),
      "");
  const double w20b = std::max(zero_test(ds.dy_printed[0] - st.y_moment[0] / st.RZ[0]),
                               zero_test(ds.dy_printed[1] - st.y_moment[1] / st.RZ[1]));
  add("(20b) dy_k as printed", w20b,
      "disagrees: m g_Z ydd_CG is N m/s^2, not a moment; the derived form from (9x) has m g_Z y_CG, and the "
      "signs of the F_Y z and F_Zs2 y_Fs2 terms differ");

  // --- (6) against (5) along a walk.
  double walk_max = 0.0, walk_sum2 = 0.0, walk_max_x = 0.0, walk_max_y = 0.0;
  for (std::size_t n = 0; n < walk.q.size(); ++n) {
    Environment<double> env;
    for (int i = 0; i < kQ; ++i) {
      env[d.symbols.q[i]] = walk.q[n][i];
      env[d.symbols.qd[i]] = walk.qd[n][i];
      env[d.symbols.qdd[i]] = walk.qdd[n][i];
    }
    for (int k = 0; k < kNumParams; ++k) env[d.symbols.params[k]] = p[k];
    const SupportQuantities& sq = d.support[walk.support[n]];
    const double dx = Evaluate(sq.zmp5[0], env) - Evaluate(sq.zmp6[0], env);
    const double dy = Evaluate(sq.zmp5[1], env) - Evaluate(sq.zmp6[1], env);
    walk_max_x = std::max(walk_max_x, std::abs(dx));
    walk_max_y = std::max(walk_max_y, std::abs(dy));
    walk_max = std::max(walk_max, std::hypot(dx, dy));
    walk_sum2 += dx * dx + dy * dy;
  }

  // --- The document.
  std::string m;
  m += "# The paper against the derivation\n\n";
  m += "Generated by `bipedgen derive --compare-paper` (do not edit by hand). Each printed equation of\n";
  m += "Trojnacki & Zielińska (2011) is set beside what bipedgen derives from the robot description\n";
  m += fmt::format("(`{}`, robot '{}') and checked numerically at {} random states (q within ±0.8 rad,\n",
                   "robots/" + std::string(std::filesystem::path(robot.urdf_path).filename()), robot.name, kStates);
  m += "qd ±2 rad/s, qdd ±10 rad/s²; parameters at the URDF's values), or, for the double-support\n";
  m += "formulas, by the engine's zero test on the stage symbols (32 random points in long double).\n";
  m += fmt::format("A row agrees when the largest difference is at most {:g} m (or the zero test proves the\n", kAgree);
  m += "difference identically zero). The rows named as corrections are the print's errors; this file shows them.\n\n";
  m += "## Summary\n\nDifferences are in metres for (2), (5), (6); for (16)-(20) they are the largest value of the\n";
  m += "difference at the zero test's random points of the stage symbols (no physical unit).\n\n";
  m += "| equation | agrees | largest difference | note |\n|---|---|---|---|\n";
  for (const PaperComparison::Row& r : out.rows)
    m += fmt::format("| {} | {} | {} | {} |\n", r.equation, r.agrees ? "yes" : "**no**",
                     r.max_abs_difference == 0.0 ? "0" : Num(r.max_abs_difference), r.note);

  m += "\n## Kinematics (eq. 2)\n\n";
  m += "The chain `Trans(0, σ d0/2, -l1) Rz(th1) Rx(th2) Trans(0,0,-l2) Ry(th3) Trans(0,0,-l3) Ry(th4)\n";
  m += "Trans(0,0,-l4) Ry(th5) Trans(0,0,-l5)` gives F. Each coordinate of F is linear in each length, so the\n";
  m += "derived term of a length l is `l ∂(coordinate)/∂l`, computed by the engine's differentiation and\n";
  m += "compared with the printed term. (2a) and (2c) agree term by term. Two printed terms of (2b) do not:\n";
  m += "the l2 term is `+ l2 c1 s2` for both legs (the print's `±` belongs to `d0/2` only: the right leg\n";
  m += "disagrees), and the l5 term is `- l5 (s1 s345 - c1 s2 c345)` (the print has `+`: both legs disagree).\n";
  m += "With the corrections of docs/model.md (errata) every term agrees.\n";

  m += "\n## ZMP (eq. 5, 6)\n\n";
  m += "(5) is the point on the ground where the horizontal moment of gravity and inertia of all point masses\n";
  m += "vanishes, with absolute accelerations `a_R + d²/dt² (R r_i)` and heights `O z_i = h6 - R z_Fs1 + R z_i`;\n";
  m += "bipedgen divides by `m (zdd_CG - g_Z)`, which equals the printed denominator `Σ m_i (zdd_i - g_Z)`.\n";
  m += "The kernels form the same numerator from the segments' accelerations relative to R and the CG's sums\n";
  m += "(`Σ m_i (r̈_iz x_i - r̈_ix z_i) + (a_Rz - g_Z) m x_CG - a_Rx m z_CG - O z_R m ẍ_CG`, dynamics.h), which\n";
  m += "the row above compares with the printed form.\n";
  m += "(6) keeps the CG only and drops the point masses' angular momentum about the CG.\n";
  if (!walk.q.empty())
    m += fmt::format(
        "Along the {} ({} samples), (6) is {:.2f} mm from (5) at most ({:.2f} mm in x, {:.2f} mm in y), "
        "{:.2f} mm RMS.\n",
        walk.description, walk.q.size(), walk_max * 1e3, walk_max_x * 1e3, walk_max_y * 1e3,
        std::sqrt(walk_sum2 / std::max<std::size_t>(1, walk.q.size())) * 1e3);

  m += "\n## Double support: the simultaneous solution is singular (section 5.3)\n\n";
  m += "Solving (7z), (15y) for both legs, (12b) and (9x) together for `R_Z1, R_Z2, R_Y1, R_Y2` and the\n";
  m += "lateral moment `P = Σ R_Zk y_k` with the engine's solver introduces these denominators (pivots):\n\n";
  m += "| pivot | denominator | zero when z_s1 = z_s2 |\n|---|---|---|\n";
  for (std::size_t i = 0; i < ds.simultaneous_denominators.size(); ++i)
    m += fmt::format("| {} | `{}` | {} |\n", ds.simultaneous_denominators[i].origin,
                     ds.simultaneous_denominators[i].expr.ToString(), ds.vanishes_on_flat_ground[i] ? "**yes**" : "no");
  if (!ds.singular_denominator.IsZero())
    m += fmt::format(
        "\nThe system's determinant equals `{:.6g} (z_s1 - z_s2) ydd_CG / (zdd_CG - g_Z)` identically ({}), zero on "
        "flat ground, and the solver's flagged pivot vanishes there: the paper's finding.\n",
        ds.singular_ratio, ds.singular_proportional ? "proved by the zero test" : "NOT proved");

  m += "\n## Double support: the staged form (eq. 16-20)\n\n";
  m += "Derived stage by stage with the solver, reactions on the legs positive up:\n\n";
  const char* leg[2] = {"s1", "s2"};
  for (int k = 0; k < 2; ++k) m += fmt::format("- (16) `R_Z{}` = `{}`\n", leg[k], st.RZ[k].ToString());
  for (int k = 0; k < 2; ++k) m += fmt::format("- (18-20a) `R_Z{0} dx_{0}` = `{1}`\n", leg[k], st.x_moment[k].ToString());
  for (int k = 0; k < 2; ++k) m += fmt::format("- (20b) `R_Z{0} dy_{0}` = `{1}`\n", leg[k], st.y_moment[k].ToString());
  m += fmt::format("- (22) `mu_k` = `{}`\n\n", st.mu.ToString());
  m += "(20b) is derived from (9x), the moment about the x axis of R with the body not rotating, with\n";
  m += "contact points `y_k = y_Fk + dy_k`, `z_k = z_Fk - h6` and the moment split equally\n";
  m += "(`R_Z1 dy1 = R_Z2 dy2`), as (18)-(20a) split the x moment. The print's `m g_Z ydd_CG` is a force\n";
  m += "times an acceleration, not a moment; the derived form has `m g_Z y_CG`.\n";
  m += fmt::format("Where a foot's load goes to zero the offsets divide by `R_Zk`: the kernels emit the moment form\n"
                   "`R_Zk dx_k` and a contact point guarded at `R_Zk > {:g} N`, with a status flag.\n\n",
                   kContactLoadThreshold);
  m += "Every equation checked by substitution of the staged solution (claimed: the stages are derived from it):\n\n";
  m += "| equation | what it says | claimed | holds |\n|---|---|---|---|\n";
  for (const EquationCheck& c : ds.checks)
    m += fmt::format("| {} | {} | {} | {} |\n", c.equation, c.statement, c.claimed ? "yes" : "no",
                     c.holds ? "yes" : "**no**");
  m += "\nThe staged form does not satisfy (9y) and (9z) (the paper says (17) uses the last equation of (9);\n";
  m += "the directions (15) fix the horizontal forces instead), and it satisfies (12b) at the F points but not at\n";
  m += "the shifted contact points: the y offsets of (20b) carry the inertial moment that the static (9) drops,\n";
  m += "`Σ R_Zk dy_k = m (z_CG ydd_CG - y_CG zdd_CG)` on flat ground with (6)'s ZMP.\n";
  m += R"(
## Other robots: the general derivation

Everything above is the paper's special case: each leg chained hip yaw, roll, pitch, knee, ankle
pitch, roll from the body, turning about exactly +z, +x, +y, +y, +y, +x of R at the zero pose, the legs
mirror images (`model::PaperParameters` accepts the robot). Its kernels take the named lengths and
masses `d0, l1..l5, h6, m0..m6, gZ` as parameters, the URDF's values their defaults (`generated/`).

`bipedgen derive --robot R.urdf --out DIR` derives the same quantities for any other robot the loader
accepts (docs/robot-files.md), from its own model (`derive/biped/parameters.cc`, `GeneralMap`):

- each leg's chain in the URDF's order (`LegModel::chain`): `T_k = T_{k-1} Trans(o_k) Rot(u_k, th_k)`,
  `o_k` the joint's offset and `u_k` its unit axis in R's axes at the zero pose (tilted or signed),
  `Rot` by Rodrigues' formula with the axis's numbers as constants (an axis exactly +x, +y or +z keeps
  the elementary rotation of eq. 2); intersecting axes are a zero offset;
- the kernels' joint inputs stay indexed by role (`thL1..thL6` = hip yaw, hip roll, hip pitch, knee,
  ankle pitch, ankle roll), each angle in the URDF's sign convention;
- each leg its own offsets, centres of mass, masses and sole point (the legs need not be mirror images),
  the body with every link outside the legs lumped in;
- the rates link by link, the CG (eq. 4), the ZMP (eq. 5, 6), single support (eq. 10) and the staged
  double support as above; the stage's `h6` is the standing foot's, and a foot with another `h6` has
  its F raised by the difference, so that each contact lies on its own sole (eq. 13).

The robot's numbers are constants in its kernels and only `gZ` stays a parameter
(`kNumParameters = 1`). The emitter prints shortest round-trip doubles, so the kernels hold the URDF's
values exactly. Parameters would buy little: with tilted axes no length is one coordinate, so each leg
would need every coordinate of every offset and centre of mass (over 80 numbers), none of which could
change alone without the URDF changing too; as numbers, the engine folds their zeros and ones away.
Another robot is another `derive`. The sway directions of `ZmpSensitivity` (+1 hip roll, -1 ankle
roll, eq. 3) are taken in the URDF's signs: for a robot whose roll axes point otherwise they are not
the paper's sway, and the full gradient beside them is what to use. The package in DIR is the same kernel set with its manifests and a
CMake library (docs/robot-files.md, "Kernels for another robot"). `--compare-paper` is refused for
such a robot: the printed equations are the paper robot's.
)";
  out.markdown = std::move(m);
  return out;
}

}  // namespace bipedgen::biped
