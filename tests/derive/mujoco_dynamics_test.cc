// The dynamics against MuJoCo's inverse dynamics of the same URDF, at random
// states, for the paper's robot and the two real ones, interpreted:
// - the joint-torque kernels, with random reactions on the feet, must equal
//   MuJoCo's qfrc_inverse less the reactions' generalised forces;
// - the ZMP (eq. 5) must be where the ground's total wrench, MuJoCo's
//   interaction force on the root (cfrc_int), has no horizontal moment.
// With --inertia point MuJoCo's bodies are made point masses as the model is;
// with rigid they keep the URDF's tensors (but the ones the model finds
// implausible, which it takes as point masses), each turned into principal
// moments and axes here (Eigen) from urdfdom's reading of the file: MuJoCo's
// own compile of a full tensor rounds it to a millionth. Both agree to 1e-12.
// R's acceleration (the standing foot still in O) is carried by MuJoCo's
// gravity, since its root is fixed.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/model/rigid_inertia.h>
#include <bipedgen/model/robot_loader.h>
#include <urdf_parser/urdf_parser.h>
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

// The segment links the model keeps as point masses: all with kPoint, those
// with an implausible tensor with kRigid.
std::vector<std::string> PointMassLinks(const RobotModel& robot, model::InertiaModel inertia) {
  const model::SegmentInertias rigid = model::RigidInertias(robot);
  std::vector<std::string> out;
  for (int side = 0; side < 2; ++side)
    for (int r = 0; r < 6; ++r)
      if (inertia == model::InertiaModel::kPoint || rigid.tensor[side][r].isZero(0.0))
        out.push_back(robot.legs[side].segments[r].link);
  return out;
}

