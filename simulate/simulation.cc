#include <bipedgen/simulate/simulation.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <bipedgen/model/input_error.h>
#include <bipedgen/simulate/engine.h>
#include <bipedgen/simulate/verdict.h>

namespace bipedgen::simulate {
namespace {

using model::Side;
using runtime::JointAt;
using runtime::kJointCount;
using runtime::Point3;
using runtime::Vec2;

constexpr int kSides[2] = {0, 1};

// A sole carries load above this share of the robot's weight.
constexpr double kLoadedShare = 0.01;

void CheckOptions(const SimulationOptions& o, const PlannedMotion& plan) {
  const double dt = o.engine.timestep;
  if (!(dt > 0.0) || !(dt <= o.max_timestep))
    throw InputError({.what = "invalid simulation time step",
                      .where = "--timestep",
                      .expected = fmt::format("0 < step <= {} s", o.max_timestep),
                      .got = fmt::format("{}", dt),
                      .hint = "1e-4 s is the default; contact needs steps well below the contact time constant"});
  if (!(o.engine.friction > 0.0) || !std::isfinite(o.engine.friction))
    throw InputError({.what = "invalid friction coefficient",
                      .where = "--friction",
                      .expected = "a finite coefficient > 0",
                      .got = fmt::format("{}", o.engine.friction),
                      .hint = "1 is rubber on a hard floor"});
  if (!(o.engine.contact_time_constant >= 2.0 * dt))
    throw InputError({.what = "contact time constant below two time steps",
                      .where = "--contact-time-constant",
                      .expected = fmt::format(">= {} s (2 x the time step)", 2.0 * dt),
                      .got = fmt::format("{}", o.engine.contact_time_constant),
                      .hint = "MuJoCo's soft contact is unstable below that; take a smaller --timestep"});
  if (plan.samples.size() < 2)
    throw InputError({.what = "too short a plan to simulate",
                      .where = "the planned motion",
                      .expected = "at least 2 samples",
                      .got = fmt::format("{}", plan.samples.size()),
                      .hint = "simulate a run of bipedgen analyze or optimize"});
  for (std::size_t i = 1; i < plan.samples.size(); ++i)
    if (!(plan.samples[i].t > plan.samples[i - 1].t))
      throw InputError({.what = "plan sample times not increasing",
                        .where = fmt::format("the planned motion, sample {}", i),
                        .expected = "strictly increasing times",
                        .got = fmt::format("t = {} after {}", plan.samples[i].t, plan.samples[i - 1].t),
                        .hint = ""});
}

// Angle of a body's z axis from vertical, and its roll and pitch.
double Tilt(const mjtNum* xmat) { return std::acos(std::clamp(xmat[8], -1.0, 1.0)); }
double TiltX(const mjtNum* xmat) { return std::atan2(xmat[7], xmat[8]); }
double TiltY(const mjtNum* xmat) { return std::atan2(-xmat[6], std::hypot(xmat[7], xmat[8])); }

// Eq. (21)'s spring of leg j as the plan has it: extended by its F point's
// height above the standing foot's, up to the travel (SpringState::kAsPlanned).
double PlannedExtension(const model::RobotModel& robot, const runtime::SampleResult& s, int j) {
  return std::clamp(s.F[j].z - s.F[model::SideIndex(s.support)].z, 0.0, robot.spring.h_max - robot.spring.h_min);
}

// The servos' inputs for the references q, qd.
void SetServos(const Engine& e, const model::RobotModel& robot, const double* q, const double* qd) {
  mjData* d = e.data();
  for (int j = 0; j < kJointCount; ++j) d->ctrl[e.actuator(j)] = ServoControl(JointAt(robot, j).servo, q[j], qd[j]);
}

// The servos' inputs for the plan's reference at t, which is left in q, qd.
void SetControls(const Engine& e, const model::RobotModel& robot, const PlannedMotion& plan, double t, double* q,
                 double* qd) {
  plan.reference(t, q, qd);
  SetServos(e, robot, q, qd);
}

// The contact forces on both soles at the engine's current contacts.
struct ContactSum {
  std::array<Point3, 2> force{};
  double fz = 0, fz_x = 0, fz_y = 0;  // sum of vertical force, and its moments for the CoP
  std::array<double, 2> side_fz_x{}, side_fz_y{};  // the same moments per sole (force[j].z is its sum)
  void Add(const ContactSum& o) {
    for (int j : kSides) {
      force[j].x += o.force[j].x, force[j].y += o.force[j].y, force[j].z += o.force[j].z;
      side_fz_x[j] += o.side_fz_x[j], side_fz_y[j] += o.side_fz_y[j];
    }
    fz += o.fz, fz_x += o.fz_x, fz_y += o.fz_y;
  }
};

ContactSum Contacts(const Engine& e) {
  const mjModel* m = e.model();
  const mjData* d = e.data();
  ContactSum s;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    int side = -1;
    double sign = 1.0;  // the force acts on geom2 along the normal, which points from geom1 to geom2
    for (int j : kSides) {
      if (con.geom2 == e.foot(static_cast<Side>(j)).sole_geom) side = j;
      if (con.geom1 == e.foot(static_cast<Side>(j)).sole_geom) side = j, sign = -1.0;
    }
    if (side < 0) continue;
    mjtNum local[6];
    mj_contactForce(m, d, c, local);
    // The contact frame's rows are the normal and two tangents, in world axes.
    const mjtNum* f = con.frame;
    const double wx = sign * (f[0] * local[0] + f[3] * local[1] + f[6] * local[2]);
    const double wy = sign * (f[1] * local[0] + f[4] * local[1] + f[7] * local[2]);
    const double wz = sign * (f[2] * local[0] + f[5] * local[1] + f[8] * local[2]);
    s.force[side].x += wx, s.force[side].y += wy, s.force[side].z += wz;
    s.fz += wz, s.fz_x += wz * con.pos[0], s.fz_y += wz * con.pos[1];
    s.side_fz_x[side] += wz * con.pos[0], s.side_fz_y[side] += wz * con.pos[1];
  }
  return s;
}

ErrorStats Stats(const std::vector<double>& v) {
  ErrorStats s;
  double sq = 0;
  for (const double x : v) sq += x * x, s.max = std::max(s.max, std::abs(x));
  s.samples = static_cast<int>(v.size());
  s.rms = v.empty() ? 0.0 : std::sqrt(sq / v.size());
  return s;
}

// The engine's state at a plan sample's time: pose, tilts, tracking and the
// torques of the forward pass the coming step starts with.
SimSample Snapshot(const Engine& e, const model::RobotModel& robot, const PlannedMotion& plan,
                   const runtime::SampleResult& planned) {
  const mjData* d = e.data();
  double q_ref[kJointCount], qd_ref[kJointCount];
  SetControls(e, robot, plan, planned.t, q_ref, qd_ref);
  mj_forward(e.model(), e.data());
  SimSample s;
  s.t = planned.t;
  const mjtNum* base = d->qpos + e.base_qpos();
  s.base = {base[0], base[1], base[2]};
  s.base_quat = {base[3], base[4], base[5], base[6]};
  s.trunk_tilt = Tilt(d->xmat + 9 * e.trunk_body());
  for (int j = 0; j < kJointCount; ++j) {
    s.tracking_error[j] = q_ref[j] - d->qpos[e.qpos(j)];
    s.torque[j] = d->actuator_force[e.actuator(j)];
  }
  for (int j : kSides) {
    const Engine::Foot& foot = e.foot(static_cast<Side>(j));
    const mjtNum* xm = d->xmat + 9 * foot.sole_body;
    s.foot_tilt_x[j] = TiltX(xm);
    s.foot_tilt_y[j] = TiltY(xm);
    const mjtNum* p = d->site_xpos + 3 * foot.s_site;
    s.sole[j] = {p[0], p[1], p[2]};
  }
  const Point3& zmp = plan.form == runtime::ZmpForm::kPointMasses ? planned.O_zmp5 : planned.O_zmp6;
  s.zmp_plan = {zmp.x, zmp.y};
  return s;
}

// Plan against engine, over the samples simulated: CoP - ZMP by phase, the
// trunk's drift, tracking, and the joints' loads.
void Compare(const model::RobotModel& robot, std::span<const runtime::SampleResult> P, SimulationResult& r) {
  std::vector<double> sx, sy, dx, dy;
  std::array<std::vector<double>, kJointCount> track;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const SimSample& s = r.samples[i];
    if (s.cop_valid) {
      (P[i].double_support ? dx : sx).push_back(s.cop.x - s.zmp_plan.x);
      (P[i].double_support ? dy : sy).push_back(s.cop.y - s.zmp_plan.y);
    }
    const double drift = std::hypot(s.base.x - P[i].O_R.x, s.base.y - P[i].O_R.y);
    r.drift_max = std::max(r.drift_max, drift);
    r.drift_end = drift;
    r.drift_z_max = std::max(r.drift_z_max, std::abs(s.base.z - P[i].O_R.z));
    for (int j = 0; j < kJointCount; ++j) track[j].push_back(s.tracking_error[j]);
  }
  r.cop_single_x = Stats(sx), r.cop_single_y = Stats(sy), r.cop_double_x = Stats(dx), r.cop_double_y = Stats(dy);
  for (int j = 0; j < kJointCount; ++j) {
    const ErrorStats t = Stats(track[j]);
    r.joints[j].rms_tracking = t.rms;
    r.joints[j].max_tracking = t.max;
    r.joints[j].effort = JointAt(robot, j).effort_limit;
    if (r.steps > 0) r.joints[j].saturated /= static_cast<double>(r.steps);
  }
}

}  // namespace

