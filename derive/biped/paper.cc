#include <bipedgen/derive/biped/paper.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>

#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/substitute.h>
#include <bipedgen/derive/symbolic/zero_test.h>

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

std::string Num(double v) { return fmt::format("{:.3g}", v); }  // in a row's note

void AddRow(std::vector<PaperRow>& rows, std::string equation, double max_abs, std::string note) {
  rows.push_back({std::move(equation), max_abs <= kAgree, max_abs, std::move(note)});
}

// (2a-c) term by term: a derived term is l * d(coordinate)/dl, exact
// because each coordinate is linear in each length.
void CompareKinematics(const BipedDerivation& d, const std::vector<Environment<double>>& states,
                       std::vector<PaperRow>& rows) {
  const auto& p = d.parameters.defaults;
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
        AddRow(rows,
               fmt::format("(2{}) {} term{}", "abc"[c], length_name[t], printed ? "" : ", corrected (docs/model.md)"),
               w, note);
      }
    }
  }
}

// (5) and (6) as printed, evaluated from the derived point masses.
void CompareZmp(const BipedDerivation& d, const std::vector<Environment<double>>& states,
                std::vector<PaperRow>& rows) {
  const auto& p = d.parameters.defaults;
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
  AddRow(rows, "(5a, 5b) ZMP from all point masses", worst5, worst5 > kAgree ? "disagrees" : "");
  AddRow(rows, "(6) ZMP from the CG", worst6, worst6 > kAgree ? "disagrees" : "");
}

// (16)-(20) on the stage symbols, with the F of (16)-(20) read as the reactions.
void CompareDoubleSupport(const BipedDerivation& d, std::vector<PaperRow>& rows) {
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
  AddRow(rows, "(16) F_Zs1, F_Zs2 as reactions (positive up)",
      std::max(zero_test(p16[0] - st.RZ[0]), zero_test(p16[1] - st.RZ[1])), "");
  AddRow(rows, "(16) against (7)'s F (the force a leg exerts on the ground, F = -R)",
      std::max(zero_test(p16[0] + st.RZ[0]), zero_test(p16[1] + st.RZ[1])),
      "disagrees in sign: (7) makes the vertical components of F negative, (16) positive; (16)-(20) use the "
      "reactions");
  double w17 = 0.0;
  for (int k = 0; k < 2; ++k) {
    w17 = std::max(w17, zero_test(s.xdd / load * st.RZ[k] - st.RX[k]));
    w17 = std::max(w17, zero_test(s.ydd / load * st.RZ[k] - st.RY[k]));
  }
  AddRow(rows, "(17) F_Xk, F_Yk", w17, "");
  const Expr moment = st.RZ[0] * (s.xF[0] - s.x_zmp) + st.RZ[1] * (s.xF[1] - s.x_zmp);
  const Expr dx1 = -moment / (Expr(2.0) * st.RZ[0]);
  // (12a) solved for dx_s2 given dx_s1, against (18) as printed.
  const Expr dx2_12a = -(moment + st.RZ[0] * dx1) / st.RZ[1];
  const Expr dx2_18 = -moment / st.RZ[1];
  AddRow(rows, "(18) dx_s2 given dx_s1", zero_test(dx2_18 - dx2_12a),
      "disagrees: the print omits the F_Zs1 dx_s1 term of (12a); it is dx_s2 for dx_s1 = 0 (the two moments "
      "then add to the whole), and (19)-(20a) follow from splitting that moment equally");
  AddRow(rows, "(19) dx_s1", zero_test(dx1 - st.x_moment[0] / st.RZ[0]), "");
  AddRow(rows, "(20a) dx_k",
         std::max(zero_test(-moment / (Expr(2.0) * st.RZ[0]) - st.x_moment[0] / st.RZ[0]),
                  zero_test(-moment / (Expr(2.0) * st.RZ[1]) - st.x_moment[1] / st.RZ[1])),
         "");
  const double w20b = std::max(zero_test(ds.dy_printed[0] - st.y_moment[0] / st.RZ[0]),
                               zero_test(ds.dy_printed[1] - st.y_moment[1] / st.RZ[1]));
  AddRow(rows, "(20b) dy_k as printed", w20b,
      "disagrees: m g_Z ydd_CG is N m/s^2, not a moment; the derived form from (9x) has m g_Z y_CG, and the "
      "signs of the F_Y z and F_Zs2 y_Fs2 terms differ");
}

// (6) against (5) along a walk.
std::optional<PaperFindings::WalkDistance> WalkZmpDistance(const BipedDerivation& d, const WalkSamples& walk) {
  if (walk.q.empty()) return std::nullopt;
  const auto& p = d.parameters.defaults;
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
  const double rms = std::sqrt(walk_sum2 / static_cast<double>(walk.q.size()));
  return PaperFindings::WalkDistance{walk.description, walk.q.size(), walk_max, walk_max_x, walk_max_y, rms};
}

}  // namespace

PaperFindings ComputePaperFindings(const BipedDerivation& d, const model::RobotModel& robot,
                                   const WalkSamples& walk) {
  PaperFindings out;
  out.urdf_file = std::filesystem::path(robot.urdf_path).filename().string();
  out.robot_name = robot.name;
  out.random_states = kStates;
  out.agreement = kAgree;
  const std::vector<Environment<double>> states = RandomStates(d);
  CompareKinematics(d, states, out.rows);
  CompareZmp(d, states, out.rows);
  CompareDoubleSupport(d, out.rows);
  out.walk = WalkZmpDistance(d, walk);

  // The derivation's own double support, as the document shows it.
  const DoubleSupportDerivation& ds = d.double_support;
  const DoubleSupportSolution& st = ds.staged;
  for (std::size_t i = 0; i < ds.simultaneous_denominators.size(); ++i)
    out.pivots.push_back({ds.simultaneous_denominators[i].origin, ds.simultaneous_denominators[i].expr.ToString(),
                          static_cast<bool>(ds.vanishes_on_flat_ground[i])});
  out.singular = !ds.singular_denominator.IsZero();
  out.singular_ratio = ds.singular_ratio;
  out.singular_proportional = ds.singular_proportional;
  for (int k = 0; k < 2; ++k) {
    out.RZ[k] = st.RZ[k].ToString();
    out.x_moment[k] = st.x_moment[k].ToString();
    out.y_moment[k] = st.y_moment[k].ToString();
  }
  out.mu = st.mu.ToString();
  out.checks = ds.checks;
  return out;
}

PaperComparison ComparePaper(const BipedDerivation& d, const model::RobotModel& robot, const WalkSamples& walk) {
  PaperFindings findings = ComputePaperFindings(d, robot, walk);
  PaperComparison out;
  out.markdown = RenderPaperFindings(findings);
  out.rows = std::move(findings.rows);
  return out;
}

}  // namespace bipedgen::biped
