// A robot that is not the paper's, end to end: its kernel package derived into
// a temporary folder, a controller built on it with the system compiler (as a
// user would: find_package of the installed package for the G1, add_subdirectory
// for the igus), and the compiled BalanceLeft / BalanceRight's core outputs (the
// first 25) against MuJoCo's own URDF import at random states: F, S, the CG,
// its absolute velocity and acceleration, and the ZMP of eq. (5) and (6)
// computed from MuJoCo's bodies
// (positions, velocities and accelerations from its kinematics, qacc given).
// Then the same comparison on a derivation with one axis sign flipped must fail.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/biped/kernels.h>
#include <bipedgen/derive/generate.h>
#include <bipedgen/derive/package.h>
#include <bipedgen/derive/symbolic/evaluate.h>
#include <bipedgen/model/robot_loader.h>
#include "tests/support/mujoco_urdf.h"

namespace bipedgen::derive {
namespace {

namespace fs = std::filesystem;
using model::RobotModel;
using State = std::array<double, 36>;  // q, qd, qdd, each indexed leg * 6 + role

constexpr double kTol = 1e-12;
constexpr double kGZ = -9.81;
const std::string kSourceDir = BIPEDGEN_SOURCE_DIR;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The core outputs for one support leg (Balance's first 25; the derivation's CoreKernelSpec).
struct Core {
  std::array<Eigen::Vector3d, 2> F, S;
  Eigen::Vector3d CG, vCG, aCG;
  Eigen::Vector2d zmp6, zmp5;
};
using BothSupports = std::array<Core, 2>;

Core FromOutputs(const std::vector<double>& o) {
  const auto v = [&](int i) { return Eigen::Vector3d(o[i], o[i + 1], o[i + 2]); };
  return {{v(0), v(3)}, {v(6), v(9)}, v(12), v(15), v(18), {o[21], o[22]}, {o[23], o[24]}};
}

// Largest difference, each component scaled by max(1, |reference|).
double Difference(const Core& got, const Core& ref, std::string& worst) {
  double most = -1.0;
  const auto take = [&](const char* name, double g, double r) {
    const double d = std::abs(g - r) / std::max(1.0, std::abs(r));
    if (d > most) most = d, worst = fmt::format("{}: got {}, MuJoCo {}", name, g, r);
  };
  for (int j = 0; j < 2; ++j)
    for (int c = 0; c < 3; ++c) {
      take(j ? "F_R" : "F_L", got.F[j][c], ref.F[j][c]);
      take(j ? "S_R" : "S_L", got.S[j][c], ref.S[j][c]);
    }
  for (int c = 0; c < 3; ++c) {
    take("CG", got.CG[c], ref.CG[c]);
    take("vCG", got.vCG[c], ref.vCG[c]);
    take("aCG", got.aCG[c], ref.aCG[c]);
  }
  for (int c = 0; c < 2; ++c) {
    take("ZMP6", got.zmp6[c], ref.zmp6[c]);
    take("ZMP5", got.zmp5[c], ref.zmp5[c]);
  }
  return most;
}

using test_support::MjModelPtr;

// MuJoCo's import of the same file, without gravity and contacts.
MjModelPtr LoadInMujoco(const std::string& urdf_path, const std::string& name) {
  MjModelPtr m = test_support::LoadUrdfInMujoco(urdf_path, name + "_pkg");
  if (m) {
    mju_zero(m->opt.gravity, 3);  // MuJoCo's accelerations then carry no gravity term
    m->opt.disableflags |= mjDSBL_CONTACT;
  }
  return m;
}

Eigen::Vector3d V(const mjtNum* p) { return {p[0], p[1], p[2]}; }

// What BalanceLeft / BalanceRight's core outputs must be, from MuJoCo's kinematics alone.
class MujocoReference {
 public:
  MujocoReference(const RobotModel& robot, const std::string& urdf, const std::string& name)
      : robot_(robot), m_(LoadInMujoco(urdf, name)) {
    if (!m_) return;
    d_.reset(mj_makeData(m_.get()));
    dof_ = test_support::LegJointIds(m_.get(), robot);
    // h6 of each leg: F above S at the zero pose.
    const State zero{};
    const Core at_zero = Compute(zero)[0];
    for (int j = 0; j < 2; ++j) h6_[j] = at_zero.F[j].z() - at_zero.S[j].z();
  }
  bool ok() const { return d_ != nullptr; }

