// Plans made from a joint motion given in closed form, for the simulation's
// tests: the kernels' quantities at each sample with one foot fixed in O
// (section 4.5), as Analyze computes them for a recorded gait.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/simulate/simulation.h>

namespace bipedgen::simulate::testing {

using Joints = std::array<double, runtime::kJointCount>;
// q and qd at time t.
using Motion = std::function<void(double t, Joints& q, Joints& qd)>;

inline std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

inline const model::RobotModel& DefaultRobot() {
  static const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  return robot;
}

struct SyntheticPlan {
  std::vector<runtime::SampleResult> samples;
  Motion motion;
  PlannedMotion Planned() const {
    PlannedMotion p;
    p.samples = samples;
    p.reference = [m = motion](double t, double* q, double* qd) {
      Joints a, b;
      m(t, a, b);
      std::copy(a.begin(), a.end(), q);
      std::copy(b.begin(), b.end(), qd);
    };
    return p;
  }
};

// Samples every dt over [0, duration]; the `support` foot stands still in O
// with its sole on z = 0; double_support: both feet count as in contact.
// The motion is slow or static, so qdd is taken by central differences of qd.
inline SyntheticPlan MakePlan(const model::RobotModel& robot, const Motion& motion, model::Side support,
                              bool double_support, double duration, double dt) {
  SyntheticPlan plan;
  plan.motion = motion;
  const runtime::BipedModel kernels = runtime::ShippedKernels(robot);
  double out[kernels::BalanceOut::kCount];
  runtime::Point3 O_Fs1{};
  const int n = static_cast<int>(duration / dt + 0.5) + 1;
  for (int i = 0; i < n; ++i) {
    runtime::SampleResult r;
    r.t = i * dt;
    Joints q, qd, qa, qb, dummy;
    motion(r.t, q, qd);
    const double h = 1e-5;
    motion(r.t + h, dummy, qa);
    motion(r.t - h, dummy, qb);
    for (int j = 0; j < runtime::kJointCount; ++j) r.q[j] = q[j], r.qd[j] = qd[j], r.qdd[j] = (qa[j] - qb[j]) / (2 * h);
    r.support = support;
    r.double_support = double_support;
    r.contact = {r.support_state().Carries(model::Side::kLeft), r.support_state().Carries(model::Side::kRight)};
    runtime::EvaluateBalance(kernels, r.q.data(), r.qd.data(), r.qdd.data(), support, double_support, out, r);
    const runtime::Point3& F = r.F[model::SideIndex(support)];
    if (i == 0) O_Fs1 = {F.x, F.y, kernels.sole_depth[model::SideIndex(support)]};
    r.O_R = {O_Fs1.x - F.x, O_Fs1.y - F.y, O_Fs1.z - F.z};
    for (int j = 0; j < 2; ++j) r.O_F[j] = {r.O_R.x + r.F[j].x, r.O_R.y + r.F[j].y, r.O_R.z + r.F[j].z};
    r.O_cg = {r.O_R.x + r.cg.x, r.O_R.y + r.cg.y, r.O_R.z + r.cg.z};
    r.O_zmp5 = {r.O_R.x + r.zmp5.x, r.O_R.y + r.zmp5.y, r.O_R.z - r.Oz_R};
    r.O_zmp6 = {r.O_R.x + r.zmp6.x, r.O_R.y + r.zmp6.y, r.O_R.z - r.Oz_R};
    plan.samples.push_back(r);
  }
  return plan;
}

}  // namespace bipedgen::simulate::testing
