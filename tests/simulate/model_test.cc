// The MuJoCo model against the robot it is built from: the same kinematics as
// the kernels at every sample of the default walk, the URDF's masses, inertias
// and effort limits, and an exported model that MuJoCo loads with its keyframes.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/simulate/engine.h>
#include <bipedgen/simulate/mjcf.h>
#include <bipedgen/simulate/simulation.h>
#include "tests/simulate/synthetic_plan.h"
#include "tests/support/mujoco_urdf.h"

namespace bipedgen::simulate {
namespace {

using testing::DefaultRobot;
using testing::Source;

const runtime::Workspace& DefaultWalk(runtime::GaitPlan& plan_out) {
  static runtime::GaitPlan plan = runtime::PlanGait(
      DefaultRobot(), runtime::ReadGait(Source("data/gait/subject01_walk1_ik.mot")), {});
  static runtime::Workspace ws = [] {
    runtime::Workspace w(plan);
    runtime::Analyze(plan, {{0.2}, 1.5707963267948966}, runtime::ZmpForm::kPointMasses, w);
    return w;
  }();
  plan_out = plan;
  return ws;
}

double Distance(const mjtNum* p, const runtime::Point3& q) {
  return std::hypot(p[0] - q.x, p[1] - q.y, p[2] - q.z);
}

TEST(MujocoModel, KinematicsEqualTheKernelsAtEverySampleOfTheDefaultWalk) {
  runtime::GaitPlan plan;
  const runtime::Workspace& ws = DefaultWalk(plan);
  const Engine e(DefaultRobot(), BuildMjcf(DefaultRobot(), {}));
  double worst = 0;
  for (const runtime::SampleResult& s : ws.samples) {
    SetPlannedState(e, DefaultRobot(), s, SpringState::kCompressed);
    const mjData* d = e.data();
    for (int j = 0; j < 2; ++j) {
      const Engine::Foot& f = e.foot(static_cast<model::Side>(j));
      worst = std::max(worst, Distance(d->site_xpos + 3 * f.f_site, s.O_F[j]));
      const runtime::Point3 O_S{s.O_R.x + s.S[j].x, s.O_R.y + s.S[j].y, s.O_R.z + s.S[j].z};
      worst = std::max(worst, Distance(d->site_xpos + 3 * f.s_site, O_S));
    }
    worst = std::max(worst, Distance(d->subtree_com + 3 * e.trunk_body(), s.O_cg));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(ws.samples.size(), 100u);
}

// Robots of other layouts: the G1 (hip pitch, roll, yaw along the leg, tilted
// axes) and the igus (legs not mirror images, arms and head lumped into the
// trunk). Their MJCF's F points, sole points and CG equal MuJoCo's own import
// of the URDF at random joint angles (the trunk at the origin, upright).
TEST(MujocoModel, RealRobotsKinematicsAreMujocosOwnUrdfImport) {
  for (const std::string name : {"unitree_g1_12dof", "igus_op"}) {
    const std::string urdf = Source("robots/" + name + ".urdf");
    const model::RobotModel robot = model::LoadRobot(urdf);
    const Engine e(robot, BuildMjcf(robot, {}));
    const test_support::MjModelPtr theirs = test_support::LoadUrdfInMujoco(urdf, name);
    ASSERT_TRUE(theirs);
    const test_support::MjDataPtr d(mj_makeData(theirs.get()));
    const std::array<int, 12> ids = test_support::LegJointIds(theirs.get(), robot);
    const int body = mj_name2id(theirs.get(), mjOBJ_BODY, robot.body.link.c_str());
    ASSERT_GE(body, 0);
    std::mt19937 rng(11);
    double worst = 0.0;
    for (int n = 0; n < 20; ++n) {
      runtime::SampleResult s;
      for (int j = 0; j < runtime::kJointCount; ++j) {
        const model::JointModel& joint = runtime::JointAt(robot, j);
        std::uniform_real_distribution<double> u(std::max(joint.lower, -0.5), std::min(joint.upper, 0.5));
        s.q[j] = u(rng);
        d->qpos[theirs->jnt_qposadr[ids[j]]] = s.q[j];
      }
      mj_forward(theirs.get(), d.get());
      SetPlannedState(e, robot, s, SpringState::kCompressed);
      const mjData* ours = e.data();
      const Eigen::Map<const Eigen::Vector3d> their_body(d->xpos + 3 * body), our_body(ours->xpos + 3 * e.trunk_body());
      for (int side = 0; side < 2; ++side) {
        const model::LegModel& leg = robot.legs[side];
        const int foot = mj_name2id(theirs.get(), mjOBJ_BODY, leg.foot.link.c_str());
        ASSERT_GE(foot, 0) << leg.foot.link;
        const Eigen::Map<const Eigen::Vector3d> their_F(d->xpos + 3 * foot);
        const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * foot);
        const Eigen::Vector3d their_S = their_F + R * leg.foot.sole_center;
        const Engine::Foot& f = e.foot(static_cast<model::Side>(side));
        const Eigen::Map<const Eigen::Vector3d> our_F(ours->site_xpos + 3 * f.f_site), our_S(ours->site_xpos + 3 * f.s_site);
        worst = std::max(worst, ((our_F - our_body) - (their_F - their_body)).norm());
        worst = std::max(worst, ((our_S - our_body) - (their_S - their_body)).norm());
      }
      const Eigen::Map<const Eigen::Vector3d> their_cg(d->subtree_com), our_cg(ours->subtree_com + 3 * e.trunk_body());
      worst = std::max(worst, ((our_cg - our_body) - (their_cg - their_body)).norm());
    }
    EXPECT_LT(worst, 1e-12) << name;
  }
}

TEST(MujocoModel, TheStandingFootIsStillInThePlannedState) {
  runtime::GaitPlan plan;
  const runtime::Workspace& ws = DefaultWalk(plan);
  const Engine e(DefaultRobot(), BuildMjcf(DefaultRobot(), {}));
  for (std::size_t i = 0; i < ws.samples.size(); i += 10) {
    const runtime::SampleResult& s = ws.samples[i];
    SetPlannedState(e, DefaultRobot(), s, SpringState::kCompressed);
    mjtNum v[6];
    mj_objectVelocity(e.model(), e.data(), mjOBJ_SITE, e.foot(static_cast<model::Side>(s.support)).f_site, v, 0);
    EXPECT_LT(std::hypot(v[3], v[4], v[5]), 1e-9) << "sample " << i;
  }
}

TEST(MujocoModel, MassesAndEffortLimitsAreTheUrdfs) {
  const model::RobotModel& robot = DefaultRobot();
  const Engine e(robot, BuildMjcf(robot, {}));
  const mjModel* m = e.model();
  double total = 0;
  for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
  EXPECT_NEAR(total, robot.TotalMass(), 1e-12);
  for (int j = 0; j < runtime::kJointCount; ++j) {
    const double effort = robot.legs[j / 6].joints[j % 6].effort_limit;
    ASSERT_GT(effort, 0.0);
    EXPECT_EQ(m->actuator_forcelimited[e.actuator(j)], 1);
    EXPECT_EQ(m->actuator_forcerange[2 * e.actuator(j) + 1], effort);
    EXPECT_EQ(m->actuator_forcerange[2 * e.actuator(j)], -effort);
  }
}

TEST(MujocoModel, KeepsTheUrdfsInertiaWhereItHasOne) {
  std::ifstream is(Source("robots/trojnacki2011.urdf"));
  std::string urdf((std::istreambuf_iterator<char>(is)), {});
  const std::string zero = R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)";
  const std::size_t at = urdf.find(zero);  // the body's
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, zero.size(), R"(<inertia ixx="0.004" ixy="0.0005" ixz="0" iyy="0.003" iyz="0.0002" izz="0.002"/>)");
  std::ifstream rs(Source("robots/trojnacki2011.roles.json"));
  const std::string roles((std::istreambuf_iterator<char>(rs)), {});
  const model::RobotModel robot = model::ParseRobot(urdf, roles, "inertia.urdf", "inertia.roles.json");
  const Engine e(robot, BuildMjcf(robot, {}));
  Eigen::Matrix3d I;
  I << 0.004, 0.0005, 0, 0.0005, 0.003, 0.0002, 0, 0.0002, 0.002;
  Eigen::Vector3d want = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const mjtNum* got = e.model()->body_inertia + 3 * e.trunk_body();
  Eigen::Vector3d have(got[0], got[1], got[2]);
  std::sort(have.data(), have.data() + 3);
  EXPECT_LT((have - want).cwiseAbs().maxCoeff(), 1e-12) << have.transpose() << " vs " << want.transpose();
  // A point mass gets the documented sphere.
  const int shin = mj_name2id(e.model(), mjOBJ_BODY, "L_shin");
  EXPECT_DOUBLE_EQ(e.model()->body_inertia[3 * shin], 0.4 * 0.103 * kPointMassRadius * kPointMassRadius);
}

