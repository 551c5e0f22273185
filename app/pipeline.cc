#include <bipedgen/app/pipeline.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/app/robot_kernels.h>
#include <bipedgen/runtime/bvh_map.h>

namespace bipedgen::app {

runtime::GaitReadOptions GaitReadOptionsOf(const CommonOptions& common) {
  runtime::GaitReadOptions read;
  read.csv_angle_unit = common.csv_angle_unit == "rad" ? runtime::AngleUnit::kRadians : runtime::AngleUnit::kDegrees;
  read.knee_sign = common.knee_sign == "negative"   ? runtime::KneeSign::kFlexionNegative
                   : common.knee_sign == "positive" ? runtime::KneeSign::kFlexionPositive
                                                    : runtime::KneeSign::kDetect;
  if (!common.bvh_map.empty()) read.bvh_joints = runtime::ReadBvhMap(common.bvh_map);
  return read;
}

runtime::PlanOptions PlanOptionsOf(const PipelineOptions& pipeline, const model::RobotModel& robot) {
  runtime::PlanOptions plan;
  plan.time_scale.mode =
      pipeline.time_scale == "fixed" ? runtime::TimeScaleMode::kFixedPerSample : runtime::TimeScaleMode::kDriveLimit;
  plan.time_scale.seconds_per_sample = pipeline.seconds_per_sample;
  plan.time_scale.speed_limit = robot.drive_speed_limit;
  plan.time_scale.smoothing_to_noise = pipeline.smoothing == "auto";
  if (pipeline.smoothing != "auto") plan.time_scale.smoothing_rms = std::stod(pipeline.smoothing) * std::numbers::pi / 180.0;  // checked by the CLI
  plan.oversample = pipeline.oversample;
  plan.floor = pipeline.floor == "flat" ? runtime::Floor::kFlat : runtime::Floor::kRecorded;
  plan.offset_room = pipeline.offset_room;
  plan.stride_auto = pipeline.stride_scale == "auto";
  plan.stride_scale = plan.stride_auto ? 1.0 : std::stod(pipeline.stride_scale);  // checked by the CLI
  return plan;
}

Inputs LoadInputs(const CommonOptions& common, const PipelineOptions& pipeline) {
  Inputs in;
  in.robot = model::LoadRobot(common.robot, common.roles);
  in.inertia = model::ParseInertiaModel(common.inertia, "--inertia");
  LoadedKernels kernels = LoadRobotKernels(in.robot, {}, in.inertia);
  if (!common.quiet)
    for (const std::string& w : kernels.warnings) std::fprintf(stderr, "bipedgen: warning: %s\n", w.c_str());
  if (!common.quiet && kernels.compiled)
    std::fprintf(stderr, "bipedgen: compiled the kernels of robot '%s' once, in %.1f s: %s\n", in.robot.name.c_str(),
                 kernels.derive_seconds + kernels.compile_seconds, kernels.folder.string().c_str());
  in.biped = std::move(kernels.set);
  in.gait = runtime::ReadGait(common.gait, GaitReadOptionsOf(common));
  PlanInputs(in, pipeline);
  if (!common.quiet && !in.plan.phases.touches.empty())
    std::fprintf(stderr, "bipedgen: warning: %s\n", DescribeBriefTouches(in.plan.phases).c_str());
  if (!common.quiet && in.plan.ankle_stop.samples > 0)
    std::fprintf(stderr, "bipedgen: warning: %s\n", DescribeAnkleStop(in).c_str());
  return in;
}

void PlanInputs(Inputs& in, const PipelineOptions& pipeline) {
  in.plan = runtime::PlanGait(in.robot, in.gait, PlanOptionsOf(pipeline, in.robot), in.biped);
  in.form = pipeline.zmp == "eq6" ? runtime::ZmpForm::kCgOnly : runtime::ZmpForm::kPointMasses;
}

std::string DescribeAnkleStop(const Inputs& in) {
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  const runtime::AnkleStop& a = in.plan.ankle_stop;
  const model::JointModel& joint = runtime::JointAt(in.robot, a.joint);
  return fmt::format("{} recorded samples put an ankle pitch past its limit ({:.1f} to {:.1f} deg): it stops there "
                     "and the foot tilts, by at most {:.1f} deg ({}, t = {:.3f} s of the recording); the level foot "
                     "of eq. 1 needs more ankle than this robot has",
                     a.samples, joint.lower * kDegPerRad, joint.upper * kDegPerRad, a.tilt * kDegPerRad, joint.name,
                     a.recorded_t);
}

std::string DescribeBriefTouches(const runtime::Phases& phases) {
  std::string s;
  for (const runtime::BriefTouch& b : phases.touches)
    s += fmt::format("{}{} foot {:.3f}-{:.3f} s", s.empty() ? "" : ", ",
                     b.side == model::Side::kLeft ? "left" : "right", b.t_begin, b.t_end);
  return fmt::format("{} brief touch{}: {}: the swing foot comes within the spring's travel of the ground and lifts "
                     "again without taking the support over; its spring's force is counted, it is not a step",
                     phases.touches.size(), phases.touches.size() == 1 ? "" : "es", s);
}

void CheckSway(const Inputs& in, const runtime::SwayParameters& sway) {
  const int events = in.plan.sway.num_events();
  // NaN passes every comparison below, and would fill the results.
  for (const double a : sway.amplitude)
    if (!std::isfinite(a))
      throw InputError({.what = "invalid sway amplitude",
                        .where = "--amplitude",
                        .expected = "finite amplitudes [rad]",
                        .got = fmt::format("{}", a),
                        .hint = "0.2 with --phase 1.5708 is the half-step sway"});
  if (!std::isfinite(sway.phase))
    throw InputError({.what = "invalid sway phase",
                      .where = "--phase",
                      .expected = "a finite phase [rad]",
                      .got = fmt::format("{}", sway.phase),
                      .hint = "0 is the paper's, pi/2 = 1.5708 the half-step phase"});
  if (!in.plan.sway.ValidAmplitudeCount(sway.amplitude.size()))
    throw InputError({.what = "wrong number of sway amplitudes",
                      .where = "--amplitude",
                      .expected = fmt::format("1 or {} (one per double-support window)", events),
                      .got = fmt::format("{}", sway.amplitude.size()),
                      .hint = "give one amplitude for the whole gait"});
  // The largest |th2| over the walk against both roll joints' limits (th6 = -th2).
  double lo = 0.0, hi = 0.0;
  for (double t : in.plan.t) {
    const double q = in.plan.sway.Evaluate(t, sway).q;
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  const runtime::GaitPlan& p = in.plan;
  if (lo < p.hip_roll_lower || hi > p.hip_roll_upper || -hi < p.ankle_roll_lower || -lo > p.ankle_roll_upper)
    throw InputError(
        {.what = "the sway exceeds the roll joints' limits",
         .where = "--amplitude",
         .expected = fmt::format("th2 within [{:.3f}, {:.3f}] rad and th6 = -th2 within [{:.3f}, {:.3f}] rad",
                                 p.hip_roll_lower, p.hip_roll_upper, p.ankle_roll_lower, p.ankle_roll_upper),
         .got = fmt::format("th2 from {:.3f} to {:.3f} rad", lo, hi),
         .hint = "choose a smaller amplitude, or widen the limits in the URDF if the robot allows it"});
}

biped::WalkSamples WalkForComparison(const CommonOptions& common, const runtime::SwayParameters& sway) {
  const Inputs in = LoadInputs(common, PipelineOptions{});
  runtime::Workspace ws(in.plan);
  runtime::Analyze(in.plan, sway, in.form, ws);
  biped::WalkSamples walk;
  walk.description = fmt::format("default gait with the sway A = {} rad, phase {} rad", sway.amplitude[0], sway.phase);
  for (const runtime::SampleResult& r : ws.samples) {
    walk.q.push_back(r.q);
    walk.qd.push_back(r.qd);
    walk.qdd.push_back(r.qdd);
    walk.support.push_back(model::SideIndex(r.support));
  }
  return walk;
}

}  // namespace bipedgen::app
