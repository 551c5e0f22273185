#include <bipedgen/runtime/motion.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {

JointNames JointNamesOf(const model::RobotModel& robot) {
  JointNames names;
  for (int j = 0; j < kJointCount; ++j) names[j] = JointAt(robot, j).name;
  return names;
}
namespace {

using model::JointRole;
using model::Side;

void CheckSeriesLength(std::size_t expected, std::size_t got, const std::string& where,
                       const char* hint) {
  if (expected == got) return;
  throw InputError({.what = "angle series length differs from the time series",
                    .where = where,
                    .expected = fmt::format("{} samples, one per time", expected),
                    .got = fmt::format("{} samples", got),
                    .hint = hint});
}

// "thL4" for JointIndex(kLeft, kKnee) = 3: the joint names of docs/model.md.
std::string JointName(int j) {
  return fmt::format("th{}{}", j < model::kJointsPerLeg ? 'L' : 'R', j % model::kJointsPerLeg + 1);
}

void CheckPositive(double value, const char* name, const char* hint) {
  if (std::isfinite(value) && value > 0.0) return;
  throw InputError({.what = fmt::format("invalid {}", name),
                    .where = "BuildJointTrajectories",
                    .expected = fmt::format("{} > 0 and finite", name),
                    .got = fmt::format("{} = {}", name, value),
                    .hint = hint});
}

}  // namespace

RecordedJoints Retarget(const GaitRecording& gait, double stride_scale) {
  if (!(stride_scale > 0.0 && stride_scale <= 1.0))
    throw InputError({.what = "invalid stride scale",
                      .where = "Retarget",
                      .expected = "a scale of the hips' flexion within (0, 1]",
                      .got = fmt::format("{:.6g}", stride_scale),
                      .hint = "1 walks the recording's strides; 0.7 shortens them by 30%"});
  const std::size_t n = gait.time.size();
  const char* hint = "ReadGait returns consistent recordings; check a recording built by hand";
  CheckSeriesLength(n, gait.hip_flexion_left.size(), "Retarget, hip_flexion_left", hint);
  CheckSeriesLength(n, gait.hip_flexion_right.size(), "Retarget, hip_flexion_right", hint);
  CheckSeriesLength(n, gait.knee_angle_left.size(), "Retarget, knee_angle_left", hint);
  CheckSeriesLength(n, gait.knee_angle_right.size(), "Retarget, knee_angle_right", hint);

  RecordedJoints out;
  out.time = gait.time;
  for (auto& q : out.q) q.assign(n, 0.0);
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const auto& hip = side == Side::kLeft ? gait.hip_flexion_left : gait.hip_flexion_right;
    const auto& knee = side == Side::kLeft ? gait.knee_angle_left : gait.knee_angle_right;
    auto& th3 = out.q[JointIndex(side, JointRole::kHipPitch)];
    auto& th4 = out.q[JointIndex(side, JointRole::kKnee)];
    auto& th5 = out.q[JointIndex(side, JointRole::kAnklePitch)];
    double mean = 0.0;
    for (const double h : hip) mean += h / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double phi3 = stride_scale == 1.0 ? hip[i] : mean + stride_scale * (hip[i] - mean);
      const double phi4 = phi3 + knee[i];  // OpenSim's knee_angle is relative to the thigh
      th3[i] = -phi3;
      th4[i] = phi3 - phi4;
      th5[i] = -th3[i] - th4[i];
    }
  }
  return out;
}

void JointTrajectories::Evaluate(double t, double* q, double* qd, double* qdd) const noexcept {
  for (int j = 0; j < kJointCount; ++j) {
    const SmoothingSpline::Value v = joint[j].Evaluate(t);
    q[j] = v.q;
    qd[j] = v.qd;
    qdd[j] = v.qdd;
  }
}

namespace {

// The fourth divided difference's weights on samples i .. i + 4, scaled to unit
// length: sum c_j y_j is zero on any cubic and has variance sigma^2 on white
// noise of sigma. Even sampling gives (1, -4, 6, -4, 1) / sqrt(70). False for
// a window with a repeated time.
bool UnitFourthDifference(const std::vector<double>& t, std::size_t i, std::array<double, 5>& c) {
  const double span = t[i + 4] - t[i];
  if (!(span > 0.0)) return false;
  double length = 0.0;
  for (int j = 0; j < 5; ++j) {
    double product = 1.0;
    for (int k = 0; k < 5; ++k)
      if (k != j) product *= (t[i + j] - t[i + k]) / span;  // in units of the span: no overflow
    c[j] = 1.0 / product;
    length += c[j] * c[j];
  }
  if (!std::isfinite(length)) return false;  // a repeated time inside the window
  for (double& w : c) w /= std::sqrt(length);
  return true;
}

}  // namespace

double RecordingNoise(const RecordedJoints& joints) {
  const std::vector<double>& t = joints.time;
  std::array<const std::vector<double>*, 4> series{};  // hip pitch and knee of both legs
  std::size_t n = t.size(), s = 0;
  for (const model::Side side : {model::Side::kLeft, model::Side::kRight})
    for (const JointRole role : {JointRole::kHipPitch, JointRole::kKnee}) {
      series[s] = &joints.q[JointIndex(side, role)];
      n = std::min(n, series[s++]->size());
    }
  // Each window's weights depend on its times only: computed once for the four series.
  std::array<double, 4> squares{};
  int windows = 0;
  std::array<double, 5> c{};
  for (std::size_t i = 0; i + 4 < n; ++i) {
    if (!UnitFourthDifference(t, i, c)) continue;
    ++windows;
    for (std::size_t k = 0; k < series.size(); ++k) {
      double d = 0.0;
      for (int j = 0; j < 5; ++j) d += c[j] * (*series[k])[i + j];
      squares[k] += d * d;
    }
  }
  if (windows == 0) return 0.0;
  double sum = 0.0;
  for (const double q : squares) sum += q / windows;
  return std::sqrt(sum / static_cast<double>(series.size()));
}

