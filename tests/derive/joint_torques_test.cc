// The joint-torque kernels against MuJoCo's inverse dynamics of the same URDF:
// at random states and random reactions on the feet, the derived torques
// (interpreted, for the paper's robot and the two real ones) must equal
// MuJoCo's qfrc_inverse less the reactions' generalised forces, with MuJoCo's
// bodies made point masses as the model is, and R's acceleration (the standing
// foot still in O) carried by MuJoCo's gravity, since its root is fixed.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/model/robot_loader.h>
#include "tests/support/mujoco_urdf.h"

namespace bipedgen::derive {
namespace {

using model::RobotModel;
using Mat3 = Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>;

constexpr double kGZ = -9.81;
const std::string kSourceDir = BIPEDGEN_SOURCE_DIR;

struct Case {
  std::array<double, 36> x{};             // q, qd, qdd by leg * 6 + role
  std::array<double, 6> reaction{}, contact{};  // on L, R; contacts in R
};

std::vector<Case> RandomCases(const RobotModel& robot, int n) {
  std::mt19937 rng(23);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<Case> cases;
  for (int s = 0; s < n; ++s) {
    Case c;
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < 6; ++r) {
        const model::JointModel& j = robot.legs[side].joints[r];
        const int i = side * 6 + r;
        c.x[i] = uniform(std::max(j.lower, -1.5), std::min(j.upper, 1.5));
        c.x[12 + i] = uniform(-1.5, 1.5);
        c.x[24 + i] = uniform(-3.0, 3.0);
      }
    for (int k = 0; k < 6; ++k) {
      c.reaction[k] = uniform(-20.0, 20.0);
      c.contact[k] = uniform(-0.5, 0.5);
    }
    cases.push_back(c);
  }
  return cases;
}

// MuJoCo's torques for one case and one standing foot, q order.
class MujocoTorques {
 public:
  MujocoTorques(const RobotModel& robot, const std::string& urdf, const std::string& name)
      : robot_(robot), m_(test_support::LoadUrdfInMujoco(urdf, name)) {
    if (!m_) return;
    mjModel* m = m_.get();
    // Point masses, and nothing but the multibody's own dynamics.
    mju_zero(m->body_inertia, 3 * m->nbody);
    mju_zero(m->dof_armature, m->nv);
    mju_zero(m->dof_damping, m->nv);
    m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_PASSIVE;
    d_.reset(mj_makeData(m));
    joint_ = test_support::LegJointIds(m, robot);
    body_ = mj_name2id(m, mjOBJ_BODY, robot.body.link.c_str());
    for (int side = 0; side < 2; ++side) foot_[side] = mj_name2id(m, mjOBJ_BODY, robot.legs[side].foot.link.c_str());
    EXPECT_GE(body_, 0);
  }
  bool ok() const { return d_ != nullptr; }

  std::array<double, 12> Compute(const Case& c, int s1) {
    mjModel* m = m_.get();
    mjData* d = d_.get();
    test_support::SetLegState(m, d, joint_, c.x.data());
    // The standing foot's acceleration relative to the fixed root, without gravity.
    mju_zero(m->opt.gravity, 3);
    mj_fwdPosition(m, d);
    mj_fwdVelocity(m, d);
    mj_rnePostConstraint(m, d);
    mjtNum foot[6];
    mj_objectAcceleration(m, d, mjOBJ_XBODY, foot_[s1], foot, 0);
    // R moves opposite to it and does not rotate: in R's non-rotating frame the
    // world accelerates by -a_R, which MuJoCo takes as gravity g - a_R.
    const Mat3 axes = Eigen::Map<const Mat3>(d->xmat + 9 * body_);
    const Eigen::Vector3d g = axes * Eigen::Vector3d(0.0, 0.0, kGZ);
    for (int k = 0; k < 3; ++k) m->opt.gravity[k] = g[k] + foot[3 + k];
    mj_inverse(m, d);
    std::vector<mjtNum> tau(d->qfrc_inverse, d->qfrc_inverse + m->nv), jacp(3 * m->nv);
    const Eigen::Vector3d origin(d->xpos[3 * body_], d->xpos[3 * body_ + 1], d->xpos[3 * body_ + 2]);
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d point = origin + axes * Eigen::Vector3d(c.contact[3 * side], c.contact[3 * side + 1],
                                                                    c.contact[3 * side + 2]);
      const Eigen::Vector3d force = axes * Eigen::Vector3d(c.reaction[3 * side], c.reaction[3 * side + 1],
                                                           c.reaction[3 * side + 2]);
      mj_jac(m, d, jacp.data(), nullptr, point.data(), foot_[side]);
      for (int v = 0; v < m->nv; ++v)
        for (int k = 0; k < 3; ++k) tau[v] -= jacp[k * m->nv + v] * force[k];
    }
    std::array<double, 12> out{};
    for (int i = 0; i < 12; ++i) out[i] = tau[m->jnt_dofadr[joint_[i]]];
    return out;
  }