void SetPlannedState(const Engine& e, const model::RobotModel& robot, const runtime::SampleResult& s,
                     SpringState springs) {
  const mjModel* m = e.model();
  mjData* d = e.data();
  mj_resetData(m, d);
  mjtNum* base = d->qpos + e.base_qpos();
  base[0] = s.O_R.x, base[1] = s.O_R.y, base[2] = s.O_R.z;
  base[3] = 1.0, base[4] = base[5] = base[6] = 0.0;
  for (int j = 0; j < kJointCount; ++j) d->qpos[e.qpos(j)] = s.q[j], d->qvel[e.dof(j)] = s.qd[j];
  for (int j : kSides)
    d->qpos[e.foot(static_cast<Side>(j)).spring_qpos] =
        springs == SpringState::kCompressed ? 0.0 : PlannedExtension(robot, s, j);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  // The standing foot's velocity with the trunk at rest, then the trunk's
  // velocity that cancels it (the trunk does not rotate).
  std::vector<mjtNum> jacp(3 * m->nv);
  mj_jacSite(m, d, jacp.data(), nullptr, e.foot(s.support).f_site);
  for (int k = 0; k < 3; ++k) {
    double v = 0;
    for (int j = 0; j < kJointCount; ++j) v += jacp[k * m->nv + e.dof(j)] * s.qd[j];
    d->qvel[e.base_dof() + k] = -v;
  }
  mj_forward(m, d);
}

