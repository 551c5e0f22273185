// From a recorded human gait to the robot's joint trajectories: retargeting
// (eq. 1), smoothing, and the time scale that keeps the drives within their
// speed (paper, section 4.1). docs/motion.md has the measured numbers.
#pragma once

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/smoothing_spline.h>

namespace bipedgen::runtime {

// q layout: thL1..thL6, thR1..thR6 (th1 hip yaw, th2 hip roll, th3 hip pitch,
// th4 knee, th5 ankle pitch, th6 ankle roll), i.e. leg-major in chain order.
inline constexpr int kJointCount = 12;

// Index into q of a leg's joint: JointIndex(kLeft, kKnee) = 3 is thL4.
constexpr int JointIndex(model::Side side, model::JointRole role) noexcept {
  return static_cast<int>(side) * model::kJointsPerLeg + static_cast<int>(role);
}

// Joint names in q order (thL1..thL6, thR1..thR6): the URDF's.
using JointNames = std::array<std::string, kJointCount>;
JointNames JointNamesOf(const model::RobotModel& robot);

// The joint at q index j (JointIndex).
inline const model::JointModel& JointAt(const model::RobotModel& robot, int j) noexcept {
  return robot.legs[j / model::kJointsPerLeg].joints[j % model::kJointsPerLeg];
}

// The recorded gait as robot joint angles, still on the recorded time axis.
// Eq. (1) with the OpenSim mapping of docs/model.md: phi3 = hip_flexion,
// phi4 = hip_flexion + knee_angle, so th3 = -phi3 = -hip_flexion,
// th4 = phi3 - phi4 = -knee_angle, th5 = -th3 - th4 (foot parallel to the body);
// th1 = th2 = th6 = 0 (the sway of section 4.3 is added later).
struct RecordedJoints {
  std::vector<double> time;                        // recorded time [s]
  std::array<std::vector<double>, kJointCount> q;  // [rad], one entry per sample
};

// stride_scale scales each hip's flexion about its mean over the recording:
// steps that long the robot's flat feet can take (the human rolls onto the
// toes); the knees stay as recorded, so the swing foot's clearance does too.
// 1 is the recording itself, to the bit. Throws InputError if an angle series
// does not have one entry per time, or the scale is not within (0, 1].
RecordedJoints Retarget(const GaitRecording& gait, double stride_scale = 1.0);

enum class TimeScaleMode {
  kFixedPerSample,  // the paper's way: a fixed robot time per recorded sample
  kDriveLimit,      // the fastest time scale whose peak joint speed is within the drives' limit
};

// Default residual target of the smoothing: 0.1 deg RMS, about the noise of
// 60 Hz marker-based inverse kinematics (docs/motion.md, "Smoothing").
inline constexpr double kDefaultSmoothingRms = 0.1 * std::numbers::pi / 180.0;

struct TimeScaleOptions {
  TimeScaleMode mode = TimeScaleMode::kDriveLimit;
  // kFixedPerSample: robot seconds per recorded sample; the paper's 0.08 s
  // (1:4.64 for its 58 Hz recording, 1:4.8 for 60 Hz). Any positive value, so a
  // speed-up (< 1 / sample rate) is possible here.
  double seconds_per_sample = 0.08;
  // kDriveLimit: the largest joint speed [rad/s], normally the robot's
  // drive_speed_limit (200 deg/s in the default robot file). Must be set.
  double speed_limit = 0.0;
  // Residual target [rad] of each joint's smoothing spline (RMS over the
  // samples); 0 interpolates the recorded angles.
  double smoothing_rms = kDefaultSmoothingRms;
  // Raise the target to the recording's noise (RecordingNoise) where that is
  // larger (the CLI's and Python's default, --smoothing auto): a 100 Hz
  // recording with 0.25 deg of jitter left at 0.1 deg keeps enough of it in
  // qdd to shake the ZMP by 15 mm at 30 Hz. Off, smoothing_rms is the target.
  bool smoothing_to_noise = false;
};

// The white noise in a recording's angles [rad]: per joint, the RMS of the
// fourth divided differences over windows of five samples, each scaled to unit
// variance on white noise (on an even grid sqrt(mean(D4^2) / 70), D4 the plain
// fourth difference); over the hip pitch and knee joints (the retargeted ones)
// their RMS. The gait's own part is small at 60-120 Hz. The divided
// differences vanish on cubics at any spacing, so timing jitter is not taken
// for noise (D4 reads 4 ms of jitter at 100 Hz as 0.34 deg: tests/motion).
// 0 without a window of five distinct times.
double RecordingNoise(const RecordedJoints& joints);

struct TimeScale {
  TimeScaleMode mode = TimeScaleMode::kDriveLimit;
  // robot time = factor * (recorded time - recorded t0); > 1 slows down
  double factor = 1.0;
  double seconds_per_sample = 0.0;  // factor / recorded sample rate [s]
  double peak_speed = 0.0;          // largest |qd| over joints and time after scaling [rad/s]
  int peak_joint = -1;              // where: the joint index (JointIndex) ...
  double peak_time = 0.0;           // ... and the robot time [s]
};

// The joint trajectories in robot time: one smoothing spline per joint (the
// zero joints th1, th2, th6 too, as zero).
struct JointTrajectories {
  TimeScale scale;
  std::array<SmoothingSpline, kJointCount> joint;
  // How much the smoothing moved the recorded angles [rad]: max and RMS of
  // |recorded - smoothed| over the samples.
  std::array<double, kJointCount> max_abs_smoothing{}, rms_smoothing{};
  double smoothing_target = 0.0;  // the residual target used [rad]
  double recording_noise = 0.0;   // RecordingNoise of the recording [rad]
  double t_begin = 0.0, t_end = 0.0;  // robot time span [s]; t_begin = 0

  // q, qd, qdd (each kJointCount long) of every joint at robot time t [s, rad,
  // rad/s, rad/s^2]. Outside [t_begin, t_end] each joint continues at its end
  // speed (qdd = 0). No allocation.
  void Evaluate(double t, double* q, double* qd, double* qdd) const noexcept;
};

// Smooths each recorded joint (SmoothingSpline::FitToResidual, in recorded
// time), then picks the time scale:
//  - kFixedPerSample: factor = seconds_per_sample * sample rate, the sample rate
//    being the mean (n - 1) / (t_last - t_first);
//  - kDriveLimit: factor = max(1, peak recorded speed / speed_limit). Only a
//    slow-down: the recording is a human gait the robot imitates, and playing it
//    faster than recorded would raise every inertial force by factor^-2 beyond
//    anything the recording shows; a limit above the recorded peak gives factor 1
//    and peak_speed < speed_limit. (kFixedPerSample allows a speed-up.)
// The peak speed is exact for the splines (SmoothingSpline::MaxAbsSpeed), so
// with kDriveLimit no |qd| anywhere exceeds speed_limit beyond rounding.
// The splines are then carried to robot time with SmoothingSpline::TimeScaled
// (exact, no refit). Throws InputError for: fewer than 4 samples, a joint series
// whose length differs from time, time not strictly increasing, non-finite
// angles, smoothing_rms < 0, and, in the mode used, a non-positive or
// non-finite seconds_per_sample or speed_limit.
JointTrajectories BuildJointTrajectories(const RecordedJoints& joints,
                                         const TimeScaleOptions& options);

}  // namespace bipedgen::runtime
