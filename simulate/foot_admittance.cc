#include <bipedgen/simulate/foot_admittance.h>

#include <Eigen/Dense>
#include <algorithm>

namespace bipedgen::simulate {

void FootAdmittance::Adjust(const Engine& e, const FootLoads& loads, double dt, double* q_ref) {
  const mjModel* m = e.model();
  const mjData* d = e.data();
  if (gains_.cop_shift_rate > 0.0) {
    const double leak = std::min(1.0, dt / gains_.cop_shift_leak);
    double ex = 0.0, ey = 0.0;  // the CoP's error, fed back only in double support
    if (loads.double_support && loads.cop_valid) {
      ex = loads.cop.x - loads.zmp.x, ey = loads.cop.y - loads.zmp.y;
      if (gains_.cop_highpass > 0.0) {
        // A lasting error is the plan's or the stance's, not the motion's:
        // only its changes are fed back, so the trunk cannot walk off.
        const double a = std::min(1.0, dt / gains_.cop_highpass);
        mean_error_.x += a * (ex - mean_error_.x), mean_error_.y += a * (ey - mean_error_.y);
        ex -= mean_error_.x, ey -= mean_error_.y;
      }
    }
    const double k = gains_.cop_shift_rate * dt, bound = gains_.max_cop_shift;
    shift_.x = std::clamp(shift_.x + k * ex - leak * shift_.x, -bound, bound);
    shift_.y = std::clamp(shift_.y + k * ey - leak * shift_.y, -bound, bound);
  }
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
    if (raise_[j] == 0.0 && shift_.x == 0.0 && shift_.y == 0.0) continue;
    mj_jacSite(m, d, jacp_.data(), jacr_.data(), foot.f_site);
    Eigen::Matrix<double, 6, 6> J;
    for (int k = 0; k < 6; ++k) {
      const int dof = e.dof(j * 6 + k);
      for (int r = 0; r < 3; ++r) J(r, k) = jacp_[r * m->nv + dof], J(3 + r, k) = jacr_[r * m->nv + dof];
    }
    // The foot's move relative to the trunk: the trunk's shift is the feet's
    // opposite move.
    Eigen::Matrix<double, 6, 1> lift = Eigen::Matrix<double, 6, 1>::Zero();
    lift(0) = -shift_.x;
    lift(1) = -shift_.y;
    lift(2) = raise_[j];
    const Eigen::Matrix<double, 6, 1> dq = J.colPivHouseholderQr().solve(lift);
    for (int k = 0; k < 6; ++k) q_ref[j * 6 + k] += dq(k);
  }
}

}  // namespace bipedgen::simulate
