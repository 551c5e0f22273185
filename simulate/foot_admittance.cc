#include "simulate/foot_admittance.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace bipedgen::simulate {

void FootAdmittance::ControlCop(const Engine& e, const FootLoads& loads, double dt) {
  const bool both_loaded = loads.measured_load[0] > loads.min_load && loads.measured_load[1] > loads.min_load;
  if (!loads.double_support) {
    // On one foot: the offsets return to zero, the filter forgets.
    const double k = std::min(1.0, dt / gains_.release);
    split_ -= k * split_;
    for (auto& t : tilt_) t[0] -= k * t[0], t[1] -= k * t[1];
    error_valid_ = false;
    return;
  }
  if (!loads.cop_valid || !both_loaded) return;  // held: a sole in the air cannot move the CoP
  if (gains_.distribution()) Distribute(e, loads, dt);
  if (!(gains_.split_rate > 0.0 || gains_.tilt_rate > 0.0)) return;
  const runtime::Vec2 err{loads.cop.x - loads.zmp.x, loads.cop.y - loads.zmp.y};
  if (!error_valid_) {
    error_ = err, error_valid_ = true;
  } else {
    const double a = std::min(1.0, dt / gains_.cop_filter);
    error_.x += a * (err.x - error_.x), error_.y += a * (err.y - error_.y);
  }
  // The soles' line, L to R.
  const mjtNum* pl = e.data()->site_xpos + 3 * e.foot(model::Side::kLeft).s_site;
  const mjtNum* pr = e.data()->site_xpos + 3 * e.foot(model::Side::kRight).s_site;
  double ux = pr[0] - pl[0], uy = pr[1] - pl[1];
  const double len = std::hypot(ux, uy);
  if (!(len > 1e-3)) return;
  ux /= len, uy /= len;
  const double along = error_.x * ux + error_.y * uy;    // > 0: the CoP too far toward R
  const double across = -error_.x * uy + error_.y * ux;  // along (-uy, ux)
  // More load on L: R raised, L lowered.
  split_ = std::clamp(split_ + gains_.split_rate * along * dt, -gains_.max_split, gains_.max_split);
  // Each sole presses its CoP by -across along (-uy, ux): turning a sole
  // about +y moves its CoP to +x, about -x to +y.
  const double dx = across * uy, dy = -across * ux;  // the wanted shift of the CoP
  const double total = loads.measured_load[0] + loads.measured_load[1];
  for (int j = 0; j < 2; ++j) {
    const double w = loads.measured_load[j] / total;
    tilt_[j][0] = std::clamp(tilt_[j][0] - gains_.tilt_rate * w * dy * dt, -gains_.max_tilt, gains_.max_tilt);
    tilt_[j][1] = std::clamp(tilt_[j][1] + gains_.tilt_rate * w * dx * dt, -gains_.max_tilt, gains_.max_tilt);
  }
}