  BothSupports Compute(const State& x) {
    mjModel* m = m_.get();
    mjData* d = d_.get();
    test_support::SetLegState(m, d, dof_, x.data());
    mj_fwdPosition(m, d);
    mj_fwdVelocity(m, d);
    mj_rnePostConstraint(m, d);  // cacc from the given qacc
    const int body = mj_name2id(m, mjOBJ_BODY, robot_.body.link.c_str());
    Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> axes(d->xmat + 9 * body);
    const Eigen::Matrix3d to_r = axes.transpose();
    const Eigen::Vector3d origin = V(d->xpos + 3 * body);
    const auto at = [&](const Eigen::Vector3d& w) -> Eigen::Vector3d { return to_r * (w - origin); };
    // A body's velocity and acceleration (the classical ones) at its centre of mass or its origin.
    const auto motion = [&](int type, int id, bool accel) -> Eigen::Vector3d {
      mjtNum res[6];
      if (accel)
        mj_objectAcceleration(m, d, type, id, res, 0);
      else
        mj_objectVelocity(m, d, type, id, res, 0);
      return to_r * V(res + 3);
    };
    Core c;
    std::array<Eigen::Vector3d, 2> vF, aF;
    for (int j = 0; j < 2; ++j) {
      const model::LegModel& leg = robot_.legs[j];
      const int foot = mj_name2id(m, mjOBJ_BODY, leg.foot.link.c_str());
      c.F[j] = at(V(d->xpos + 3 * foot));
      vF[j] = motion(mjOBJ_XBODY, foot, false);
      aF[j] = motion(mjOBJ_XBODY, foot, true);
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] != foot || m->geom_type[g] != mjGEOM_BOX) continue;
        Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> gaxes(d->geom_xmat + 9 * g);
        c.S[j] = at(V(d->geom_xpos + 3 * g) - gaxes.col(2) * m->geom_size[3 * g + 2]);
      }
    }
    // Every body with mass as a point mass at its centre of mass, relative to R.
    struct Mass {
      double m;
      Eigen::Vector3d p, v, a;
    };
    std::vector<Mass> masses;
    double total = 0.0;
    Eigen::Vector3d mp = Eigen::Vector3d::Zero(), mv = mp, ma = mp;
    for (int b = 1; b < m->nbody; ++b) {
      if (m->body_mass[b] <= 0.0) continue;
      masses.push_back({m->body_mass[b], at(V(d->xipos + 3 * b)), motion(mjOBJ_BODY, b, false),
                        motion(mjOBJ_BODY, b, true)});
      total += masses.back().m;
      mp += masses.back().m * masses.back().p;
      mv += masses.back().m * masses.back().v;
      ma += masses.back().m * masses.back().a;
    }
    c.CG = mp / total;
    BothSupports out;
    for (int s1 = 0; s1 < 2; ++s1) {
      Core& o = out[s1];
      o = c;
      // The standing foot does not move: R moves opposite to it.
      const Eigen::Vector3d vR = -vF[s1], aR = -aF[s1];
      o.vCG = vR + mv / total;
      o.aCG = aR + ma / total;
      const double Oz_R = h6_[s1] - c.F[s1].z();
      o.zmp6 = {c.CG.x() - o.aCG.x() * (Oz_R + c.CG.z()) / (o.aCG.z() - kGZ),
                c.CG.y() - o.aCG.y() * (Oz_R + c.CG.z()) / (o.aCG.z() - kGZ)};
      double nx = 0.0, ny = 0.0, den = 0.0;
      for (const Mass& pm : masses) {
        const Eigen::Vector3d a = aR + pm.a;
        nx += pm.m * ((a.z() - kGZ) * pm.p.x() - a.x() * (Oz_R + pm.p.z()));
        ny += pm.m * ((a.z() - kGZ) * pm.p.y() - a.y() * (Oz_R + pm.p.z()));
        den += pm.m * (a.z() - kGZ);
      }
      o.zmp5 = {nx / den, ny / den};
    }
    return out;
  }

 private:
  const RobotModel& robot_;
  MjModelPtr m_;
  test_support::MjDataPtr d_;
  std::array<int, 12> dof_{};
  std::array<double, 2> h6_{};
};

// Random states within the joint limits, moderate rates: the robot not falling.
std::vector<State> RandomStates(const RobotModel& robot, int n) {
  std::mt19937 rng(17);
  std::vector<State> states;
  for (int s = 0; s < n; ++s) {
    State x{};
    for (int side = 0; side < 2; ++side)
      for (int r = 0; r < 6; ++r) {
        const model::JointModel& j = robot.legs[side].joints[r];
        const int i = side * 6 + r;
        x[i] = std::uniform_real_distribution<double>(std::max(j.lower, -1.5), std::min(j.upper, 1.5))(rng);
        x[12 + i] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
        x[24 + i] = std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
      }
    states.push_back(x);
  }
  return states;
}

int Run(const std::string& command, const fs::path& log) {
  const int rc = std::system((command + " >" + log.string() + " 2>&1").c_str());
  if (rc != 0) ADD_FAILURE() << command << "\n" << ReadText(log);
  return rc;
}