 private:
  const RobotModel& robot_;
  test_support::MjModelPtr m_;
  test_support::MjDataPtr d_;
  std::array<int, 12> joint_{};
  std::array<int, 2> foot_{};
  int body_ = -1;
};

// The derivation's torques by the engine's interpreter.
std::array<double, 12> Interpreted(const biped::BipedDerivation& d, const Case& c, int s1) {
  symbolic::Environment<double> env;
  for (int i = 0; i < 12; ++i) {
    env[d.symbols.q[i]] = c.x[i];
    env[d.symbols.qd[i]] = c.x[12 + i];
    env[d.symbols.qdd[i]] = c.x[24 + i];
  }
  for (int p : d.parameters.kernel_params) env[d.symbols.params[p]] = d.parameters.defaults[p];
  env[d.symbols.params[model::kGZ]] = kGZ;
  const symbolic::KernelSpec spec = biped::JointTorqueKernelSpec(d, static_cast<model::Side>(s1));
  const symbolic::KernelArgument& reactions = spec.arguments[spec.arguments.size() - 2];
  const symbolic::KernelArgument& contacts = spec.arguments.back();
  for (int k = 0; k < 6; ++k) {
    env[reactions.symbols[k]] = c.reaction[k];
    env[contacts.symbols[k]] = c.contact[k];
  }
  std::array<double, 12> out{};
  for (int i = 0; i < 12; ++i) out[i] = symbolic::Evaluate(spec.outputs[i].value, env);
  return out;
}

// Largest difference over the cases and both supports [N m], scaled by
// max(1, |MuJoCo's|).
double Worst(const RobotModel& robot, const std::string& urdf, const std::string& name, int n, std::string& where) {
  MujocoTorques ref(robot, urdf, name);
  EXPECT_TRUE(ref.ok());
  if (!ref.ok()) return 1e300;
  const biped::BipedDerivation d = biped::DeriveBiped(robot);
  double most = 0.0;
  const std::vector<Case> cases = RandomCases(robot, n);
  for (std::size_t s = 0; s < cases.size(); ++s)
    for (int s1 = 0; s1 < 2; ++s1) {
      const std::array<double, 12> got = Interpreted(d, cases[s], s1), want = ref.Compute(cases[s], s1);
      for (int i = 0; i < 12; ++i) {
        const double e = std::abs(got[i] - want[i]) / std::max(1.0, std::abs(want[i]));
        if (e > most)
          most = e, where = fmt::format("joint {} ({}), case {}, s1 = {}: got {}, MuJoCo {}", i,
                                        robot.legs[i / 6].joints[i % 6].name, s, s1 ? "R" : "L", got[i], want[i]);
      }
    }
  return most;
}

class JointTorques : public testing::TestWithParam<std::string> {};

TEST_P(JointTorques, AgreeWithMujocoInverseDynamics) {
  const std::string urdf = kSourceDir + "/robots/" + GetParam() + ".urdf";
  const RobotModel robot = model::LoadRobot(urdf);
  std::string where;
  const double most = Worst(robot, urdf, GetParam(), 20, where);
  EXPECT_LT(most, 1e-12) << where;
  std::printf("%s: joint torques against MuJoCo's inverse dynamics, 20 states x 2 supports: largest %.3g (%s)\n",
              GetParam().c_str(), most, where.c_str());
}

INSTANTIATE_TEST_SUITE_P(Robots, JointTorques, testing::Values("trojnacki2011", "igus_op", "unitree_g1_12dof"));

// The check can fail: the G1 with its left knee's axis flipped in the model
// (not in MuJoCo's file) gives other torques.
TEST(JointTorquesCheck, AFlippedAxisIsCaught) {
  const std::string urdf = kSourceDir + "/robots/unitree_g1_12dof.urdf";
  RobotModel robot = model::LoadRobot(urdf);
  model::JointModel& knee = robot.legs[0].joints[static_cast<int>(model::JointRole::kKnee)];
  knee.axis_vector = -knee.axis_vector;
  std::string where;
  EXPECT_GT(Worst(robot, urdf, "g1_flipped", 5, where), 1e-3) << where;
}

}  // namespace
}  // namespace bipedgen::derive
