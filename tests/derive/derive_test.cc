// The biped derivation against independent computations: Eigen transforms
// from the URDF, finite differences along a smooth trajectory, the ZMP as the
// point where the horizontal moment vanishes, and the force balances.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/biped/dynamics.h>
#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/derive/symbolic/zero_test.h>
#include <bipedgen/model/robot_loader.h>
#include "tests/derive/reference_kinematics.h"

namespace bipedgen::biped {
namespace {

using symbolic::Environment;
using symbolic::Evaluate;

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

struct RobotCase {
  const char* name;
  const char* urdf;
  friend void PrintTo(const RobotCase& c, std::ostream* os) { *os << c.name; }
};
const RobotCase kRobots[] = {{"trojnacki2011", "robots/trojnacki2011.urdf"}, {"biped_b", "tests/fixtures/biped_b.urdf"}};

class Derivation : public ::testing::TestWithParam<RobotCase> {
 protected:
  static void SetUpTestSuite() {}
  void SetUp() override {
    robot_ = model::LoadRobot(Source(GetParam().urdf));
    d_ = DeriveBiped(robot_);
  }

  // A state on a smooth trajectory: q_i(t) = c_i + a_i sin(w_i t + p_i).
  struct Trajectory {
    std::array<double, kQ> c, a, w, p;
    double q(int i, double t) const { return c[i] + a[i] * std::sin(w[i] * t + p[i]); }
    double qd(int i, double t) const { return a[i] * w[i] * std::cos(w[i] * t + p[i]); }
    double qdd(int i, double t) const { return -a[i] * w[i] * w[i] * std::sin(w[i] * t + p[i]); }
  };
  Trajectory RandomTrajectory(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Trajectory tr;
    for (int i = 0; i < kQ; ++i) {
      tr.c[i] = 0.4 * u(rng);
      tr.a[i] = 0.3 * u(rng);
      tr.w[i] = 2.0 + 3.0 * std::abs(u(rng));
      tr.p[i] = 3.0 * u(rng);
    }
    return tr;
  }
  Environment<double> Env(const Trajectory& tr, double t) const {
    Environment<double> env;
    for (int i = 0; i < kQ; ++i) {
      env[d_.symbols.q[i]] = tr.q(i, t);
      env[d_.symbols.qd[i]] = tr.qd(i, t);
      env[d_.symbols.qdd[i]] = tr.qdd(i, t);
    }
    for (int p = 0; p < kNumParams; ++p) env[d_.symbols.params[p]] = d_.parameters.defaults[p];
    return env;
  }
  Eigen::Vector3d Eval(const Vec3<symbolic::Expr>& v, const Environment<double>& env) const {
    return {Evaluate(v.x, env), Evaluate(v.y, env), Evaluate(v.z, env)};
  }
  testing::ReferenceLeg Reference(int leg, const Trajectory& tr, double t) const {
    std::array<double, 6> th;
    for (int k = 0; k < 6; ++k) th[k] = tr.q(leg * 6 + k, t);
    return testing::ReferenceForwardKinematics(robot_.legs[leg], th);
  }