void WritePackage(const RobotModel& robot, const fs::path& dir) {
  fs::create_directories(dir);
  for (const GeneratedFile& f : PackageFiles(robot, GenerateKernels(robot)))
    std::ofstream(dir / f.path, std::ios::binary) << f.content;
}

// Without optimisation (no build type): the outputs are the same IEEE arithmetic
// at any level, and -O0 compiles the kernels in about a third of Release's -O3
// time (the G1's largest file: 44 s against 121 s).
constexpr const char* kBuildType = " -DCMAKE_BUILD_TYPE=";

// Builds the consumer on the package and runs it on the states.
std::vector<BothSupports> CompiledKernels(const RobotModel& robot, const fs::path& work, bool installed,
                                          const std::vector<State>& states) {
  const std::string cmake = BIPEDGEN_CMAKE;
  const std::string pkg = PackageName(robot);
  const std::string target = pkg.substr(0, pkg.size() - std::string("_kernels").size()) + "::kernels";
  const fs::path package = work / "package";
  WritePackage(robot, package);
  std::string where = "-DBIPEDGEN_PACKAGE_DIR=" + package.string();
  if (installed) {
    if (Run(cmake + " -S " + package.string() + " -B " + (work / "package_build").string() +
                kBuildType,
            work / "configure_package.log") ||
        Run(cmake + " --build " + (work / "package_build").string() + " -j2", work / "build_package.log") ||
        Run(cmake + " --install " + (work / "package_build").string() + " --prefix " + (work / "prefix").string(),
            work / "install_package.log"))
      return {};
    where = "-DBIPEDGEN_PACKAGE=" + pkg + " -DCMAKE_PREFIX_PATH=" + (work / "prefix").string();
  }
  const fs::path build = work / "consumer_build";
  if (Run(cmake + " -S " + kSourceDir + "/tests/derive/package_consumer -B " + build.string() + " " + where +
              " -DBIPEDGEN_TARGET=" + target + kBuildType,
          work / "configure.log") ||
      Run(cmake + " --build " + build.string() + " -j2", work / "build.log"))
    return {};
  std::ofstream in(work / "states.txt");
  in.precision(17);
  for (const State& x : states) {
    for (double v : x) in << v << ' ';
    in << '\n';
  }
  in.close();
  if (Run((build / "eval_core").string() + " <" + (work / "states.txt").string(), work / "outputs.txt"))
    return {};
  std::vector<BothSupports> out;
  std::istringstream text(ReadText(work / "outputs.txt"));
  for (std::size_t s = 0; s < states.size(); ++s) {
    BothSupports both;
    for (Core& c : both) {
      std::vector<double> o(25);
      for (double& v : o) text >> v;
      c = FromOutputs(o);
    }
    out.push_back(both);
  }
  EXPECT_TRUE(static_cast<bool>(text));
  return out;
}

// The derivation's Core outputs by the engine's interpreter, no compiler.
BothSupports Interpreted(const biped::BipedDerivation& d, const State& x) {
  symbolic::Environment<double> env;
  for (int i = 0; i < 12; ++i) {
    env[d.symbols.q[i]] = x[i];
    env[d.symbols.qd[i]] = x[12 + i];
    env[d.symbols.qdd[i]] = x[24 + i];
  }
  env[d.symbols.params[model::kGZ]] = kGZ;
  BothSupports out;
  for (int s1 = 0; s1 < 2; ++s1) {
    std::vector<double> o;
    for (const symbolic::KernelOutput& k : biped::CoreKernelSpec(d, static_cast<model::Side>(s1)).outputs)
      o.push_back(symbolic::Evaluate(k.value, env));
    out[s1] = FromOutputs(o);
  }
  return out;
}

double WorstOver(const std::vector<BothSupports>& got, MujocoReference& ref, const std::vector<State>& states,
                 std::string& worst) {
  double most = 0.0;
  for (std::size_t s = 0; s < states.size(); ++s) {
    const BothSupports r = ref.Compute(states[s]);
    for (int s1 = 0; s1 < 2; ++s1) {
      std::string w;
      const double d = Difference(got[s][s1], r[s1], w);
      if (d > most) most = d, worst = w + (s1 ? " (s1 = R)" : " (s1 = L)") + " at state " + std::to_string(s);
    }
  }
  return most;
}

