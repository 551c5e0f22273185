// The general derivation's own parts (derive/biped/parameters.cc, GeneralMap):
// which robots take it, and the double support of legs whose soles lie at
// different heights below F (eq. 13 per leg), checked by the moment balance
// (9x) at each leg's own contact height.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>

namespace bipedgen::biped {
namespace {

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

TEST(GeneralDerivation, OnlyThePapersRobotKeepsItsParameters) {
  EXPECT_TRUE(DeriveBiped(model::LoadRobot(Source("robots/trojnacki2011.urdf"))).parameters.paper_layout);
  for (const char* urdf : {"robots/igus_op.urdf", "robots/unitree_g1_12dof.urdf"}) {
    const BipedDerivation d = DeriveBiped(model::LoadRobot(Source(urdf)));
    EXPECT_FALSE(d.parameters.paper_layout) << urdf;
    EXPECT_EQ(d.parameters.kernel_params, std::vector<int>{model::kGZ}) << urdf;
  }
}

// The valid domain's bound on the feet's lateral separation is the paper's
// 2 cm, or a third of a narrower robot's stance: the paper's robot (stance
// 62 mm) and the real robots keep 2 cm, a robot with its hips 30 mm apart
// gets 1 cm, in its derivation and so in its manifests and header.
TEST(GeneralDerivation, TheFeetsLateralBoundIsTheRobots) {
  for (const char* urdf : {"robots/trojnacki2011.urdf", "robots/igus_op.urdf", "robots/unitree_g1_12dof.urdf"})
    EXPECT_EQ(MinFootSeparation(model::LoadRobot(Source(urdf))), kMinFootSeparation) << urdf;
  model::RobotModel narrow = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  narrow.legs[0].joints[0].origin_xyz.y() = 0.015;
  narrow.legs[1].joints[0].origin_xyz.y() = -0.015;
  EXPECT_NEAR(MinFootSeparation(narrow), 0.01, 1e-15);
  EXPECT_EQ(DeriveBiped(narrow).parameters.min_foot_separation, MinFootSeparation(narrow));
}

TEST(GeneralDerivation, RefusesALeftLegOnTheRight) {
  model::RobotModel robot = model::LoadRobot(Source("robots/unitree_g1_12dof.urdf"));
  std::swap(robot.legs[0], robot.legs[1]);
  try {
    DeriveBiped(robot);
    ADD_FAILURE() << "derived a robot whose left leg is on the right";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the left leg is not on the left"), std::string::npos) << e.what();
  }
}

// (9x) about R's x axis with the contacts at y_Fk + dy_k and z_Fk - h6_k.
double MomentResidual(const BipedDerivation& d, int s1, const std::array<double, 2>& h6,
                      const symbolic::Environment<double>& env) {
  const SupportQuantities& sq = d.support[s1];
  const auto e = [&](const Expr& x) { return symbolic::Evaluate(x, env); };
  double r = e(d.geometry.total_mass) * e(d.geometry.gZ) * e(d.r_cg.y);
  const std::array<int, 2> legs = {s1, 1 - s1};
  for (int k = 0; k < 2; ++k) {
    const Vec3<Expr>& F = d.points[legs[k]].F();
    r += e(sq.double_support.RZ[k]) * e(F.y) + e(sq.double_support.y_moment[k]) -
         (e(F.z) - h6[legs[k]]) * e(sq.double_support.RY[k]);
  }
  return r;
}

TEST(GeneralDerivation, EachFootsContactLiesOnItsOwnSole) {
  model::RobotModel robot = model::LoadRobot(Source("robots/igus_op.urdf"));
  robot.legs[1].foot.sole_center.z() -= 0.01;  // the right sole 1 cm lower below F
  const std::array<double, 2> h6 = {-robot.legs[0].foot.sole_center.z(), -robot.legs[1].foot.sole_center.z()};
  const BipedDerivation d = DeriveBiped(robot);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  double worst = 0.0, with_one_h6 = 0.0;
  for (int n = 0; n < 20; ++n) {
    symbolic::Environment<double> env;
    for (int i = 0; i < kQ; ++i) {
      env[d.symbols.q[i]] = u(rng);
      env[d.symbols.qd[i]] = u(rng);
      env[d.symbols.qdd[i]] = u(rng);
    }
    env[d.symbols.params[model::kGZ]] = model::kGravityZ;
    for (int s1 = 0; s1 < 2; ++s1) {
      worst = std::max(worst, std::abs(MomentResidual(d, s1, h6, env)));
      // The standing foot's h6 for both: what the stage alone would assume.
      with_one_h6 = std::max(with_one_h6, std::abs(MomentResidual(d, s1, {h6[s1], h6[s1]}, env)));
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(with_one_h6, 1e-4);  // the difference matters: the check can fail
}

}  // namespace
}  // namespace bipedgen::biped
