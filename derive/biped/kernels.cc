#include <bipedgen/derive/biped/kernels.h>

#include <fmt/format.h>

#include <stdexcept>
#include <vector>

#include <bipedgen/derive/biped/dynamics.h>
#include <bipedgen/derive/symbolic/differentiate.h>
#include <bipedgen/derive/symbolic/traversal.h>
#include <bipedgen/derive/symbolic/zero_test.h>

namespace bipedgen::biped {
namespace {

using model::Side;
using symbolic::DivisionReason;
using symbolic::KernelArgument;
using symbolic::KernelOutput;
using symbolic::KernelSpec;

constexpr const char* kGenerator = "bipedgen derive";

const char* LegName(int j) { return j == 0 ? "L" : "R"; }
const char* SupportName(Side s1) { return s1 == Side::kLeft ? "Left" : "Right"; }

KernelArgument Argument(const std::string& name, const std::array<Expr, kQ>& symbols, const std::string& doc) {
  KernelArgument a{name, {symbols.begin(), symbols.end()}, {}, doc};
  for (const Expr& e : symbols) a.element_names.emplace_back(e.symbol_name());
  return a;
}

// The paper's robot takes all its named parameters; a general robot only g_Z
// (its numbers are constants in the kernels: parameters.h).
KernelArgument ParamsArgument(const BipedDerivation& d) {
  KernelArgument a{"params", {}, {}, ""};
  std::string doc = "robot parameters:";
  for (int p : d.parameters.kernel_params) {
    const ParameterInfo& info = ParameterTable()[p];
    a.symbols.push_back(d.symbols.params[p]);
    a.element_names.push_back(info.name);
    doc += fmt::format(" {} [{}]", info.name, info.unit);
  }
  a.doc = doc + " (layout and defaults: bipedgen::kernels::kParameterNames / kDefaultParameters)";
  return a;
}

std::string JointsDoc(const BipedDerivation& d) {
  if (d.parameters.paper_layout) return "joint angles thL1..thL6, thR1..thR6 [rad]";
  return "joint angles thL1..thL6, thR1..thR6 by role (hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll), "
         "in the URDF's sign convention [rad]";
}

std::vector<KernelArgument> StateArguments(const BipedDerivation& d) {
  const BipedSymbols& s = d.symbols;
  return {Argument("q", s.q, JointsDoc(d)),
          Argument("qd", s.qd, "joint speeds [rad/s]"),
          Argument("qdd", s.qdd, "joint accelerations [rad/s^2]"),
          ParamsArgument(d)};
}

void AddVec(std::vector<KernelOutput>& out, const std::string& name, const Vec3<Expr>& v, const std::string& doc) {
  out.push_back({name + "_x", v.x, doc + ", x"});
  out.push_back({name + "_y", v.y, doc + ", y"});
  out.push_back({name + "_z", v.z, doc + ", z"});
}

// The 25 outputs of the benchmark's core kernel.
std::vector<KernelOutput> CoreOutputs(const BipedDerivation& d, const SupportQuantities& sq) {
  std::vector<KernelOutput> out;
  for (int j = 0; j < 2; ++j)
    AddVec(out, fmt::format("F_{}", LegName(j)), d.points[j].F(), fmt::format("F_{} in R [m] (eq. 2)", LegName(j)));
  for (int j = 0; j < 2; ++j)
    AddVec(out, fmt::format("S_{}", LegName(j)), d.points[j].S, fmt::format("sole point S_{} in R [m]", LegName(j)));
  AddVec(out, "CG", d.r_cg, "CG in R [m] (eq. 4)");
  AddVec(out, "vCG", sq.v_cg, "CG absolute velocity [m/s]");
  AddVec(out, "aCG", sq.a_cg, "CG absolute acceleration [m/s^2]");
  out.push_back({"ZMP6_x", sq.zmp6[0], "ZMP from the CG in R, x [m] (eq. 6)"});
  out.push_back({"ZMP6_y", sq.zmp6[1], "ZMP from the CG in R, y [m] (eq. 6)"});
  out.push_back({"ZMP5_x", sq.zmp5[0], "ZMP from all point masses in R, x [m] (eq. 5)"});
  out.push_back({"ZMP5_y", sq.zmp5[1], "ZMP from all point masses in R, y [m] (eq. 5)"});
  return out;
}

// The 12 double-support outputs of the full kernel, per leg L, R.
std::vector<KernelOutput> DoubleSupportOutputs(const SupportQuantities& sq) {
  const DoubleSupportSolution& ds = sq.double_support;
  const int s1 = static_cast<int>(sq.s1);
  const auto leg = [s1](int j) { return j == s1 ? 0 : 1; };  // L/R -> s1/s2 index
  std::vector<KernelOutput> out;
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("RZ_{}", LegName(j)), ds.RZ[leg(j)], "double support: vertical reaction [N] (eq. 16)"});
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("RX_{}", LegName(j)), ds.RX[leg(j)], "double support: reaction along x [N] (eq. 17)"});
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("RY_{}", LegName(j)), ds.RY[leg(j)], "double support: reaction along y [N] (eq. 17)"});
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("dx_{}", LegName(j)), ds.dx[leg(j)],
                   "double support: contact point x - x_F [m] (eq. 20a); 0 where the load is below threshold"});
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("dy_{}", LegName(j)), ds.dy[leg(j)],
                   "double support: contact point y - y_F [m] (eq. 20b, derived); 0 where the load is below threshold"});
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("mu_{}", LegName(j)), ds.mu, "least friction coefficient (eq. 22)"});
  return out;
}