// The G1's ankle pitch links carry 0.01 kg m^2 about every axis on 0.074 kg, a
// tensor no link with its joints 3 cm from its centre of mass has
// (model::RigidInertias): MuJoCo gets the point mass's sphere there, and the
// URDF's tensor on the knee beside it.
TEST(MujocoModel, TakesAnImplausibleTensorAsAPointMass) {
  const model::RobotModel robot = model::LoadRobot(Source("robots/unitree_g1_12dof.urdf"));
  const Engine e(robot, BuildMjcf(robot, {}));
  const model::PointMass& ankle = robot.legs[0].segments[static_cast<int>(model::JointRole::kAnklePitch)];
  const int ankle_body = mj_name2id(e.model(), mjOBJ_BODY, ankle.link.c_str());
  ASSERT_GE(ankle_body, 0);
  for (int k = 0; k < 3; ++k)
    EXPECT_DOUBLE_EQ(e.model()->body_inertia[3 * ankle_body + k], 0.4 * ankle.mass * kPointMassRadius * kPointMassRadius);
  const model::PointMass& knee = robot.legs[0].segments[static_cast<int>(model::JointRole::kKnee)];
  const int knee_body = mj_name2id(e.model(), mjOBJ_BODY, knee.link.c_str());
  ASSERT_GE(knee_body, 0);
  Eigen::Vector3d want = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(knee.inertia).eigenvalues();
  Eigen::Vector3d have(e.model()->body_inertia + 3 * knee_body);
  std::sort(have.data(), have.data() + 3);
  EXPECT_LT((have - want).cwiseAbs().maxCoeff(), 1e-6 * want.maxCoeff()) << have.transpose() << " vs " << want.transpose();
}