// Both soles loaded: the plan's ZMP shared between them (each sole's wanted
// CoP the point of its inset rectangle nearest the ZMP, the load split so that
// the two make the point of the line between them nearest the ZMP), each
// foot's height and tilt following its load and moment errors.
void FootAdmittance::Distribute(const Engine& e, const FootLoads& loads, double dt) {
  const mjData* d = e.data();
  std::array<runtime::Vec2, 2> want, centre;
  for (int j = 0; j < 2; ++j) {
    const Engine::Foot& foot = e.foot(static_cast<model::Side>(j));
    const mjtNum* c = d->site_xpos + 3 * foot.s_site;
    const mjtNum* R = d->xmat + 9 * foot.sole_body;  // the sole's axes in O, by rows
    centre[j] = {c[0], c[1]};
    const double px = loads.zmp.x - c[0], py = loads.zmp.y - c[1];
    const double lx = std::clamp(R[0] * px + R[3] * py, -gains_.cop_inset * half_.x, gains_.cop_inset * half_.x);
    const double ly = std::clamp(R[1] * px + R[4] * py, -gains_.cop_inset * half_.y, gains_.cop_inset * half_.y);
    want[j] = {c[0] + R[0] * lx + R[1] * ly, c[1] + R[3] * lx + R[4] * ly};
  }
  const double ux = want[1].x - want[0].x, uy = want[1].y - want[0].y, uu = ux * ux + uy * uy;
  const double share_r =
      uu > 1e-8 ? std::clamp(((loads.zmp.x - want[0].x) * ux + (loads.zmp.y - want[0].y) * uy) / uu, 0.0, 1.0) : 0.5;
  const double total = loads.measured_load[0] + loads.measured_load[1];
  // The feet's load difference (R - L) against the wanted one: the
  // overloaded foot raised, the other lowered.
  const double diff_error = (loads.measured_load[1] - loads.measured_load[0]) - (2.0 * share_r - 1.0) * total;
  const double leak = std::min(1.0, dt / gains_.leak);
  split_ = std::clamp(split_ + gains_.force_rate * diff_error * dt - leak * split_, -gains_.max_split, gains_.max_split);
  // Each sole's moment about its wanted CoP: turned so that its CoP moves
  // back (about +y moves it to +x, about -x to +y).
  for (int j = 0; j < 2; ++j) {
    const double fz = loads.measured_load[j];
    const double ex = loads.measured_cop[j].x - want[j].x, ey = loads.measured_cop[j].y - want[j].y;
    tilt_[j][0] = std::clamp(tilt_[j][0] + gains_.torque_rate * fz * ey * dt - leak * tilt_[j][0], -gains_.max_tilt,
                             gains_.max_tilt);
    tilt_[j][1] = std::clamp(tilt_[j][1] - gains_.torque_rate * fz * ex * dt - leak * tilt_[j][1], -gains_.max_tilt,
                             gains_.max_tilt);
  }
}

void FootAdmittance::Adjust(const Engine& e, const FootLoads& loads, double dt, double* q_ref) {
  const mjModel* m = e.model();
  const mjData* d = e.data();
  if (gains_.cop_control()) ControlCop(e, loads, dt);
  // The trunk's roll and pitch (the plan's trunk is upright), as a rotation
  // vector in O, and the feet's turn that brings it back.
  std::array<double, 3> turn{};
  if (gains_.attitude()) {
    const mjtNum* q = d->qpos + e.base_qpos() + 3;
    const double sign = q[0] < 0.0 ? -1.0 : 1.0;
    for (int k = 0; k < 2; ++k) {
      const double tilt = 2.0 * sign * q[1 + k];
      attitude_integral_[k] += tilt * dt;
      turn[k] = gains_.attitude_gain * tilt + gains_.attitude_rate * attitude_integral_[k];
    }
  }
  const mjtNum* trunk = d->xpos + 3 * e.trunk_body();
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
    const double lift_z = raise_[j] + (j == 0 ? -0.5 : 0.5) * split_;
    if (lift_z == 0.0 && tilt_[j][0] == 0.0 && tilt_[j][1] == 0.0 && !gains_.attitude()) continue;
    mj_jacSite(m, d, jacp_.data(), jacr_.data(), foot.f_site);
    Eigen::Matrix<double, 6, 6> J;
    for (int k = 0; k < 6; ++k) {
      const int dof = e.dof(j * 6 + k);
      for (int r = 0; r < 3; ++r) J(r, k) = jacp_[r * m->nv + dof], J(3 + r, k) = jacr_[r * m->nv + dof];
    }
    Eigen::Matrix<double, 6, 1> lift = Eigen::Matrix<double, 6, 1>::Zero();
    lift(2) = lift_z;
    lift(3) = tilt_[j][0];
    lift(4) = tilt_[j][1];
    if (gains_.attitude()) {
      // The foot turned about the trunk's origin: its F moves by turn x r.
      const mjtNum* f = d->site_xpos + 3 * foot.f_site;
      const double r[3] = {f[0] - trunk[0], f[1] - trunk[1], f[2] - trunk[2]};
      lift(0) += turn[1] * r[2] - turn[2] * r[1];
      lift(1) += turn[2] * r[0] - turn[0] * r[2];
      lift(2) += turn[0] * r[1] - turn[1] * r[0];
      lift(3) += turn[0], lift(4) += turn[1], lift(5) += turn[2];
    }
    const Eigen::Matrix<double, 6, 1> dq = J.colPivHouseholderQr().solve(lift);
    for (int k = 0; k < 6; ++k) q_ref[j * 6 + k] += dq(k);
  }
}

}  // namespace bipedgen::simulate
