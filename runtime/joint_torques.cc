#include <bipedgen/runtime/joint_torques.h>

#include <cmath>
#include <limits>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::runtime {

namespace k = kernels;

void SampleJointTorques(const SampleResult& s, const double* params, double* tau) noexcept {
  double reactions[6], contacts[6];
  for (int j = 0; j < 2; ++j) {
    const Point3 &r = s.reaction[j], &c = s.contact_point[j];
    reactions[3 * j] = r.x, reactions[3 * j + 1] = r.y, reactions[3 * j + 2] = r.z;
    contacts[3 * j] = c.x, contacts[3 * j + 1] = c.y, contacts[3 * j + 2] = c.z;
  }
  (s.support == 0 ? k::JointTorquesLeft : k::JointTorquesRight)(s.q.data(), s.qd.data(), s.qdd.data(), params,
                                                               reactions, contacts, tau);
}

TorqueMargin ComputeTorqueMargin(const GaitPlan& plan, const Workspace& ws) noexcept {
  TorqueMargin m;
  m.margin = std::numeric_limits<double>::infinity();
  double tau[kJointCount];
  for (const SampleResult& r : ws.samples) {
    SampleJointTorques(r, plan.params.data(), tau);
    for (int j = 0; j < kJointCount; ++j) {
      m.peak[j] = std::max(m.peak[j], std::abs(tau[j]));
      if (plan.joint_effort[j] <= 0.0) continue;
      const double left = plan.joint_effort[j] - std::abs(tau[j]);
      if (left < m.margin) m.margin = left, m.torque = tau[j], m.joint = j, m.t = r.t;
    }
  }
  return m;
}

}  // namespace bipedgen::runtime