// MuJoCo's torques and ZMP for one case and one standing foot.
class MujocoDynamics {
 public:
  // Body b's inertia from its URDF link's tensor, to rounding: MuJoCo's frames
  // of a URDF link are the link's, its inertial's position already the URDF's.
  // A link without an inertial has none (MuJoCo's is its lower bound, 1e-12).
  static void SetPrincipalInertia(mjModel* m, int b, const urdf::ModelInterface& urdf) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    const urdf::LinkConstSharedPtr link = name ? urdf.getLink(name) : nullptr;
    if (!link || !link->inertial) {
      mju_zero(m->body_inertia + 3 * b, 3);
      return;
    }
    const urdf::Inertial& in = *link->inertial;
    Eigen::Matrix3d tensor;
    tensor << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (tensor.isZero(0.0)) return;
    double x, y, z, w;
    in.origin.rotation.getQuaternion(x, y, z, w);
    const Eigen::Matrix3d axes = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(axes * tensor * axes.transpose());
    Eigen::Matrix3d v = eig.eigenvectors();
    if (v.determinant() < 0.0) v.col(2) = -v.col(2);
    const Eigen::Quaterniond q(v);
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] = eig.eigenvalues()[k];
    const double quat[4] = {q.w(), q.x(), q.y(), q.z()};
    mju_copy(m->body_iquat + 4 * b, quat, 4);
  }

  MujocoDynamics(const RobotModel& robot, const std::string& urdf, const std::string& name,
                 model::InertiaModel inertia)
      : robot_(robot), m_(test_support::LoadUrdfInMujoco(urdf, name)) {
    if (!m_) return;
    mjModel* m = m_.get();
    // The model's point masses, with the links welded to them (MuJoCo keeps
    // them as bodies of their own), and nothing but the multibody's dynamics.
    const std::vector<std::string> points = PointMassLinks(robot, inertia);
    const urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDFFile(urdf);
    EXPECT_TRUE(parsed) << urdf;
    if (!parsed) return;
    for (int b = 1; b < m->nbody; ++b) {
      int moving = b;  // the body b is welded to
      while (moving > 0 && m->body_jntnum[moving] == 0) moving = m->body_parentid[moving];
      const char* link = mj_id2name(m, mjOBJ_BODY, moving);
      if (inertia == model::InertiaModel::kPoint ||
          (link && std::find(points.begin(), points.end(), link) != points.end()))
        mju_zero(m->body_inertia + 3 * b, 3);
      else
        SetPrincipalInertia(m, b, *parsed);
    }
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

  // The drives' torques, q order, with the case's reactions on the feet.
  std::array<double, 12> Torques(const Case& c, int s1) {
    mjModel* m = m_.get();
    mjData* d = d_.get();
    Inverse(c, s1);
    const Mat3 axes = Axes();
    std::vector<mjtNum> tau(d->qfrc_inverse, d->qfrc_inverse + m->nv), jacp(3 * m->nv);
    const Eigen::Vector3d origin = Origin();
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

  // The point in R at height z_ground (in R) where the ground's total wrench
  // on the robot, the root's force from the world, has no horizontal moment.
  std::array<double, 2> Zmp(const Case& c, int s1, double z_ground) {
    mjModel* m = m_.get();
    mjData* d = d_.get();
    Inverse(c, s1);
    mj_rnePostConstraint(m, d);  // cfrc_int: each body's force from its parent
    const int root = m->body_rootid[body_];
    const Mat3 axes = Axes();
    // [torque, force] about the tree's centre of mass, in the world's axes.
    const mjtNum* w = d->cfrc_int + 6 * root;
    const Eigen::Vector3d n = axes.transpose() * Eigen::Vector3d(w[0], w[1], w[2]);
    const Eigen::Vector3d f = axes.transpose() * Eigen::Vector3d(w[3], w[4], w[5]);
    const Eigen::Vector3d at(d->subtree_com[3 * root], d->subtree_com[3 * root + 1], d->subtree_com[3 * root + 2]);
    const Eigen::Vector3d p = axes.transpose() * (at - Origin());
    const double h = p.z() - z_ground;
    return {p.x() - (n.y() + h * f.x()) / f.z(), p.y() + (n.x() - h * f.y()) / f.z()};
  }

 private:
  Mat3 Axes() const { return Eigen::Map<const Mat3>(d_->xmat + 9 * body_); }
  Eigen::Vector3d Origin() const { return {d_->xpos[3 * body_], d_->xpos[3 * body_ + 1], d_->xpos[3 * body_ + 2]}; }

  // mj_inverse of the case with s1's foot still in O.
  void Inverse(const Case& c, int s1) {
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
    const Eigen::Vector3d g = Axes() * Eigen::Vector3d(0.0, 0.0, kGZ);
    for (int k = 0; k < 3; ++k) m->opt.gravity[k] = g[k] + foot[3 + k];
    mj_inverse(m, d);
  }

  const RobotModel& robot_;
  test_support::MjModelPtr m_;
  test_support::MjDataPtr d_;
  std::array<int, 12> joint_{};
  std::array<int, 2> foot_{};
  int body_ = -1;
};

// The derivation's values by the engine's interpreter.
symbolic::Environment<double> StateEnvironment(const biped::BipedDerivation& d, const Case& c) {
  symbolic::Environment<double> env;
  for (int i = 0; i < 12; ++i) {
    env[d.symbols.q[i]] = c.x[i];
    env[d.symbols.qd[i]] = c.x[12 + i];
    env[d.symbols.qdd[i]] = c.x[24 + i];
  }
  for (int p : d.parameters.kernel_params) env[d.symbols.params[p]] = d.parameters.defaults[p];
  env[d.symbols.params[model::kGZ]] = kGZ;
  return env;
}

std::array<double, 12> InterpretedTorques(const biped::BipedDerivation& d, const Case& c, int s1) {
  symbolic::Environment<double> env = StateEnvironment(d, c);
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

struct Comparison {
  double most = 0.0;  // the largest difference, scaled by max(1, |MuJoCo's|)
  std::string where;
  void Add(double got, double want, const std::string& what) {
    const double e = std::abs(got - want) / std::max(1.0, std::abs(want));
    if (e > most) most = e, where = fmt::format("{}: got {}, MuJoCo {}", what, got, want);
  }
};

// The derivation with `derived` against MuJoCo with `engine` over n random
// states and both supports.
struct Pairing {
  std::string stem;
  model::InertiaModel derived = model::InertiaModel::kPoint, engine = model::InertiaModel::kPoint;
};

// check(ref, d, state, s1, where, out) at each of n random states and both supports.
template <typename Check>
Comparison Compare(const RobotModel& robot, const Pairing& p, int n, Check check) {
  MujocoDynamics ref(robot, kSourceDir + "/robots/" + p.stem + ".urdf", p.stem, p.engine);
  Comparison out;
  EXPECT_TRUE(ref.ok());
  if (!ref.ok()) return {1e300, "no MuJoCo model"};
  const biped::BipedDerivation d = biped::DeriveBiped(robot, p.derived);
  const std::vector<Case> cases = RandomCases(robot, n);
  for (std::size_t c = 0; c < cases.size(); ++c)
    for (int s1 = 0; s1 < 2; ++s1) check(ref, d, cases[c], s1, fmt::format("case {}, s1 = {}", c, s1 ? "R" : "L"), out);
  return out;
}

Comparison CompareTorques(const RobotModel& robot, const Pairing& p, int n) {
  return Compare(robot, p, n,
                 [&](MujocoDynamics& ref, const biped::BipedDerivation& d, const Case& x, int s1,
                     const std::string& where, Comparison& out) {
                   const std::array<double, 12> got = InterpretedTorques(d, x, s1), want = ref.Torques(x, s1);
                   for (int i = 0; i < 12; ++i)
                     out.Add(got[i], want[i],
                             fmt::format("joint {} ({}), {}", i, robot.legs[i / 6].joints[i % 6].name, where));
                 });
}

// The ZMP in R [m], scaled by max(1, |MuJoCo's|); states whose vertical load
// is under a tenth of the weight (the ZMP runs off to infinity) are skipped.
Comparison CompareZmp(const RobotModel& robot, const Pairing& p, int n) {
  int compared = 0;
  const Comparison c = Compare(robot, p, n,
                               [&](MujocoDynamics& ref, const biped::BipedDerivation& d, const Case& x, int s1,
                                   const std::string& where, Comparison& out) {
                                 const biped::SupportQuantities& sq = d.support[s1];
                                 const symbolic::Environment<double> env = StateEnvironment(d, x);
                                 if (symbolic::Evaluate(sq.zdd_cg_minus_gZ, env) < 0.1 * -kGZ) return;
                                 const std::array<double, 2> want = ref.Zmp(x, s1, -symbolic::Evaluate(sq.Oz_R, env));
                                 for (int k = 0; k < 2; ++k)
                                   out.Add(symbolic::Evaluate(sq.zmp5[k], env), want[k],
                                           fmt::format("ZMP {}, {}", k ? "y" : "x", where));
                                 ++compared;
                               });
  EXPECT_GE(compared, n / 2) << "too few states with a vertical load";
  return c;
}

constexpr double kTolerance = 1e-12;  // [N m] and [m], scaled by max(1, |MuJoCo's|)

class Dynamics : public testing::TestWithParam<std::tuple<std::string, model::InertiaModel>> {
 protected:
  Pairing Same() const { return {std::get<0>(GetParam()), std::get<1>(GetParam()), std::get<1>(GetParam())}; }
  const char* Inertia() const { return model::InertiaModelName(std::get<1>(GetParam())); }
};

TEST_P(Dynamics, JointTorquesAgreeWithMujocoInverseDynamics) {
  const RobotModel robot = model::LoadRobot(kSourceDir + "/robots/" + Same().stem + ".urdf");
  const Comparison c = CompareTorques(robot, Same(), 20);
  EXPECT_LT(c.most, kTolerance) << c.where;
  std::printf("%s, --inertia %s: joint torques against MuJoCo's inverse dynamics, 20 states x 2 supports: largest "
              "%.3g (%s)\n",
              Same().stem.c_str(), Inertia(), c.most, c.where.c_str());
}

TEST_P(Dynamics, ZmpAgreesWithMujocosGroundWrench) {
  const RobotModel robot = model::LoadRobot(kSourceDir + "/robots/" + Same().stem + ".urdf");
  const Comparison c = CompareZmp(robot, Same(), 40);
  EXPECT_LT(c.most, kTolerance) << c.where;
  std::printf("%s, --inertia %s: ZMP against MuJoCo's ground wrench, 40 states x 2 supports: largest %.3g (%s)\n",
              Same().stem.c_str(), Inertia(), c.most, c.where.c_str());
}

INSTANTIATE_TEST_SUITE_P(Robots, Dynamics,
                         testing::Combine(testing::Values("trojnacki2011", "igus_op", "unitree_g1_12dof"),
                                          testing::Values(model::InertiaModel::kPoint, model::InertiaModel::kRigid)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + model::InertiaModelName(std::get<1>(info.param));
                         });

// The checks can fail: the G1 with its left knee's axis flipped in the model
// (not in MuJoCo's file) gives other torques.
TEST(DynamicsCheck, AFlippedAxisIsCaught) {
  RobotModel robot = model::LoadRobot(kSourceDir + "/robots/unitree_g1_12dof.urdf");
  model::JointModel& knee = robot.legs[0].joints[static_cast<int>(model::JointRole::kKnee)];
  knee.axis_vector = -knee.axis_vector;
  const Comparison c = CompareTorques(robot, {"unitree_g1_12dof"}, 5);
  EXPECT_GT(c.most, 1e-3) << c.where;
}

// And the rotational inertia is not negligible: the point masses' torques and
// ZMP against MuJoCo's rigid bodies differ.
TEST(DynamicsCheck, PointMassesDifferFromRigidBodies) {
  const RobotModel robot = model::LoadRobot(kSourceDir + "/robots/igus_op.urdf");
  const Pairing mixed{"igus_op", model::InertiaModel::kPoint, model::InertiaModel::kRigid};
  const Comparison torques = CompareTorques(robot, mixed, 5), zmp = CompareZmp(robot, mixed, 20);
  EXPECT_GT(torques.most, 1e-4) << torques.where;
  EXPECT_GT(zmp.most, 1e-4) << zmp.where;
  std::printf("igus_op, point masses against MuJoCo's rigid bodies: torques %.3g (%s), ZMP %.3g m (%s)\n",
              torques.most, torques.where.c_str(), zmp.most, zmp.where.c_str());
}

}  // namespace
}  // namespace bipedgen::derive
