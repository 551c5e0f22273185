#include <bipedgen/simulate/foot_admittance.h>

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

namespace bipedgen::simulate {

void FootAdmittance::Adjust(const Engine& e, const FootLoads& loads, double dt, double* q_ref) {
  const mjModel* m = e.model();
  const mjData* d = e.data();
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
  for (int j = 0; j < 2; ++j) {
    const Engine::Foot& foot = e.foot(static_cast<model::Side>(j));
    // Only a spring the plan has off its stop is compared: at the stop the
    // load is the leg's, not the spring's.
    const double extension = loads.planned_extension[j];
    const double excess = extension > 0.0 ? std::max(extension - d->qpos[foot.spring_qpos], 0.0) : 0.0;
    // The load is compared only while the plan shares it between the feet: a
    // lone standing foot carries what the motion asks, and raising it for a
    // load error would only bounce it on the floor.
    const bool shared = loads.planned_load[0] > 0.0 && loads.planned_load[1] > 0.0;
    const double target = gains_.spring_gain * excess +
                          (shared ? gains_.compliance * (loads.measured_load[j] - loads.planned_load[j]) : 0.0);
    raise_[j] += std::min(1.0, dt / gains_.lag) * (target - raise_[j]);
    if (raise_[j] == 0.0) continue;
    mj_jacSite(m, d, jacp.data(), jacr.data(), foot.f_site);
    Eigen::Matrix<double, 6, 6> J;
    for (int k = 0; k < 6; ++k) {
      const int dof = e.dof(j * 6 + k);
      for (int r = 0; r < 3; ++r) J(r, k) = jacp[r * m->nv + dof], J(3 + r, k) = jacr[r * m->nv + dof];
    }
    Eigen::Matrix<double, 6, 1> lift = Eigen::Matrix<double, 6, 1>::Zero();
    lift(2) = raise_[j];
    const Eigen::Matrix<double, 6, 1> dq = J.colPivHouseholderQr().solve(lift);
    for (int k = 0; k < 6; ++k) q_ref[j * 6 + k] += dq(k);
  }
}

}  // namespace bipedgen::simulate