SimulationResult Simulate(const model::RobotModel& robot, const PlannedMotion& plan, const SimulationOptions& options) {
  CheckOptions(options, plan);
  const Engine e(robot, BuildMjcf(robot, options.engine));
  mjModel* m = e.model();
  mjData* d = e.data();
  const std::span<const runtime::SampleResult> P = plan.samples;
  const std::size_t n = P.size();
  const double weight = robot.TotalMass() * std::abs(model::kGravityZ);

  // Start: the plan's first state with the standing sole on the floor.
  SetPlannedState(e, robot, P[0], SpringState::kAsPlanned);
  const double sole_z = d->site_xpos[3 * e.foot(P[0].support).s_site + 2];
  d->qpos[e.base_qpos() + 2] -= sole_z;
  d->time = P[0].t;
  mj_forward(m, d);

  SimulationResult r;
  r.samples.reserve(n);
  VerdictTracker verdict(robot, options);
  const auto start = std::chrono::steady_clock::now();
  double dt_used = 0;

  // Forces of the steps nearest to sample i, summed; `count` steps.
  ContactSum window;
  int count = 0;
  bool fell = false;
  ContactSum last_step = Contacts(e);  // the floor's forces of the step before
  FootAdmittance feet(options.feet, m->nv);
  for (std::size_t i = 0; i < n && !fell; ++i) {
    d->time = P[i].t;  // no drift from summing the steps
    SimSample s = Snapshot(e, robot, plan, P[i]);

    // Steps until the middle of the next interval (or the end) go to this
    // sample's force window, the rest of the interval to the next one.
    const double t_next = i + 1 < n ? P[i + 1].t : P[i].t;
    const int steps = i + 1 < n ? std::max(1, static_cast<int>(std::ceil((t_next - P[i].t) / options.engine.timestep - 1e-9))) : 0;
    const double h = steps > 0 ? (t_next - P[i].t) / steps : 0.0;
    if (h > 0) m->opt.timestep = h, dt_used = std::max(dt_used, h);
    ContactSum next_window;
    int next_count = 0;
    if (i + 1 == n) window.Add(Contacts(e)), ++count;  // the last sample's window is one-sided
    for (int k = 0; k < steps; ++k) {
      const double tau = d->time;
      double q_ref[kJointCount], qd_ref[kJointCount];
      plan.reference(tau, q_ref, qd_ref);
      if (options.feet.active()) {
        // The plan between its samples, linearly, and the last step's forces.
        const runtime::SampleResult& a = P[i];
        const runtime::SampleResult& b = P[std::min(i + 1, n - 1)];
        const double w = t_next > a.t ? std::clamp((tau - a.t) / (t_next - a.t), 0.0, 1.0) : 0.0;
        FootLoads loads;
        for (int j : kSides) {
          loads.planned_extension[j] = (1.0 - w) * PlannedExtension(robot, a, j) + w * PlannedExtension(robot, b, j);
          loads.planned_load[j] = (1.0 - w) * a.reaction[j].z + w * b.reaction[j].z;
          loads.measured_load[j] = last_step.force[j].z;
        }
        // The CoP as a force plate under both soles measures it at the last
        // step, the plan's ZMP between its samples.
        loads.double_support = a.double_support;
        loads.cop_valid = last_step.fz > kLoadedShare * weight;
        if (loads.cop_valid) loads.cop = {last_step.fz_x / last_step.fz, last_step.fz_y / last_step.fz};
        const Point3& za = plan.form == runtime::ZmpForm::kPointMasses ? a.O_zmp5 : a.O_zmp6;
        const Point3& zb = plan.form == runtime::ZmpForm::kPointMasses ? b.O_zmp5 : b.O_zmp6;
        loads.zmp = {(1.0 - w) * za.x + w * zb.x, (1.0 - w) * za.y + w * zb.y};
        feet.Adjust(e, loads, h, q_ref);
      }
      SetServos(e, robot, q_ref, qd_ref);
      mj_step(m, d);  // forward at tau, then integrate: contacts and forces are tau's
      if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQPOS].number > 0 ||
          d->warning[mjWARN_BADQVEL].number > 0)
        throw EngineError(fmt::format("the simulation diverged at t = {:.4f} s (MuJoCo reset its state): the time "
                                      "step {} s is too long for the servo gains or the contacts; try a smaller "
                                      "--timestep",
                                      tau, h));
      for (int j = 0; j < kJointCount; ++j) {
        const double effort = JointAt(robot, j).effort_limit;
        const double tq = std::abs(d->actuator_force[e.actuator(j)]);
        r.joints[j].max_torque = std::max(r.joints[j].max_torque, tq);
        if (effort > 0 && tq >= effort * (1.0 - 1e-9)) r.joints[j].saturated += 1;  // steps; a share in Compare
      }
      const ContactSum c = Contacts(e);
      last_step = c;
      if (tau < 0.5 * (P[i].t + t_next)) window.Add(c), ++count;
      else next_window.Add(c), ++next_count;
      ++r.steps;
      if (verdict.TrunkFell(e)) {
        fell = true;
        verdict.Fall(e, tau);
        break;
      }
    }
    for (int j : kSides) {
      s.force[j] = {window.force[j].x / std::max(count, 1), window.force[j].y / std::max(count, 1),
                    window.force[j].z / std::max(count, 1)};
      s.contact[j] = s.force[j].z > kLoadedShare * weight;
      if (s.contact[j]) s.foot_cop[j] = {window.side_fz_x[j] / window.force[j].z, window.side_fz_y[j] / window.force[j].z};
    }
    s.cop_valid = window.fz > kLoadedShare * weight * std::max(count, 1);
    if (s.cop_valid) s.cop = {window.fz_x / window.fz, window.fz_y / window.fz};
    verdict.Observe(P[i], s);
    r.samples.push_back(s);
    window = next_window;
    count = next_count;
  }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.simulated_time = d->time - P[0].t;
  r.timestep = dt_used;
  r.events = verdict.events();
  r.verdict = verdict.Result();
  r.max_foot_tilt = verdict.max_loaded_tilt();

  Compare(robot, P, r);
  return r;
}

std::string ExportMjcf(const model::RobotModel& robot, const PlannedMotion& plan, const SimulationOptions& options) {
  CheckOptions(options, plan);
  const Engine e(robot, BuildMjcf(robot, options.engine));
  const mjModel* m = e.model();
  const mjData* d = e.data();
  std::vector<Keyframe> keys;
  for (const runtime::SampleResult& s : plan.samples) {
    SetPlannedState(e, robot, s, SpringState::kAsPlanned);
    Keyframe k;
    k.time = s.t;
    k.qpos.assign(d->qpos, d->qpos + m->nq);
    k.qvel.assign(d->qvel, d->qvel + m->nv);
    double q[kJointCount], qd[kJointCount];
    SetControls(e, robot, plan, s.t, q, qd);
    k.ctrl.assign(d->ctrl, d->ctrl + m->nu);
    keys.push_back(std::move(k));
  }
  return BuildMjcf(robot, options.engine, keys);
}

}  // namespace bipedgen::simulate