// Finds every divisor in the outputs and states why it cannot vanish: each is
// proved to be one of the audited quantities, or the kernel is not emitted.
void AuditDivisions(const BipedDerivation& d, const SupportQuantities& sq, KernelSpec& spec) {
  std::vector<Expr> roots, divisors;
  for (const KernelOutput& o : spec.outputs) roots.push_back(o.value);
  symbolic::PostOrder(roots, [&](Expr e) {
    if (e.kind() == symbolic::Kind::kPow && e.exponent() < 0 && !e.args()[0].is_constant())
      divisors.push_back(e.args()[0]);
  });
  const Expr separation = d.points[0].F().y - d.points[1].F().y;
  const std::string domain = fmt::format(
      "valid domain: zdd_CG - g_Z >= {} |g_Z|, |y_FL - y_FR| >= {} m; masses > 0 (checked when the robot is loaded)",
      kMinVerticalLoadFraction, d.parameters.min_foot_separation);
  for (const Expr& x : divisors) {
    DivisionReason r;
    if (x == d.geometry.total_mass) {
      r = {DivisionReason::Kind::kBounded, "total mass m = m0 + 2 (m1 + ... + m6) > 0: every mass is positive"};
    } else if (x == sq.vertical_load) {
      r = {DivisionReason::Kind::kBounded,
           fmt::format("m (zdd_CG - g_Z) >= {} m |g_Z| on the valid domain (the robot is not falling)",
                       kMinVerticalLoadFraction)};
    } else if (x == sq.zdd_cg_minus_gZ) {
      r = {DivisionReason::Kind::kBounded,
           fmt::format("zdd_CG - g_Z >= {} |g_Z| on the valid domain", kMinVerticalLoadFraction)};
    } else if (x.kind() == symbolic::Kind::kSelect && x.args()[2].is_constant() && !x.args()[2].IsZero()) {
      r = {DivisionReason::Kind::kGuarded,
           fmt::format("select(R_Zk > {} N, R_Zk, 1): a foot's load below threshold divides by 1 and the "
                       "contact offset is reported as 0 with its flag cleared",
                       kContactLoadThreshold)};
    } else if (symbolic::TestZero(x - separation).identically_zero ||
               symbolic::TestZero(x + separation).identically_zero) {
      r = {DivisionReason::Kind::kBounded,
           fmt::format("lateral separation of the feet |y_Fs1 - y_Fs2| >= {} m on the valid domain (eq. 16)",
                       d.parameters.min_foot_separation)};
    } else {
      throw std::logic_error("kernel " + spec.name + ": division by an unaudited quantity " + x.ToString());
    }
    r.text += "; " + domain;
    spec.denominators[x] = r;
  }
}

KernelSpec Spec(const BipedDerivation& d, const std::string& name, const std::string& doc,
                std::vector<KernelArgument> args, std::vector<KernelOutput> outputs, const SupportQuantities& sq) {
  KernelSpec spec;
  spec.name = name;
  spec.doc = doc;
  spec.arguments = std::move(args);
  spec.outputs = std::move(outputs);
  spec.generator = kGenerator;
  AuditDivisions(d, sq, spec);
  return spec;
}

