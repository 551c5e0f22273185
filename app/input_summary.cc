#include <bipedgen/app/input_summary.h>

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include <bipedgen/app/pipeline.h>

namespace bipedgen::app {
namespace {

using nlohmann::ordered_json;
constexpr double kDeg = 180.0 / std::numbers::pi;

const char* RoleName(model::JointRole r) {
  switch (r) {
    case model::JointRole::kHipYaw: return "hip_yaw";
    case model::JointRole::kHipRoll: return "hip_roll";
    case model::JointRole::kHipPitch: return "hip_pitch";
    case model::JointRole::kKnee: return "knee";
    case model::JointRole::kAnklePitch: return "ankle_pitch";
    case model::JointRole::kAnkleRoll: return "ankle_roll";
  }
  return "?";
}

ordered_json Vec(const Eigen::Vector3d& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

ordered_json RangeDeg(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return ordered_json{{"min_deg", *lo * kDeg}, {"max_deg", *hi * kDeg}};
}

}  // namespace

ordered_json InputsJson(const Inputs& in, const PipelineOptions& pipeline) {
  return {{"robot", SummariseRobot(in.robot, in.inertia)},
          {"gait", SummariseGait(in.gait)},
          {"pipeline",
           {{"time_scale", pipeline.time_scale},
            {"seconds_per_sample", pipeline.seconds_per_sample},
            {"zmp", pipeline.zmp},
            {"oversample", pipeline.oversample},
            {"floor", pipeline.floor},
            {"offset_room_m", pipeline.offset_room},
            {"stride_scale", pipeline.stride_scale},
            {"stride_scale_used", in.plan.stride_scale},
            {"smoothing", pipeline.smoothing},
            {"smoothing_target_deg", in.plan.joints.smoothing_target * kDeg},
            {"recording_noise_deg", in.plan.joints.recording_noise * kDeg}}}};
}

ordered_json SummariseRobot(const model::RobotModel& robot, model::InertiaModel inertia) {
  ordered_json legs = ordered_json::object();
  for (const model::LegModel& leg : robot.legs) {
    ordered_json joints = ordered_json::array();
    for (int i = 0; i < model::kJointsPerLeg; ++i) {
      const model::JointModel& j = leg.joints[i];
      joints.push_back({{"role", RoleName(j.role)},
                        {"name", j.name},
                        {"origin_m", Vec(j.origin_xyz)},
                        {"limits_rad", {j.lower, j.upper}},
                        {"segment_link", leg.segments[i].link},
                        {"segment_mass_kg", leg.segments[i].mass},
                        {"segment_com_m", Vec(leg.segments[i].com)}});
    }
    legs[leg.side == model::Side::kLeft ? "left" : "right"] = {
        {"joints", joints},
        {"foot", {{"link", leg.foot.link},
                  {"sole_point_m", Vec(leg.foot.sole_center)},
                  {"length_x_m", leg.foot.length_x},
                  {"width_y_m", leg.foot.width_y}}}};
  }
  return {{"name", robot.name},
          {"urdf", robot.urdf_path},
          {"roles", robot.roles_path},
          {"total_mass_kg", robot.TotalMass()},
          {"body", {{"link", robot.body.link}, {"mass_kg", robot.body.mass}}},
          {"legs", legs},
          {"spring", {{"k_S_N_per_m", robot.spring.k_S},
                      {"h_min_m", robot.spring.h_min},
                      {"h_max_m", robot.spring.h_max},
                      {"R_min_N", robot.spring.k_S * (robot.spring.h_max - robot.spring.h_min)}}},
          {"drive_speed_limit_deg_s", robot.drive_speed_limit * kDeg},
          {"inertia", model::InertiaModelName(inertia)}};
}

ordered_json SummariseGait(const runtime::GaitRecording& gait) {
  return {{"source", gait.source},
          {"format", gait.format},
          {"samples", gait.size()},
          {"sample_rate_hz", gait.sample_rate_hz},
          {"t_first_s", gait.time.front()},
          {"t_last_s", gait.time.back()},
          {"duration_s", gait.duration()},
          {"hip_flexion_left", RangeDeg(gait.hip_flexion_left)},
          {"hip_flexion_right", RangeDeg(gait.hip_flexion_right)},
          {"knee_angle_left", RangeDeg(gait.knee_angle_left)},
          {"knee_angle_right", RangeDeg(gait.knee_angle_right)},
          {"knee_convention", {{"file", runtime::KneeSignName(gait.knee_convention.file_sign)},
                               {"decided_by", gait.knee_convention.decided_by},
                               {"as_read", "negative in flexion (Gait2392)"}}}};
}

std::string FormatInputSummary(const model::RobotModel& robot, const runtime::GaitRecording& gait) {
  const model::LegModel& left = robot.leg(model::Side::kLeft);
  std::string s;
  s += fmt::format("robot  {}: 12 revolute joints, {:.3f} kg, foot {:.0f} x {:.0f} mm, spring {:g} N/m\n",
                   robot.name, robot.TotalMass(), left.foot.length_x * 1e3, left.foot.width_y * 1e3,
                   robot.spring.k_S);
  s += fmt::format("gait   {}: {} samples at {:.1f} Hz, {:.3f} s ({:.3f} to {:.3f} s)\n", gait.source,
                   gait.size(), gait.sample_rate_hz, gait.duration(), gait.time.front(), gait.time.back());
  const auto range = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return fmt::format("{:+.1f}..{:+.1f} deg", *lo * kDeg, *hi * kDeg);
  };
  s += fmt::format("       hip flexion L {}, R {}; knee L {}, R {}\n", range(gait.hip_flexion_left),
                   range(gait.hip_flexion_right), range(gait.knee_angle_left), range(gait.knee_angle_right));
  s += fmt::format("       knee_angle in the file: {}, {}; shown negative in flexion\n",
                   runtime::KneeSignName(gait.knee_convention.file_sign), gait.knee_convention.decided_by);
  return s;
}

std::string FormatAnalysisSummary(const Inputs& in, const runtime::Workspace& ws) {
  const runtime::GaitPlan& p = in.plan;
  const auto& S = ws.samples;
  std::string s;
  s += fmt::format("time   x{:.3f} slow-down ({}), {:.3f} s per recorded sample, peak joint speed {:.1f} deg/s\n",
                   p.joints.scale.factor,
                   p.joints.scale.mode == runtime::TimeScaleMode::kDriveLimit ? "drive limit" : "fixed",
                   p.joints.scale.seconds_per_sample, p.joints.scale.peak_speed * kDeg);
  s += fmt::format("smooth {:.3f} deg RMS left by each joint's spline (the recording's noise {:.3f} deg)\n",
                   p.joints.smoothing_target * kDeg, p.joints.recording_noise * kDeg);
  if (p.stride_scale != 1.0)
    s += fmt::format("stride x{:.1f}: the hips' flexion scaled about its mean, the recording's steps being longer than "
                     "this robot's legs reach on the flat floor\n",
                     p.stride_scale);
  s += fmt::format("phases {} double-support windows, {} brief touches, {} samples\n", p.phases.windows.size(),
                   p.phases.touches.size(), S.size());
  std::size_t lat = 0, sag = 0, all = 0;
  for (std::size_t i = 1; i < S.size(); ++i) {
    if (S[i].margin_lateral < S[lat].margin_lateral) lat = i;
    if (S[i].margin_sagittal < S[sag].margin_sagittal) sag = i;
    if (S[i].margin < S[all].margin) all = i;
  }
  s += fmt::format("ZMP    lateral margin min {:+.1f} mm at t = {:.3f} s; sagittal min {:+.1f} mm at {:.3f} s; "
                   "2-D min {:+.1f} mm at {:.3f} s\n",
                   S[lat].margin_lateral * 1e3, S[lat].t, S[sag].margin_sagittal * 1e3, S[sag].t, S[all].margin * 1e3,
                   S[all].t);
  double peak = 0, mu = 0, res = 0;
  for (const auto& r : S) {
    for (int k = 0; k < 2; ++k) peak = std::max(peak, r.reaction[k].z), mu = std::max(mu, r.mu[k]);
    res = std::max(res, r.force_residual);
  }
  s += fmt::format("forces peak vertical {:.2f} N, max friction coefficient {:.3f}, max |eq. 7 residual| {:.1e} N\n",
                   peak, mu, res);
  return s;
}

}  // namespace bipedgen::app