  model::RobotModel robot_;
  BipedDerivation d_;
};

TEST_P(Derivation, KinematicsMatchEigenTransformsOfTheUrdf) {
  std::mt19937_64 rng(7);
  const BipedGeometry<double> g =
      MakeGeometry<double>(d_.parameters.map, std::span<const double>(d_.parameters.defaults));
  for (int trial = 0; trial < 50; ++trial) {
    const Trajectory tr = RandomTrajectory(rng);
    const Environment<double> env = Env(tr, 0.0);
    for (int j = 0; j < 2; ++j) {
      const testing::ReferenceLeg ref = Reference(j, tr, 0.0);
      std::array<double, 6> th;
      for (int k = 0; k < 6; ++k) th[k] = tr.q(j * 6 + k, 0.0);
      const LegPoints<double> num = LegForwardKinematics(g.legs[j], th);
      for (int k = 0; k < 6; ++k) {
        EXPECT_LT((Eval(d_.points[j].joint[k], env) - ref.joint[k]).norm(), 1e-12);
        EXPECT_LT((Eval(d_.points[j].com[k], env) - ref.com[k]).norm(), 1e-12);
        EXPECT_LT((Eigen::Vector3d(num.com[k].x, num.com[k].y, num.com[k].z) - ref.com[k]).norm(), 1e-12);
      }
      EXPECT_LT((Eval(d_.points[j].S, env) - ref.S).norm(), 1e-12);
    }
  }
}

// The link-by-link rates (chain.h) against the other way to them: total time
// derivatives of the flattened positions, q -> qd -> qdd (J qd, J qdd + dJ/dt qd).
TEST_P(Derivation, LinkByLinkRatesEqualTotalTimeDerivatives) {
  const symbolic::RateMap& rates = d_.symbols.rates;
  for (int j = 0; j < 2; ++j) {
    std::vector<std::pair<Vec3<Expr>, Vec3<Expr>>> pairs;  // (position, velocity) and (velocity, acceleration)
    for (int k = 0; k < kJoints; ++k) {
      pairs.push_back({d_.points[j].com[k], d_.com_velocity[j][k]});
      pairs.push_back({d_.com_velocity[j][k], d_.com_acceleration[j][k]});
    }
    pairs.push_back({d_.points[j].F(), d_.F_velocity[j]});
    pairs.push_back({d_.F_velocity[j], d_.F_acceleration[j]});
    for (const auto& [x, xd] : pairs)
      for (const auto& [c, cd] : {std::pair{x.x, xd.x}, std::pair{x.y, xd.y}, std::pair{x.z, xd.z}})
        EXPECT_TRUE(symbolic::TestZero(symbolic::TimeDerivative(c, rates) - cd).identically_zero)
            << "leg " << j << ": d/dt " << c.ToString() << " != " << cd.ToString();
  }
  // The CG's, whose velocity comes from the legs' momentum.
  for (const auto& [x, xd] : {std::pair{d_.r_cg, d_.v_cg_rel}, std::pair{d_.v_cg_rel, d_.a_cg_rel}})
    for (const auto& [c, cd] : {std::pair{x.x, xd.x}, std::pair{x.y, xd.y}, std::pair{x.z, xd.z}})
      EXPECT_TRUE(symbolic::TestZero(symbolic::TimeDerivative(c, rates) - cd).identically_zero) << "CG";
}

// The kernels' eq. (5) (ZmpFromPointMassMoments) is the paper's form: the body
// and every segment with absolute accelerations.
TEST_P(Derivation, RearrangedZmpEqualsThePapersForm) {
  const BipedGeometry<Expr>& g = d_.geometry;
  for (const SupportQuantities& sq : d_.support) {
    std::vector<PointMassState<Expr>> masses;
    masses.push_back({g.body_mass, g.body_com, sq.a_R});
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < kJoints; ++k)
        masses.push_back({g.legs[j].mass[k], d_.points[j].com[k], sq.a_R + d_.com_acceleration[j][k]});
    const std::array<Expr, 2> paper = ZmpFromPointMasses(masses, sq.Oz_R, g.gZ, sq.vertical_load);
    for (int i = 0; i < 2; ++i)
      EXPECT_TRUE(symbolic::TestZero((paper[i] - sq.zmp5[i]) * sq.vertical_load).identically_zero)
          << "support " << static_cast<int>(sq.s1) << ", axis " << i;
  }
}

// The numeric twin of the link-by-link rates agrees with the derived ones.
TEST_P(Derivation, LinkByLinkRatesInDoublesMatchTheDerivation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const BipedGeometry<double> g = MakeGeometry<double>(d_.parameters.map, std::span<const double>(
                                                           d_.parameters.defaults.data(), kNumParams));
  for (int trial = 0; trial < 20; ++trial) {
    Environment<double> env;
    for (int p = 0; p < kNumParams; ++p) env[d_.symbols.params[p]] = d_.parameters.defaults[p];
    std::array<std::array<double, kJoints>, 3> x[2];
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < kJoints; ++k) {
        const int i = j * kJoints + k;
        env[d_.symbols.q[i]] = x[j][0][k] = 0.8 * u(rng);
        env[d_.symbols.qd[i]] = x[j][1][k] = 3.0 * u(rng);
        env[d_.symbols.qdd[i]] = x[j][2][k] = 20.0 * u(rng);
      }
    for (int j = 0; j < 2; ++j) {
      const LegPoints<double> pts = LegForwardKinematics(g.legs[j], x[j][0]);
      const LegRates<double> r = LegRatesLinkByLink(g.legs[j], pts, x[j][1], x[j][2]);
      const auto near = [&](const Vec3<double>& a, const Vec3<Expr>& b, const char* what, int k) {
        const Eigen::Vector3d e = Eval(b, env);
        EXPECT_LT((Eigen::Vector3d(a.x, a.y, a.z) - e).norm(), 1e-12 * (1.0 + e.norm())) << what << " " << j << "/" << k;
      };
      for (int k = 0; k < kJoints; ++k) {
        near(r.com_velocity[k], d_.com_velocity[j][k], "com velocity", k);
        near(r.com_acceleration[k], d_.com_acceleration[j][k], "com acceleration", k);
      }
      near(r.F_velocity, d_.F_velocity[j], "F velocity", kJoints);
      Vec3<double> momentum{};
      for (int k = 0; k < kJoints; ++k) momentum += g.legs[j].mass[k] * r.com_velocity[k];
      const Eigen::Vector3d p(r.momentum.x, r.momentum.y, r.momentum.z), q(momentum.x, momentum.y, momentum.z);
      EXPECT_LT((p - q).norm(), 1e-12 * (1.0 + q.norm())) << "momentum " << j;
      near(r.F_acceleration, d_.F_acceleration[j], "F acceleration", kJoints);
    }
  }
}

