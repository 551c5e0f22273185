#include <bipedgen/simulate/sim_output.h>

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include <algorithm>

namespace bipedgen::simulate {
namespace {

using nlohmann::ordered_json;

// Events beyond this many are counted, not listed: a long fall repeats them.
constexpr std::size_t kMaxListedEvents = 100;

ordered_json Stats(const ErrorStats& s) { return {{"rms", s.rms}, {"max", s.max}, {"samples", s.samples}}; }

ordered_json Event(const SimEvent& e) {
  return {{"kind", KindName(e.kind)},
          {"time_s", e.t},
          {"foot", e.foot == model::Side::kLeft ? "left" : "right"},
          {"detail", e.detail}};
}

}  // namespace

std::string SimCsv(const SimulationResult& r, const JointNames& names) {
  std::string s =
      "t_s,zmp_plan_x_m,zmp_plan_y_m,cop_valid,cop_x_m,cop_y_m,force_L_x_N,force_L_y_N,force_L_z_N,force_R_x_N,"
      "force_R_y_N,force_R_z_N,contact_L,contact_R,base_x_m,base_y_m,base_z_m,base_qw,base_qx,base_qy,base_qz,"
      "trunk_tilt_rad,foot_tilt_L_x_rad,foot_tilt_L_y_rad,foot_tilt_R_x_rad,foot_tilt_R_y_rad,sole_L_x_m,sole_L_y_m,"
      "sole_L_z_m,sole_R_x_m,sole_R_y_m,sole_R_z_m";
  for (const std::string& n : names) s += "," + n + "_error_rad";
  for (const std::string& n : names) s += "," + n + "_torque_Nm";
  s += ",cop_L_x_m,cop_L_y_m,cop_R_x_m,cop_R_y_m\n";
  for (const SimSample& x : r.samples) {
    s += fmt::format("{},{},{},{:d},{},{}", x.t, x.zmp_plan.x, x.zmp_plan.y, x.cop_valid, x.cop.x, x.cop.y);
    for (const runtime::Point3& f : x.force) s += fmt::format(",{},{},{}", f.x, f.y, f.z);
    s += fmt::format(",{:d},{:d},{},{},{}", x.contact[0], x.contact[1], x.base.x, x.base.y, x.base.z);
    for (const double q : x.base_quat) s += fmt::format(",{}", q);
    s += fmt::format(",{},{},{},{},{}", x.trunk_tilt, x.foot_tilt_x[0], x.foot_tilt_y[0], x.foot_tilt_x[1],
                     x.foot_tilt_y[1]);
    for (const runtime::Point3& p : x.sole) s += fmt::format(",{},{},{}", p.x, p.y, p.z);
    for (const double e : x.tracking_error) s += fmt::format(",{}", e);
    for (const double t : x.torque) s += fmt::format(",{}", t);
    for (const runtime::Vec2& c : x.foot_cop) s += fmt::format(",{},{}", c.x, c.y);
    s += "\n";
  }
  return s;
}

std::string SimJson(const SimReportInputs& in) {
  const SimulationResult& r = in.result;
  const Verdict& v = r.verdict;
  ordered_json j;
  j["verdict"] = v.stands ? "stands" : "falls";
  if (v.stands) {
    j["fall"] = nullptr;
  } else {
    j["fall"] = {{"time_s", v.fall_time},
                 {"direction", v.direction},
                 {"edge", v.edge.empty() ? ordered_json(nullptr) : ordered_json(v.edge)},
                 {"first_cause", v.has_cause ? Event(v.cause) : ordered_json(nullptr)}};
  }
  j["cop_minus_zmp_m"] = {
      {"single_support", {{"x", Stats(r.cop_single_x)}, {"y", Stats(r.cop_single_y)}}},
      {"double_support", {{"x", Stats(r.cop_double_x)}, {"y", Stats(r.cop_double_y)}}}};
  ordered_json joints = ordered_json::array();
  ordered_json saturated = ordered_json::array();
  for (int k = 0; k < runtime::kJointCount; ++k) {
    const JointLoad& l = r.joints[k];
    const model::JointModel& joint = runtime::JointAt(in.robot, k);
    joints.push_back({{"name", in.names[k]},
                      {"max_torque_Nm", l.max_torque},
                      {"effort_Nm", l.effort > 0 ? ordered_json(l.effort) : ordered_json(nullptr)},
                      {"max_torque_share_of_effort", l.effort > 0 ? ordered_json(l.max_torque / l.effort) : ordered_json(nullptr)},
                      {"saturated_share_of_steps", l.saturated},
                      {"servo_kp_Nm_rad", joint.servo.kp},
                      {"servo_kd_Nm_s_rad", joint.servo.kd},
                      {"tracking_rms_rad", l.rms_tracking},
                      {"tracking_max_rad", l.max_tracking}});
    if (l.saturated > 0) saturated.push_back(in.names[k]);
  }
  j["joints"] = joints;
  j["saturated_joints"] = saturated;
  j["drift_m"] = {{"max_xy", r.drift_max}, {"end_xy", r.drift_end}, {"max_z", r.drift_z_max}};
  j["max_loaded_sole_tilt_deg"] = r.max_foot_tilt / kRadPerDeg;
  ordered_json events = ordered_json::array();
  for (std::size_t k = 0; k < std::min(r.events.size(), kMaxListedEvents); ++k) events.push_back(Event(r.events[k]));
  j["events"] = events;
  j["events_total"] = r.events.size();
  const SimulationOptions& o = in.options;
  j["plan"] = {{"samples", in.plan_samples}, {"duration_s", in.plan_duration}, {"simulated_samples", r.samples.size()}};
  j["engine"] = {{"mujoco", mj_versionString()},
                 {"timestep_s", r.timestep},
                 {"steps", r.steps},
                 {"simulated_s", r.simulated_time},
                 {"wall_s", r.wall_time},
                 {"simulated_per_wall_second", r.wall_time > 0 ? r.simulated_time / r.wall_time : 0.0},
                 {"friction", o.engine.friction},
                 {"contact_solref", {o.engine.contact_time_constant, o.engine.contact_damping_ratio}},
                 {"fall_tilt_deg", o.fall_tilt / kRadPerDeg},
                 {"tip_angle_deg", o.tip_angle / kRadPerDeg},
                 {"slip_distance_m", o.slip_distance},
                 {"strike_height_m", o.strike_height},
                 {"sole_mass_fraction", kSoleMassFraction},
                 {"point_mass_radius_m", kPointMassRadius}};
  j["controller"] = {{"foot_spring_gain", o.feet.spring_gain},
                     {"foot_compliance_m_N", o.feet.compliance},
                     {"foot_lag_s", o.feet.lag},
                     {"cop_shift_rate_1_s", o.feet.cop_shift_rate},
                     {"cop_shift_leak_s", o.feet.cop_shift_leak},
                     {"cop_highpass_s", o.feet.cop_highpass},
                     {"max_cop_shift_m", o.feet.max_cop_shift}};
  return j.dump(2) + "\n";
}

}  // namespace bipedgen::simulate
