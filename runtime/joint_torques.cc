#include <bipedgen/runtime/joint_torques.h>

#include <algorithm>
#include <cmath>
#include <limits>


namespace bipedgen::runtime {

namespace {

// The JointTorques kernel of one support leg on every sample that stands on
// it, kSampleBlock at a time (its batch form, the per-sample kernel's bits),
// folded into m. at: the sample of m's margin, so that ties go to the earliest
// sample and joint whichever leg's block comes first.
void TorquesOfSupport(const GaitPlan& plan, const Workspace& ws, model::Side support, SampleBlock& b, TorqueMargin& m,
                      std::size_t& at) {
  std::size_t i = 0;
  while (const std::size_t count = b.NextOfSupport(ws.samples, support, i, plan.biped.params.data())) {
    for (std::size_t s = 0; s < count; ++s) {
      const SampleResult& r = ws.samples[b.sample[s]];
      for (std::size_t j = 0; j < 2; ++j) {
        const Point3 &f = r.reaction[j], &c = r.contact_point[j];
        const double fj[3] = {f.x, f.y, f.z}, cj[3] = {c.x, c.y, c.z};
        for (std::size_t e = 0; e < 3; ++e) {
          b.reactions[(3 * j + e) * count + s] = fj[e];
          b.contacts[(3 * j + e) * count + s] = cj[e];
        }
      }
    }
    plan.biped.joint_torques_batch[model::SideIndex(support)](
        static_cast<int>(count), b.q.data(), b.qd.data(), b.qdd.data(), b.params.data(), b.reactions.data(),
        b.contacts.data(), b.out.data());
    for (std::size_t s = 0; s < count; ++s)
      for (int j = 0; j < kJointCount; ++j) {
        const double tau = b.Out(static_cast<std::size_t>(j), s, count);
        m.peak[j] = std::max(m.peak[j], std::abs(tau));
        if (plan.joint_effort[j] <= 0.0) continue;
        const double left = plan.joint_effort[j] - std::abs(tau);
        const std::size_t i_s = b.sample[s];
        if (left < m.margin || (left == m.margin && (i_s < at || (i_s == at && j < m.joint))))
          m.margin = left, m.torque = tau, m.joint = j, m.t = ws.samples[i_s].t, at = i_s;
      }
  }
}

}  // namespace

TorqueMargin ComputeTorqueMargin(const GaitPlan& plan, const Workspace& ws) {
  TorqueMargin m;
  m.margin = std::numeric_limits<double>::infinity();
  SampleBlock b(plan.biped);
  std::size_t at = ws.samples.size();
  for (const model::Side support : model::kSides) TorquesOfSupport(plan, ws, support, b, m, at);
  return m;
}

}  // namespace bipedgen::runtime