TEST_P(Derivation, VelocitiesAndAccelerationsMatchFiniteDifferences) {
  std::mt19937_64 rng(11);
  const double h = 1e-5;
  for (int trial = 0; trial < 10; ++trial) {
    const Trajectory tr = RandomTrajectory(rng);
    const double t = 0.37 * trial;
    const Environment<double> env = Env(tr, t), envp = Env(tr, t + h), envm = Env(tr, t - h);
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 6; ++k) {
        const Eigen::Vector3d fd_v = (Reference(j, tr, t + h).com[k] - Reference(j, tr, t - h).com[k]) / (2 * h);
        EXPECT_LT((Eval(d_.com_velocity[j][k], env) - fd_v).norm(), 1e-8) << "leg " << j << " segment " << k;
        const Eigen::Vector3d fd_a =
            (Eval(d_.com_velocity[j][k], envp) - Eval(d_.com_velocity[j][k], envm)) / (2 * h);
        EXPECT_LT((Eval(d_.com_acceleration[j][k], env) - fd_a).norm(), 1e-6) << "leg " << j << " segment " << k;
      }
      const Eigen::Vector3d fd_vF = (Reference(j, tr, t + h).joint[5] - Reference(j, tr, t - h).joint[5]) / (2 * h);
      EXPECT_LT((Eval(d_.F_velocity[j], env) - fd_vF).norm(), 1e-8);
    }
  }
}