std::string SupportDoc(Side s1) {
  return fmt::format("The {} foot stands still in O (s1 = {}); R moves opposite to F_{}'s motion relative to R.",
                     s1 == Side::kLeft ? "left" : "right", s1 == Side::kLeft ? "L" : "R",
                     s1 == Side::kLeft ? "L" : "R");
}

KernelSpec BalanceKernelSpec(const BipedDerivation& d, Side s1) {
  const SupportQuantities& sq = d.support[static_cast<int>(s1)];
  std::vector<KernelOutput> out = CoreOutputs(d, sq);
  for (KernelOutput& o : DoubleSupportOutputs(sq)) out.push_back(std::move(o));
  AddVec(out, "RSS", sq.single_support_reaction, "single support: reaction on the standing leg, at the ZMP [N] (eq. 10-11)");
  const DoubleSupportSolution& ds = sq.double_support;
  const int i1 = static_cast<int>(s1);
  const auto leg = [i1](int j) { return j == i1 ? 0 : 1; };
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("RZdx_{}", LegName(j)), ds.x_moment[leg(j)],
                   "double support: moment form R_Z dx [N m] (eq. 18-20a), exact at zero load"});
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("RZdy_{}", LegName(j)), ds.y_moment[leg(j)],
                   "double support: moment form R_Z dy [N m] (eq. 20b derived), exact at zero load"});
  for (int j = 0; j < 2; ++j)
    out.push_back({fmt::format("contact_ok_{}", LegName(j)), ds.contact_ok[leg(j)],
                   fmt::format("1 where RZ > {} N (dx, dy valid), else 0", kContactLoadThreshold)});
  out.push_back({"Oz_R", sq.Oz_R, "height of R above the ground, h6 - z_Fs1 [m]"});
  return Spec(d, fmt::format("Balance{}", SupportName(s1)),
              "Everything the runtime needs per sample: the core and full outputs, the single-support reaction, "
              "the moment forms and contact flags of double support, the height of R. " + SupportDoc(s1),
              StateArguments(d), std::move(out), sq);
}

// The reactions on both legs and their contact points as kernel arguments
// (after the state's), for the kernels that take the force distribution as given.
struct ContactSymbols {
  std::array<Vec3<Expr>, 2> reaction, contact;  // L, R
};
ContactSymbols AddContactArguments(std::vector<KernelArgument>& args, const std::string& reaction_doc) {
  std::array<Expr, 6> reaction, contact;
  std::array<std::string, 6> rnames, cnames;
  for (int j = 0; j < 2; ++j)
    for (int c = 0; c < 3; ++c) {
      rnames[3 * j + c] = fmt::format("R{}_{}", "XYZ"[c], LegName(j));
      cnames[3 * j + c] = fmt::format("c{}_{}", "xyz"[c], LegName(j));
      reaction[3 * j + c] = Expr::Symbol(rnames[3 * j + c]);
      contact[3 * j + c] = Expr::Symbol(cnames[3 * j + c]);
    }
  args.push_back({"reactions", {reaction.begin(), reaction.end()}, {rnames.begin(), rnames.end()}, reaction_doc});
  args.push_back({"contacts", {contact.begin(), contact.end()}, {cnames.begin(), cnames.end()},
                  "contact points of R_L, R_R in R [m]"});
  ContactSymbols out;
  for (int j = 0; j < 2; ++j) {
    out.reaction[j] = {reaction[3 * j], reaction[3 * j + 1], reaction[3 * j + 2]};
    out.contact[j] = {contact[3 * j], contact[3 * j + 1], contact[3 * j + 2]};
  }
  return out;
}