TEST(MujocoModel, TheExportLoadsInMujocoWithAKeyframePerSample) {
  runtime::GaitPlan plan;
  const runtime::Workspace& ws = DefaultWalk(plan);
  PlannedMotion motion;
  motion.samples = ws.samples;
  motion.reference = [&](double t, double* q, double* qd) {
    double qdd[runtime::kJointCount];
    plan.joints.Evaluate(t, q, qd, qdd);
    runtime::AddSway(plan, plan.sway.Evaluate(t, {{0.2}, 1.5707963267948966}), q, qd, qdd);
  };
  const std::string xml = ExportMjcf(DefaultRobot(), motion, {});
  EXPECT_EQ(xml, ExportMjcf(DefaultRobot(), motion, {}));  // deterministic
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "bipedgen_export_test.xml";
  std::ofstream(file) << xml;
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.string().c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(file);
  ASSERT_NE(m, nullptr) << error;
  EXPECT_EQ(m->nkey, static_cast<int>(ws.samples.size()));
  const Engine e(DefaultRobot(), BuildMjcf(DefaultRobot(), {}));
  SetPlannedState(e, DefaultRobot(), ws.samples[5], SpringState::kAsPlanned);
  for (int k = 0; k < m->nq; ++k) EXPECT_DOUBLE_EQ(m->key_qpos[5 * m->nq + k], e.data()->qpos[k]);
  EXPECT_DOUBLE_EQ(m->key_time[5], ws.samples[5].t);
  mj_deleteModel(m);
}

TEST(MujocoModel, MujocoErrorsAreEngineErrors) {
  std::string xml = BuildMjcf(DefaultRobot(), {});
  xml.replace(xml.find("<worldbody>"), 11, "<worldbody><bogus/>");
  try {
    const Engine e(DefaultRobot(), xml);
    FAIL() << "no error";
  } catch (const EngineError& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo refused the model"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bipedgen::simulate