// The ZMP computed without the derivation: positions from Eigen transforms,
// accelerations by finite differences, then the ground point about which the
// horizontal moment of gravity and inertia forces vanishes (two linear equations).
TEST_P(Derivation, Eq5ZmpIsWhereTheHorizontalMomentVanishes) {
  std::mt19937_64 rng(13);
  const double h = 1e-4;
  const auto& p = d_.parameters.defaults;
  for (int s1 = 0; s1 < 2; ++s1) {
    for (int trial = 0; trial < 10; ++trial) {
      const Trajectory tr = RandomTrajectory(rng);
      const double t = 0.21 * trial;
      std::array<testing::ReferenceLeg, 2> now, plus, minus;
      for (int j = 0; j < 2; ++j) {
        now[j] = Reference(j, tr, t);
        plus[j] = Reference(j, tr, t + h);
        minus[j] = Reference(j, tr, t - h);
      }
      const auto acc = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
        return Eigen::Vector3d((a - 2 * b + c) / (h * h));
      };
      const Eigen::Vector3d a_R = -acc(plus[s1].joint[5], now[s1].joint[5], minus[s1].joint[5]);
      const double Oz_R = p[kH6] - now[s1].joint[5].z();
      const Eigen::Vector3d g(0, 0, p[kGZ]);
      // Masses with absolute accelerations; positions in O relative to R's ground point.
      std::vector<std::tuple<double, Eigen::Vector3d, Eigen::Vector3d>> pm;
      pm.emplace_back(robot_.body.mass, robot_.body.com, a_R);
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 6; ++k)
          pm.emplace_back(robot_.legs[j].segments[k].mass, now[j].com[k],
                          a_R + acc(plus[j].com[k], now[j].com[k], minus[j].com[k]));
      // Moment about P = (px, py, -Oz_R) in R of f_i = m_i (g - a_i) at r_i:
      // M = sum (r_i - P) x f_i; its x and y components are affine in (px, py).
      const auto moment = [&](double px, double py) {
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        for (const auto& [mass, r, a] : pm) m += (r - Eigen::Vector3d(px, py, -Oz_R)).cross(mass * (g - a));
        return m;
      };
      const Eigen::Vector3d m0 = moment(0, 0), mx = moment(1, 0) - m0, my = moment(0, 1) - m0;
      Eigen::Matrix2d A;
      A << mx.x(), my.x(), mx.y(), my.y();
      const Eigen::Vector2d zmp = A.fullPivLu().solve(-Eigen::Vector2d(m0.x(), m0.y()));
      const Environment<double> env = Env(tr, t);
      EXPECT_NEAR(Evaluate(d_.support[s1].zmp5[0], env), zmp.x(), 1e-5);
      EXPECT_NEAR(Evaluate(d_.support[s1].zmp5[1], env), zmp.y(), 1e-5);
    }
  }
}

// Forces: single support (eq. 10) and the staged double support (eq. 16-20)
// satisfy (7) and the moment balance (9) about x they were derived from.
TEST_P(Derivation, ForcesSatisfyTheBalancesTheyWereDerivedFrom) {
  std::mt19937_64 rng(17);
  const auto& p = d_.parameters.defaults;
  double m = p[kM0];
  for (int k = 0; k < 6; ++k) m += 2 * p[kM1 + k];
  for (int s1 = 0; s1 < 2; ++s1) {
    const SupportQuantities& sq = d_.support[s1];
    const DoubleSupportSolution& ds = sq.double_support;
    for (int trial = 0; trial < 20; ++trial) {
      const Trajectory tr = RandomTrajectory(rng);
      const Environment<double> env = Env(tr, 0.1 * trial);
      const Eigen::Vector3d a = Eval(sq.a_cg, env), rcg = Eval(d_.r_cg, env);
      const Vec3<double> a_cg{a.x(), a.y(), a.z()}, r_cg{rcg.x(), rcg.y(), rcg.z()};
      const Vec3<double> zero{};
      const Eigen::Vector3d rss = Eval(sq.single_support_reaction, env);
      const Vec3<double> single = ForceResidual(m, a_cg, p[kGZ], Vec3<double>{rss.x(), rss.y(), rss.z()}, zero);
      EXPECT_LT(std::abs(single.x) + std::abs(single.y) + std::abs(single.z), 1e-10);

      std::array<Vec3<double>, 2> R, c;
      const std::array<int, 2> legs = {s1, 1 - s1};
      for (int k = 0; k < 2; ++k) {
        R[k] = {Evaluate(ds.RX[k], env), Evaluate(ds.RY[k], env), Evaluate(ds.RZ[k], env)};
        const Eigen::Vector3d F = Eval(d_.points[legs[k]].F(), env);
        ASSERT_EQ(Evaluate(ds.contact_ok[k], env), R[k].z > kContactLoadThreshold ? 1.0 : 0.0);
        if (R[k].z <= kContactLoadThreshold) continue;
        c[k] = {F.x() + Evaluate(ds.dx[k], env), F.y() + Evaluate(ds.dy[k], env), F.z() - p[kH6]};
        EXPECT_NEAR(Evaluate(ds.dx[k], env) * R[k].z, Evaluate(ds.x_moment[k], env), 1e-10);
      }
      const Vec3<double> f = ForceResidual(m, a_cg, p[kGZ], R[0], R[1]);
      EXPECT_LT(std::abs(f.x) + std::abs(f.y) + std::abs(f.z), 1e-10);
      if (R[0].z > kContactLoadThreshold && R[1].z > kContactLoadThreshold) {
        const Vec3<double> mom = MomentResidual(m, r_cg, p[kGZ], c[0], R[0], c[1], R[1]);
        EXPECT_NEAR(mom.x, 0.0, 1e-10);
      }
    }
  }
}