KernelSpec NewtonEulerKernelSpec(const BipedDerivation& d, Side s1) {
  const SupportQuantities& sq = d.support[static_cast<int>(s1)];
  std::vector<KernelArgument> args = StateArguments(d);
  const ContactSymbols cs = AddContactArguments(args, "reactions on the legs R_L, R_R (positive up) [N]");
  const Vec3<Expr>&rl = cs.reaction[0], &rr = cs.reaction[1], &cl = cs.contact[0], &cr = cs.contact[1];
  const BipedGeometry<Expr>& g = d.geometry;
  std::vector<KernelOutput> out;
  AddVec(out, "force", ForceResidual(g.total_mass, sq.a_cg, g.gZ, rl, rr),
         "(eq. 7) m a_CG - (R_L + R_R) - m g [N]: zero when the forces balance");
  AddVec(out, "moment", MomentResidual(g.total_mass, d.r_cg, g.gZ, cl, rl, cr, rr),
         "(eq. 9) sum r_k x R_k + r_CG x m g about R [N m]: zero when the static moments balance");
  return Spec(d, fmt::format("NewtonEuler{}", SupportName(s1)),
              "Newton-Euler residuals (eq. 7, 9) of given reactions and contact points. " + SupportDoc(s1),
              std::move(args), std::move(out), sq);
}

// Along the sway (eq. 3: th2L = th2R = th2, th6j = -th2j) the roll joints
// move by +1 (hip) and -1 (ankle) per unit of th2 on both legs. The kernel
// gives the partial derivatives with respect to th2, th2d and th2dd, so one
// call per sample serves every sway parameter p: d/dp = sum_l d/dl * dl/dp.
KernelSpec SensitivityKernelSpec(const BipedDerivation& d, Side s1) {
  const SupportQuantities& sq = d.support[static_cast<int>(s1)];
  const BipedSymbols& s = d.symbols;
  const std::vector<std::pair<std::string, Expr>> values = {
      {"ZMP5_x", sq.zmp5[0]},        {"ZMP5_y", sq.zmp5[1]},        {"ZMP6_x", sq.zmp6[0]},
      {"ZMP6_y", sq.zmp6[1]},        {"S_L_x", d.points[0].S.x},    {"S_L_y", d.points[0].S.y},
      {"S_R_x", d.points[1].S.x},    {"S_R_y", d.points[1].S.y}};
  std::vector<Expr> fs;
  for (const auto& [n, e] : values) fs.push_back(e);
  std::vector<KernelOutput> out;
  for (const auto& [n, e] : values) out.push_back({n, e, n + " in R [m]"});
  const std::array<const std::array<Expr, kQ>*, 3> levels = {&s.q, &s.qd, &s.qdd};
  const std::array<const char*, 3> level_name = {"th2", "th2d", "th2dd"};
  for (int level = 0; level < 3; ++level) {
    std::vector<Expr> vars, dirs;
    for (int leg = 0; leg < 2; ++leg) {
      vars.insert(vars.end(), {(*levels[level])[leg * kJoints + 1], (*levels[level])[leg * kJoints + 5]});
      dirs.insert(dirs.end(), {Expr(1.0), Expr(-1.0)});
    }
    const std::vector<Expr> dfs = symbolic::DirectionalDerivative(fs, vars, dirs);
    for (std::size_t i = 0; i < values.size(); ++i)
      out.push_back({fmt::format("d{}_d{}", values[i].first, level_name[level]), dfs[i],
                     fmt::format("partial derivative of {} with respect to the sway's {} [m per unit]",
                                 values[i].first, level_name[level])});
  }
  // The full gradient with respect to the state, for a balance that moves
  // every joint (the body's sagittal offset, realised by the legs' IK).
  for (const std::array<Expr, kQ>* level : levels) {
    const std::vector<Expr> vars(level->begin(), level->end());
    const std::vector<std::vector<Expr>> jac = symbolic::Jacobian(fs, vars);
    for (std::size_t i = 0; i < values.size(); ++i)
      for (std::size_t k = 0; k < vars.size(); ++k) {
        const std::string v(vars[k].symbol_name());
        out.push_back({fmt::format("d{}_d{}", values[i].first, v), jac[i][k],
                       fmt::format("partial derivative of {} with respect to {}", values[i].first, v)});
      }
  }
  return Spec(d, fmt::format("ZmpSensitivity{}", SupportName(s1)),
              "ZMP (eq. 5, 6) and sole points with their exact partial derivatives with respect to the sway "
              "angle th2 (eq. 3: th2L = th2R = th2, th6j = -th2j) and its rates: a sway parameter p changes them "
              "by sum_l d/dl dl/dp; then their gradient with respect to every joint angle, speed and "
              "acceleration. " + SupportDoc(s1),
              StateArguments(d), std::move(out), sq);
}