void CheckRobot(const std::string& stem, bool installed) {
  SCOPED_TRACE(stem);
  const std::string urdf = kSourceDir + "/robots/" + stem + ".urdf";
  const RobotModel robot = model::LoadRobot(urdf);
  MujocoReference ref(robot, urdf, stem);
  ASSERT_TRUE(ref.ok());
  const fs::path work = fs::path(testing::TempDir()) / ("bipedgen_pkg_" + stem + "_" + std::to_string(getpid()));
  fs::remove_all(work);
  const std::vector<State> states = RandomStates(robot, 50);
  const std::vector<BothSupports> got = CompiledKernels(robot, work, installed, states);
  ASSERT_EQ(got.size(), states.size());
  std::string worst;
  const double most = WorstOver(got, ref, states, worst);
  EXPECT_LT(most, kTol) << "worst: " << worst;
  std::printf("%s: compiled Balance kernels' core outputs against MuJoCo, 50 states x 2 supports: largest difference %.3g (%s)\n",
              stem.c_str(), most, worst.c_str());
  fs::remove_all(work);
}

TEST(RobotPackage, UnitreeG1InstalledAndFoundAgreesWithMujoco) { CheckRobot("unitree_g1_12dof", true); }
TEST(RobotPackage, IgusOpAsSubdirectoryAgreesWithMujoco) { CheckRobot("igus_op", false); }

// The check can fail: one axis sign flipped in the model (the G1's left knee,
// a -y where the URDF says +y) and the derivation disagrees with MuJoCo;
// the unchanged model, interpreted, agrees.
TEST(RobotPackage, AWrongAxisSignIsCaught) {
  const std::string urdf = kSourceDir + "/robots/unitree_g1_12dof.urdf";
  const RobotModel robot = model::LoadRobot(urdf);
  MujocoReference ref(robot, urdf, "g1_sign");
  ASSERT_TRUE(ref.ok());
  const std::vector<State> states = RandomStates(robot, 10);
  RobotModel flipped = robot;
  model::JointModel& knee = flipped.legs[0].joints[static_cast<int>(model::JointRole::kKnee)];
  knee.axis_vector = -knee.axis_vector;
  for (const auto& [model, expect_agree] :
       {std::pair<const RobotModel*, bool>{&robot, true}, std::pair<const RobotModel*, bool>{&flipped, false}}) {
    const biped::BipedDerivation d = biped::DeriveBiped(*model);
    std::vector<BothSupports> got;
    for (const State& x : states) got.push_back(Interpreted(d, x));
    std::string worst;
    const double most = WorstOver(got, ref, states, worst);
    if (expect_agree)
      EXPECT_LT(most, kTol) << worst;
    else
      EXPECT_GT(most, 1e-3) << worst;
  }
}

// A signed axis as the URDF states it (the G1's left hip yaw turned to 0 0 -1,
// its knee to 0 -1 0, the limits mirrored): the loader, the derivation and
// MuJoCo read the same edited file, and agree.
TEST(RobotPackage, SignedAxesInTheUrdfAgreeWithMujoco) {
  std::string text = ReadText(kSourceDir + "/robots/unitree_g1_12dof.urdf");
  for (const auto& [joint, from, to] :
       {std::tuple{"left_hip_yaw_joint", "<axis xyz=\"0 0 1\"", "<axis xyz=\"0 0 -1\""},
        std::tuple{"left_knee_joint", "<axis xyz=\"0 1 0\"", "<axis xyz=\"0 -1 0\""}}) {
    const std::size_t at = text.find(std::string("<joint name=\"") + joint + "\"");
    ASSERT_NE(at, std::string::npos) << joint;
    const std::size_t axis = text.find(from, at);
    ASSERT_LT(axis, text.find("</joint>", at)) << joint;
    text.replace(axis, std::string(from).size(), to);
    // Mirror the limits too, so the joint reaches the same poses.
    const std::size_t lower = text.find("lower=\"", at) + 7, upper = text.find("upper=\"", at) + 7;
    const double lo = std::stod(text.substr(lower)), hi = std::stod(text.substr(upper));
    const std::string limits = fmt::format("lower=\"{}\" upper=\"{}\"", -hi, -lo);
    text.replace(lower - 7, text.find('"', upper) + 1 - (lower - 7), limits);
  }
  const fs::path dir = fs::path(testing::TempDir()) / ("bipedgen_signed_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "g1_signed.urdf") << text;
  fs::copy_file(kSourceDir + "/robots/unitree_g1_12dof.roles.json", dir / "g1_signed.roles.json",
                fs::copy_options::overwrite_existing);
  const RobotModel robot = model::LoadRobot((dir / "g1_signed.urdf").string());
  EXPECT_LT(robot.legs[0].joints[0].axis_vector.z(), -0.9);  // tilted, and now signed
  MujocoReference ref(robot, (dir / "g1_signed.urdf").string(), "g1_signed");
  ASSERT_TRUE(ref.ok());
  const std::vector<State> states = RandomStates(robot, 10);
  const biped::BipedDerivation d = biped::DeriveBiped(robot);
  std::vector<BothSupports> got;
  for (const State& x : states) got.push_back(Interpreted(d, x));
  std::string worst;
  EXPECT_LT(WorstOver(got, ref, states, worst), kTol) << worst;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace bipedgen::derive