JointTrajectories BuildJointTrajectories(const RecordedJoints& joints,
                                         const TimeScaleOptions& options) {
  const std::size_t n = joints.time.size();
  for (int j = 0; j < kJointCount; ++j) {
    CheckSeriesLength(n, joints.q[j].size(), fmt::format("BuildJointTrajectories, joint {}", j),
                      "Retarget fills every joint, the zero joints too");
  }
  // Checked here rather than by each joint's spline, so that a message names
  // the joint and the sample.
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = joints.time[i];
    if (!std::isfinite(ti))
      throw InputError({.what = "non-finite time",
                        .where = fmt::format("BuildJointTrajectories, sample {}", i),
                        .expected = "a finite time [s]",
                        .got = fmt::format("t = {}", ti),
                        .hint = "remove or repair the sample"});
    if (i > 0 && !(ti > joints.time[i - 1]))
      throw InputError({.what = "time not strictly increasing",
                        .where = fmt::format("BuildJointTrajectories, sample {}", i),
                        .expected = fmt::format("t > {} (sample {})", joints.time[i - 1], i - 1),
                        .got = fmt::format("t = {}", ti),
                        .hint = "sort the samples by time and drop repeated times"});
  }
  for (int j = 0; j < kJointCount; ++j)
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(joints.q[j][i]))
        throw InputError({.what = "non-finite joint angle",
                          .where = fmt::format("BuildJointTrajectories, joint {} ({}), sample {}", j, JointName(j), i),
                          .expected = "a finite angle [rad]",
                          .got = fmt::format("{}", joints.q[j][i]),
                          .hint = "ReadGait rejects NaN and inf; fill the gaps of a recording built by hand"});
  if (!std::isfinite(options.smoothing_rms) || options.smoothing_rms < 0.0) {
    throw InputError(
        {.what = "invalid smoothing target",
         .where = "BuildJointTrajectories",
         .expected = "smoothing_rms >= 0 and finite [rad]",
         .got = fmt::format("smoothing_rms = {}", options.smoothing_rms),
         .hint = "0 interpolates the recorded angles; kDefaultSmoothingRms is 0.1 deg"});
  }
  if (options.mode == TimeScaleMode::kFixedPerSample) {
    CheckPositive(options.seconds_per_sample, "seconds_per_sample",
                  "the paper uses 0.08 s per recorded sample");
  } else {
    CheckPositive(options.speed_limit, "speed_limit",
                  "set it to the robot's drive_speed_limit [rad/s] (drive_speed_limit_deg_s in "
                  "the robot's role file)");
  }

  // Smoothing in recorded time: the residual target does not depend on the time
  // axis, and the scale is only known once the smoothed peak speed is.
  const std::span<const double> t(joints.time);
  const double noise = RecordingNoise(joints);
  const double target = options.smoothing_to_noise ? std::max(options.smoothing_rms, noise) : options.smoothing_rms;
  std::array<SmoothingSpline, kJointCount> recorded;
  for (int j = 0; j < kJointCount; ++j) {
    recorded[j] = SmoothingSpline::FitToResidual(t, joints.q[j], target);
  }
  // th5 = -th3 - th4 (eq. 1) exactly at every time, so the feet stay level.
  for (const model::Side side : {model::Side::kLeft, model::Side::kRight}) {
    const int th3 = JointIndex(side, JointRole::kHipPitch), th4 = JointIndex(side, JointRole::kKnee);
    const int th5 = JointIndex(side, JointRole::kAnklePitch);
    recorded[th5] = SmoothingSpline::Combination(recorded[th3], -1.0, recorded[th4], -1.0, joints.q[th5]);
  }

  const double duration = recorded[0].t_last() - recorded[0].t_first();
  const double rate = static_cast<double>(n - 1) / duration;
  double factor = 1.0;
  if (options.mode == TimeScaleMode::kFixedPerSample) {
    factor = options.seconds_per_sample * rate;
  } else {
    double peak = 0.0;
    for (const auto& s : recorded) peak = std::max(peak, s.MaxAbsSpeed().speed);
    factor = std::max(1.0, peak / options.speed_limit);
  }

  JointTrajectories out;
  out.scale.mode = options.mode;
  out.scale.factor = factor;
  out.scale.seconds_per_sample = factor / rate;
  out.t_begin = 0.0;
  out.t_end = factor * duration;
  out.smoothing_target = target;
  out.recording_noise = noise;
  for (int j = 0; j < kJointCount; ++j) {
    out.joint[j] = recorded[j].TimeScaled(0.0, factor);
    out.max_abs_smoothing[j] = recorded[j].max_abs_residual();
    out.rms_smoothing[j] = recorded[j].rms_residual();
    // Measured on the scaled spline itself, so it is what Evaluate will show.
    const SmoothingSpline::Peak p = out.joint[j].MaxAbsSpeed();
    if (p.speed > out.scale.peak_speed || out.scale.peak_joint < 0) {
      out.scale.peak_speed = p.speed;
      out.scale.peak_joint = j;
      out.scale.peak_time = p.t;
    }
  }
  return out;
}

}  // namespace bipedgen::runtime