// Every joint origin and sole point of both legs in R, for drawing the robot.
KernelSpec SkeletonKernelSpec(const BipedDerivation& d) {
  std::vector<KernelOutput> out;
  for (int j = 0; j < 2; ++j) {
    for (int k = 0; k < kJoints; ++k)
      AddVec(out, fmt::format("J{}_{}", k + 1, LegName(j)), d.points[j].joint[k],
             fmt::format("origin of joint {} of leg {} in R [m]", k + 1, LegName(j)));
    AddVec(out, fmt::format("S_{}", LegName(j)), d.points[j].S, fmt::format("sole point S_{} in R [m]", LegName(j)));
  }
  std::vector<KernelArgument> args = {Argument("q", d.symbols.q, JointsDoc(d)),
                                      ParamsArgument(d)};
  return Spec(d, "Skeleton", "Joint origins (J6 is F) and sole points of both legs in R, for drawing the robot.",
              std::move(args), std::move(out), d.support[0]);
}

// Each leg's F and foot orientation in R, with the geometric Jacobian of the
// foot's motion with respect to that leg's six joints: dF/dth (linear) and the
// joint axes in R (angular). What the leg IK's Newton steps solve with.
KernelSpec LegKinematicsKernelSpec(const BipedDerivation& d) {
  std::vector<KernelOutput> out;
  for (int j = 0; j < 2; ++j) {
    const char* leg = LegName(j);
    const LegPoints<Expr>& p = d.points[j];
    AddVec(out, fmt::format("F_{}", leg), p.F(), fmt::format("F_{} in R [m] (eq. 2)", leg));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out.push_back({fmt::format("foot_{}_{}{}", leg, r, c), p.foot().m[r][c],
                       fmt::format("foot {} orientation in R, row {} column {}", leg, r, c)});
    const std::vector<Expr> f = {p.F().x, p.F().y, p.F().z};
    const std::vector<Expr> th(d.symbols.q.begin() + j * kJoints, d.symbols.q.begin() + (j + 1) * kJoints);
    const std::vector<std::vector<Expr>> jac = symbolic::Jacobian(f, th);
    const LegGeometry<Expr>& geometry = d.geometry.legs[j];
    for (int k = 0; k < kJoints; ++k) {
      const std::string q(th[k].symbol_name());
      for (int c = 0; c < 3; ++c)
        out.push_back({fmt::format("dF_{}_{}_d{}", leg, "xyz"[c], q), jac[c][k],
                       fmt::format("partial derivative of F_{} {} with respect to {} [m/rad]", leg, "xyz"[c], q)});
      int at = 0;  // the chain position of role k
      while (geometry.role[at] != k) ++at;
      AddVec(out, fmt::format("axis_{}", q), Column(p.frame[at], geometry.axis[at]),
             fmt::format("axis of {} in R (the foot's angular velocity per unit speed of {})", q, q));
    }
  }
  std::vector<KernelArgument> args = {Argument("q", d.symbols.q, JointsDoc(d)),
                                      ParamsArgument(d)};
  return Spec(d, "LegKinematics",
              "Each leg's F and foot orientation in R with the geometric Jacobian of the foot with respect to "
              "that leg's joints (linear: dF/dth; angular: the joint axes in R).",
              std::move(args), std::move(out), d.support[0]);
}

}  // namespace

KernelSpec CoreKernelSpec(const BipedDerivation& d, Side s1) {
  const SupportQuantities& sq = d.support[static_cast<int>(s1)];
  return Spec(d, fmt::format("Core{}", SupportName(s1)),
              "The benchmark's core kernel (docs/benchmarks.md, kernels in controllers): F and S points, CG position, absolute "
              "velocity and acceleration, ZMP by eq. (6) and (5). " + SupportDoc(s1),
              StateArguments(d), CoreOutputs(d, sq), sq);
}

KernelSpec FullKernelSpec(const BipedDerivation& d, Side s1) {
  const SupportQuantities& sq = d.support[static_cast<int>(s1)];
  std::vector<KernelOutput> out = CoreOutputs(d, sq);
  for (KernelOutput& o : DoubleSupportOutputs(sq)) out.push_back(std::move(o));
  return Spec(d, fmt::format("Full{}", SupportName(s1)),
              "The benchmark's full kernel: core plus the double-support distribution (eq. 16, 17, 20a, 20b "
              "derived, 22), reactions positive up. " + SupportDoc(s1),
              StateArguments(d), std::move(out), sq);
}