TEST_P(Derivation, EveryDivisionIsAudited) {
  // Building the specs proves each divisor is an audited quantity (or throws):
  // the product's and the benchmark's.
  std::vector<symbolic::KernelSpec> specs = BuildKernelSpecs(d_);
  EXPECT_EQ(specs.size(), 12u);
  for (symbolic::KernelSpec& s : BuildBenchKernelSpecs(d_)) specs.push_back(std::move(s));
  EXPECT_EQ(specs.size(), 16u);
  for (const symbolic::KernelSpec& s : specs) EXPECT_NO_THROW(symbolic::Emit(s)) << s.name;
}

INSTANTIATE_TEST_SUITE_P(Robots, Derivation, ::testing::ValuesIn(kRobots),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(DoubleSupport, SimultaneousSolveIsSingularOnFlatGround) {
  const DoubleSupportDerivation d = DeriveDoubleSupport();
  ASSERT_FALSE(d.singular_denominator.IsZero()) << "no denominator vanishes under z_s1 = z_s2";
  EXPECT_TRUE(d.singular_proportional) << d.determinant.ToString();
  EXPECT_TRUE(d.determinant_vanishes_on_flat_ground);
  EXPECT_NE(d.singular_ratio, 0.0);
}

TEST(DoubleSupport, StagedFormSatisfiesEveryEquationItClaims) {
  const DoubleSupportDerivation d = DeriveDoubleSupport();
  for (const EquationCheck& c : d.checks) {
    if (c.claimed) {
      EXPECT_TRUE(c.holds) << c.equation << " " << c.statement << " max |residual| " << double(c.max_abs);
    }
  }
  // What the staged form does not satisfy (docs/derivation.md says why).
  for (const char* eq : {"(9y)", "(9z)", "(12b')"}) {
    const auto it = std::find_if(d.checks.begin(), d.checks.end(), [&](const EquationCheck& c) { return c.equation == eq; });
    ASSERT_NE(it, d.checks.end());
    EXPECT_FALSE(it->holds) << eq;
  }
}

TEST(DoubleSupport, ZeroLoadGivesTheGuardedContactPointNotNaN) {
  const DoubleSupportDerivation d = DeriveDoubleSupport();
  const DoubleSupportStage& s = d.stage;
  Environment<double> env;
  double v = 0.01;
  for (const symbolic::Expr& x : s.All()) env[x] = (v += 0.013);
  env[s.m] = 1.5;
  env[s.gZ] = -9.81;
  env[s.zdd] = 0.3;
  env[s.yF[0]] = 0.031;
  env[s.yF[1]] = -0.031;
  env[s.zF[1]] = env[s.zF[0]];  // flat ground
  for (int k = 0; k < 2; ++k) {
    env[s.y_zmp] = env[s.yF[1 - k]];  // the ZMP under the other foot: R_Zk = 0 exactly
    EXPECT_EQ(Evaluate(d.staged.RZ[k], env), 0.0);
    EXPECT_EQ(Evaluate(d.staged.contact_ok[k], env), 0.0);
    EXPECT_EQ(Evaluate(d.staged.dx[k], env), 0.0);
    EXPECT_EQ(Evaluate(d.staged.dy[k], env), 0.0);
    for (const symbolic::Expr& e : d.staged.All()) EXPECT_TRUE(std::isfinite(Evaluate(e, env)));
  }
}

}  // namespace
}  // namespace bipedgen::biped
