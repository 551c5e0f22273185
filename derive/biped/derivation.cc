#include <bipedgen/derive/biped/derivation.h>

#include <string>

#include <bipedgen/derive/biped/dynamics.h>
#include <bipedgen/derive/symbolic/substitute.h>

namespace bipedgen::biped {
namespace {

using model::Side;

}  // namespace

BipedSymbols BipedSymbols::Make() {
  BipedSymbols s;
  const char* legs = "LR";
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < kJoints; ++k) {
      const std::string suffix = std::string(1, legs[j]) + std::to_string(k + 1);
      const int i = j * kJoints + k;
      s.q[i] = Expr::Symbol("th" + suffix);
      s.qd[i] = Expr::Symbol("thd" + suffix);
      s.qdd[i] = Expr::Symbol("thdd" + suffix);
      s.dq[i] = Expr::Symbol("dth" + suffix);
      s.dqd[i] = Expr::Symbol("dthd" + suffix);
      s.dqdd[i] = Expr::Symbol("dthdd" + suffix);
      s.rates[s.q[i]] = s.qd[i];
      s.rates[s.qd[i]] = s.qdd[i];
    }
  for (int p = 0; p < kNumParams; ++p) s.params[p] = Expr::Symbol(ParameterTable()[p].name);
  return s;
}

BipedDerivation DeriveBiped(const model::RobotModel& robot, model::InertiaModel inertia) {
  BipedDerivation d;
  d.symbols = BipedSymbols::Make();
  d.parameters = ReadParameters(robot, inertia);
  const BipedSymbols& s = d.symbols;
  d.geometry = MakeGeometry<Expr>(d.parameters.map, std::span<const Expr>(s.params));
  const BipedGeometry<Expr>& g = d.geometry;

  // Kinematics (eq. 2) and its rates, J qd and J qdd + dJ/dt qd, computed
  // link by link (chain.h) rather than as total time derivatives of each point.
  std::array<Vec3<Expr>, 2> momentum;  // relative to R, per leg
  for (int j = 0; j < 2; ++j) {
    std::array<Expr, kJoints> th, thd, thdd;
    for (int k = 0; k < kJoints; ++k) {  // along the chain; q is indexed by role
      const int i = j * kJoints + g.legs[j].role[k];
      th[k] = s.q[i];
      thd[k] = s.qd[i];
      thdd[k] = s.qdd[i];
    }
    d.points[j] = LegForwardKinematics(g.legs[j], th);
    const LegRates<Expr> rates = LegRatesLinkByLink(g.legs[j], d.points[j], thd, thdd);
    d.com_velocity[j] = rates.com_velocity;
    d.com_acceleration[j] = rates.com_acceleration;
    d.F_velocity[j] = rates.F_velocity;
    d.F_acceleration[j] = rates.F_acceleration;
    momentum[j] = rates.momentum;
    d.spin_rate[j] = rates.spin_rate;
  }
  // The rigid segments' rates of angular momentum, summed (R does not rotate).
  std::optional<Vec3<Expr>> spin;
  for (const auto& leg : d.spin_rate)
    for (const std::optional<Vec3<Expr>>& h : leg)
      if (h) spin = spin ? *spin + *h : *h;

  // CG (eq. 4), and its velocity and acceleration relative to R.
  Vec3<Expr> mr = g.body_mass * g.body_com, mv = momentum[0] + momentum[1], ma;
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < kJoints; ++k) {
      const Expr& m = g.legs[j].mass[k];
      mr += m * d.points[j].com[k];
      ma += m * d.com_acceleration[j][k];
    }
  const Expr inv_m = Expr(1.0) / g.total_mass;
  d.r_cg = inv_m * mr;
  d.v_cg_rel = inv_m * mv;
  d.a_cg_rel = inv_m * ma;

  d.double_support = DeriveDoubleSupport();
  const DoubleSupportStage& stage = d.double_support.stage;

  for (int s1 = 0; s1 < 2; ++s1) {
    const int s2 = 1 - s1;
    SupportQuantities& sq = d.support[s1];
    sq.s1 = static_cast<Side>(s1);
    // Section 4.5: F_s1 does not move in O and R does not rotate, so R moves
    // opposite to F_s1's motion relative to R.
    const Vec3<Expr> zero{};
    sq.a_R = zero - d.F_acceleration[s1];
    const Vec3<Expr> v_R = zero - d.F_velocity[s1];
    sq.v_cg = v_R + d.v_cg_rel;
    sq.a_cg = sq.a_R + d.a_cg_rel;
    sq.Oz_R = g.leg_h6[s1] - d.points[s1].F().z;
    sq.zdd_cg_minus_gZ = sq.a_cg.z - g.gZ;
    sq.vertical_load = g.total_mass * sq.zdd_cg_minus_gZ;

    // (eq. 5): every segment with its acceleration relative to R (the body's
    // is zero), the rest through the CG's sums (dynamics.h); rigid segments
    // add their spin.
    std::vector<PointMassState<Expr>> segments;
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < kJoints; ++k)
        segments.push_back({g.legs[j].mass[k], d.points[j].com[k], d.com_acceleration[j][k]});
    const Vec3<Expr> m_a_cg = ma + g.total_mass * sq.a_R;
    sq.zmp5 = ZmpFromPointMassMoments(segments, mr, m_a_cg, sq.a_R, sq.Oz_R, g.gZ, sq.vertical_load,
                                      spin ? &*spin : nullptr);
    sq.zmp6 = ZmpFromCg(d.r_cg, sq.a_cg, sq.Oz_R + d.r_cg.z, sq.zdd_cg_minus_gZ);
    sq.single_support_reaction = SingleSupportReaction(g.total_mass, sq.a_cg, g.gZ);

    // The staged double support, its stage symbols bound to this support's values.
    symbolic::SubstitutionMap bind;
    bind[stage.x_zmp] = sq.zmp5[0];
    bind[stage.y_zmp] = sq.zmp5[1];
    bind[stage.xdd] = sq.a_cg.x;
    bind[stage.ydd] = sq.a_cg.y;
    bind[stage.zdd] = sq.a_cg.z;
    bind[stage.x_cg] = d.r_cg.x;
    bind[stage.y_cg] = d.r_cg.y;
    const std::array<int, 2> legs = {s1, s2};
    for (int k = 0; k < 2; ++k) {
      bind[stage.xF[k]] = d.points[legs[k]].F().x;
      bind[stage.yF[k]] = d.points[legs[k]].F().y;
      bind[stage.zF[k]] = d.points[legs[k]].F().z;
      // The stage's one h6 is s1's; a leg with another h6 has its F raised by
      // the difference so that z_F - h6 stays its sole's height (eq. 13).
      if (!(g.leg_h6[legs[k]] == g.leg_h6[s1]))
        bind[stage.zF[k]] = d.points[legs[k]].F().z + (g.leg_h6[s1] - g.leg_h6[legs[k]]);
    }
    bind[stage.m] = g.total_mass;
    bind[stage.gZ] = g.gZ;
    bind[stage.h6] = g.leg_h6[s1];
    // The stage's divisors must be the very nodes the kernels audit.
    sq.double_support = Compose(d.double_support, bind);
  }
  return d;
}

}  // namespace bipedgen::biped