namespace {

// The joint torques the planned motion needs, from each leg's Newton-Euler
// equations: the segments beyond joint k (toward the foot) are moved by the
// joint's wrench, gravity and the foot's reaction, so the drive's torque on
// them about its axis u_k is
//   tau_k = u_k . [sum_i (r_i - p_k) x m_i (a_i - g) - (c - p_k) x R]
// with R the reaction on the leg at its contact point c (zero for a foot in
// the air) and a_i absolute (R's acceleration plus the segment's relative).
// Positive tau turns the child segment positively about the URDF's axis.
std::array<Expr, kQ> LegTorques(const BipedDerivation& d, const SupportQuantities& sq,
                                const std::array<Vec3<Expr>, 2>& reaction, const std::array<Vec3<Expr>, 2>& contact) {
  const BipedGeometry<Expr>& g = d.geometry;
  const Vec3<Expr> gravity{Expr(0.0), Expr(0.0), g.gZ};
  std::array<Expr, kQ> tau;
  for (int j = 0; j < 2; ++j) {
    const LegPoints<Expr>& p = d.points[j];
    const LegGeometry<Expr>& leg = g.legs[j];
    const Vec3<Expr>&r = reaction[j], &c = contact[j];
    // Walking inward from the foot, the distal sums grow by one segment per
    // joint: sum m_i (a_i - g) and sum r_i x m_i (a_i - g), so that the moment
    // about p_k is sum r_i x f_i - p_k x sum f_i.
    Vec3<Expr> force{}, moment{};
    for (int k = kJoints; k-- > 0;) {
      const Vec3<Expr> f = leg.mass[k] * (sq.a_R + d.com_acceleration[j][k] - gravity);
      force += f;
      moment += Cross(p.com[k], f);
      if (d.spin_rate[j][k]) moment += *d.spin_rate[j][k];
      const Vec3<Expr>& pk = p.joint[k];
      const Vec3<Expr> about = moment - Cross(pk, force) - Cross(c - pk, r);
      tau[j * kJoints + leg.role[k]] = Dot(Column(p.frame[k], leg.axis[k]), about);
    }
  }
  return tau;
}

const char* SegmentsName(const BipedDerivation& d) {
  return d.parameters.rigid_segments ? "rigid segments" : "point masses";
}

}  // namespace

KernelSpec JointTorqueKernelSpec(const BipedDerivation& d, Side s1) {
  const SupportQuantities& sq = d.support[static_cast<int>(s1)];
  std::vector<KernelArgument> args = StateArguments(d);
  const ContactSymbols cs =
      AddContactArguments(args, "reactions on the legs R_L, R_R (positive up) [N]; zero for a foot in the air");
  const std::array<Expr, kQ> tau = LegTorques(d, sq, cs.reaction, cs.contact);
  std::vector<KernelOutput> out;
  for (int i = 0; i < kQ; ++i)
    out.push_back({fmt::format("tau_{}", d.symbols.q[i].symbol_name()), tau[i],
                   fmt::format("torque of the drive of {} on its child segment, about the joint's axis [N m]",
                               d.symbols.q[i].symbol_name())});
  return Spec(d, fmt::format("JointTorques{}", SupportName(s1)),
              fmt::format("Joint torques (Newton-Euler of each leg's segments beyond the joint) of given reactions and "
                          "contact points, {}. {}",
                          SegmentsName(d), SupportDoc(s1)),
              std::move(args), std::move(out), sq);
}

// The joint torques of the motion alone: JointTorques on the force
// distribution the runtime reads from Balance (single support: eq. 10-11 at
// the ZMP on s1, nothing on s2; double support: eq. 16-20b, each contact point
// F_k + (dx_k, dy_k, -h6)), with their derivative along a direction of the
// state. The optimizer's torque rows take one call per variable a sample
// depends on; a full Jacobian in the 36 state entries would be 36 times the
// torques' size.
KernelSpec TorqueSensitivityKernelSpec(const BipedDerivation& d, Side s1) {
  const SupportQuantities& sq = d.support[static_cast<int>(s1)];
  const BipedSymbols& s = d.symbols;
  const int i1 = static_cast<int>(s1);
  std::vector<KernelArgument> args = StateArguments(d);
  const Expr both = Expr::Symbol("double_support");
  args.push_back({"double_support", {both}, {"double_support"}, "1 in double support, 0 in single support on s1"});
  std::vector<Expr> state, direction;
  std::vector<std::string> names;
  for (const std::array<Expr, kQ>* level : {&s.q, &s.qd, &s.qdd})
    for (const Expr& e : *level) {
      state.push_back(e);
      names.push_back(fmt::format("d{}", e.symbol_name()));
      direction.push_back(Expr::Symbol(names.back()));
    }
  args.push_back({"direction", direction, names, "the direction of the state: dq, then dqd, then dqdd"});

  const DoubleSupportSolution& ds = sq.double_support;
  const Expr zero(0.0);
  std::array<Vec3<Expr>, 2> reaction, contact;
  for (int j = 0; j < 2; ++j) {
    const int k = j == i1 ? 0 : 1;  // ds is indexed s1, s2
    const Vec3<Expr> F = d.points[j].F();
    const Vec3<Expr> r_ds{ds.RX[k], ds.RY[k], ds.RZ[k]};
    const Vec3<Expr> c_ds{F.x + ds.dx[k], F.y + ds.dy[k], F.z - d.geometry.leg_h6[j]};
    const Vec3<Expr> r_ss = j == i1 ? sq.single_support_reaction : Vec3<Expr>{zero, zero, zero};
    const Vec3<Expr> c_ss = j == i1 ? Vec3<Expr>{sq.zmp5[0], sq.zmp5[1], -sq.Oz_R} : Vec3<Expr>{zero, zero, zero};
    reaction[j] = {symbolic::select(both, r_ds.x, r_ss.x), symbolic::select(both, r_ds.y, r_ss.y),
                   symbolic::select(both, r_ds.z, r_ss.z)};
    contact[j] = {symbolic::select(both, c_ds.x, c_ss.x), symbolic::select(both, c_ds.y, c_ss.y),
                  symbolic::select(both, c_ds.z, c_ss.z)};
  }
  const std::array<Expr, kQ> tau = LegTorques(d, sq, reaction, contact);
  const std::vector<Expr> fs(tau.begin(), tau.end());
  const std::vector<Expr> dtau = symbolic::DirectionalDerivative(fs, state, direction);
  std::vector<KernelOutput> out;
  for (int i = 0; i < kQ; ++i)
    out.push_back({fmt::format("tau_planned_{}", s.q[i].symbol_name()), tau[i],
                   fmt::format("torque of the drive of {} under the planned force distribution [N m]",
                               s.q[i].symbol_name())});
  for (int i = 0; i < kQ; ++i)
    out.push_back({fmt::format("dtau_planned_{}", s.q[i].symbol_name()), dtau[i],
                   fmt::format("derivative of tau_planned_{} along the direction [N m per unit]",
                               s.q[i].symbol_name())});
  return Spec(d, fmt::format("TorqueSensitivity{}", SupportName(s1)),
              fmt::format("Joint torques of the planned force distribution (JointTorques on Balance's reactions and "
                          "contact points), {}, with their derivative along a direction of the state. {}",
                          SegmentsName(d), SupportDoc(s1)),
              std::move(args), std::move(out), sq);
}

std::vector<KernelSpec> BuildKernelSpecs(const BipedDerivation& d) {
  std::vector<KernelSpec> specs;
  for (Side s1 : {Side::kLeft, Side::kRight}) {
    specs.push_back(BalanceKernelSpec(d, s1));
    specs.push_back(NewtonEulerKernelSpec(d, s1));
    specs.push_back(JointTorqueKernelSpec(d, s1));
    specs.push_back(SensitivityKernelSpec(d, s1));
  }
  specs.push_back(SkeletonKernelSpec(d));
  specs.push_back(LegKinematicsKernelSpec(d));
  for (Side s1 : {Side::kLeft, Side::kRight}) specs.push_back(TorqueSensitivityKernelSpec(d, s1));
  return specs;
}

std::vector<KernelSpec> BuildBenchKernelSpecs(const BipedDerivation& d) {
  std::vector<KernelSpec> specs;
  for (Side s1 : {Side::kLeft, Side::kRight}) {
    specs.push_back(CoreKernelSpec(d, s1));
    specs.push_back(FullKernelSpec(d, s1));
  }
  return specs;
}

}  // namespace bipedgen::biped
