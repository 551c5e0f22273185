#include <bipedgen/runtime/motion.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::runtime {
namespace {

using model::JointRole;
using model::Side;

constexpr double kDeg = std::numbers::pi / 180.0;

std::string RealMotPath() {
  return std::string(BIPEDGEN_SOURCE_DIR) + "/data/gait/subject01_walk1_ik.mot";
}

const RecordedJoints& RealJoints() {
  static const RecordedJoints joints = Retarget(ReadGait(RealMotPath()));
  return joints;
}

TimeScaleOptions DriveLimit(double limit, double smoothing_rms = kDefaultSmoothingRms) {
  TimeScaleOptions o;
  o.mode = TimeScaleMode::kDriveLimit;
  o.speed_limit = limit;
  o.smoothing_rms = smoothing_rms;
  return o;
}

TimeScaleOptions FixedPerSample(double seconds, double smoothing_rms = kDefaultSmoothingRms) {
  TimeScaleOptions o;
  o.mode = TimeScaleMode::kFixedPerSample;
  o.seconds_per_sample = seconds;
  o.smoothing_rms = smoothing_rms;
  return o;
}

// The largest |qd| over all joints on a grid of `per_interval` points per
// robot-time sample interval, knots included.
double DenseMaxSpeed(const JointTrajectories& traj, int samples, int per_interval) {
  double peak = 0.0;
  std::vector<double> q(kJointCount), qd(kJointCount), qdd(kJointCount);
  const int steps = (samples - 1) * per_interval;
  for (int k = 0; k <= steps; ++k) {
    const double t = traj.t_begin + (traj.t_end - traj.t_begin) * k / steps;
    traj.Evaluate(t, q.data(), qd.data(), qdd.data());
    for (double v : qd) peak = std::max(peak, std::abs(v));
  }
  return peak;
}

TEST(MotionTest, JointIndexFollowsTheLayout) {
  EXPECT_EQ(JointIndex(Side::kLeft, JointRole::kHipYaw), 0);
  EXPECT_EQ(JointIndex(Side::kLeft, JointRole::kKnee), 3);
  EXPECT_EQ(JointIndex(Side::kLeft, JointRole::kAnkleRoll), 5);
  EXPECT_EQ(JointIndex(Side::kRight, JointRole::kHipYaw), 6);
  EXPECT_EQ(JointIndex(Side::kRight, JointRole::kAnklePitch), 10);
}

// Values typed from data/gait/subject01_walk1_ik.mot (degrees): rows 1, 101 and
// 211 of hip_flexion_r, knee_angle_r, hip_flexion_l, knee_angle_l.
TEST(MotionTest, RetargetAppliesEquationOneToTheRealRecording) {
  struct Row {
    int index;
    double time, hip_r, knee_r, hip_l, knee_l;
  };
  const Row rows[] = {
      {0, 0.5, 19.18693645, -19.85408256, -14.47826053, -2.47813691},
      {100, 2.16666667, 2.17873800, -15.46903780, 13.92771149, -69.71507817},
      {210, 4.0, 12.76373951, -69.16987050, 0.22072200, -12.83414764},
  };
  const RecordedJoints& j = RealJoints();
  ASSERT_EQ(j.time.size(), 211u);
  for (const auto& q : j.q) ASSERT_EQ(q.size(), 211u);
  for (const Row& r : rows) {
    SCOPED_TRACE(r.index);
    EXPECT_NEAR(j.time[r.index], r.time, 1e-8);
    const double th3l = j.q[JointIndex(Side::kLeft, JointRole::kHipPitch)][r.index];
    const double th4l = j.q[JointIndex(Side::kLeft, JointRole::kKnee)][r.index];
    const double th5l = j.q[JointIndex(Side::kLeft, JointRole::kAnklePitch)][r.index];
    const double th3r = j.q[JointIndex(Side::kRight, JointRole::kHipPitch)][r.index];
    const double th4r = j.q[JointIndex(Side::kRight, JointRole::kKnee)][r.index];
    const double th5r = j.q[JointIndex(Side::kRight, JointRole::kAnklePitch)][r.index];
    EXPECT_NEAR(th3l, -r.hip_l * kDeg, 1e-12);
    EXPECT_NEAR(th4l, -r.knee_l * kDeg, 1e-12);
    EXPECT_NEAR(th5l, -th3l - th4l, 1e-15);
    EXPECT_NEAR(th5l, (r.hip_l + r.knee_l) * kDeg, 1e-12);
    EXPECT_NEAR(th3r, -r.hip_r * kDeg, 1e-12);
    EXPECT_NEAR(th4r, -r.knee_r * kDeg, 1e-12);
    EXPECT_NEAR(th5r, -th3r - th4r, 1e-15);
  }
  for (const Side side : {Side::kLeft, Side::kRight}) {
    for (const JointRole role : {JointRole::kHipYaw, JointRole::kHipRoll, JointRole::kAnkleRoll}) {
      const auto& q = j.q[JointIndex(side, role)];
      EXPECT_TRUE(std::all_of(q.begin(), q.end(), [](double v) { return v == 0.0; }));
    }
  }
  // The knee only flexes: th4 = -knee_angle >= 0 up to OpenSim's ~1 deg.
  for (double v : j.q[JointIndex(Side::kRight, JointRole::kKnee)]) EXPECT_GT(v, -1.1 * kDeg);
}

TEST(MotionTest, RetargetRejectsInconsistentRecording) {
  GaitRecording g;
  g.time = {0.0, 0.1, 0.2, 0.3};
  g.hip_flexion_left = g.hip_flexion_right = g.knee_angle_left = {0.0, 0.0, 0.0, 0.0};
  g.knee_angle_right = {0.0, 0.0, 0.0};
  EXPECT_THROW((void)Retarget(g), InputError);
}

// The stride scale shrinks each hip's flexion about its mean and leaves the
// knees as recorded; 1 is the recording to the bit; outside (0, 1] is refused.
TEST(MotionTest, StrideScaleShrinksTheHipsAboutTheirMean) {
  const GaitRecording g = ReadGait(RealMotPath());
  const RecordedJoints one = Retarget(g, 1.0), half = Retarget(g, 0.5);
  for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(one.q[j], RealJoints().q[j]) << "joint " << j;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const auto& hip = side == Side::kLeft ? g.hip_flexion_left : g.hip_flexion_right;
    double mean = 0;
    for (const double h : hip) mean += h / hip.size();
    const int th3 = JointIndex(side, model::JointRole::kHipPitch), th4 = JointIndex(side, model::JointRole::kKnee);
    for (std::size_t i = 0; i < hip.size(); ++i) {
      EXPECT_NEAR(-half.q[th3][i], mean + 0.5 * (hip[i] - mean), 1e-15) << i;
      EXPECT_NEAR(half.q[th4][i], one.q[th4][i], 1e-15) << i;  // the knee as recorded
    }
  }
  for (const double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    try {
      (void)Retarget(g, bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.parts().what, "invalid stride scale");
    }
  }
}

// The paper's scale: 0.08 s per recorded sample, here 0.08 * 60 Hz = 4.8.
TEST(MotionTest, FixedPerSampleGivesThePapersFactor) {
  const JointTrajectories traj = BuildJointTrajectories(RealJoints(), FixedPerSample(0.08));
  EXPECT_EQ(traj.scale.mode, TimeScaleMode::kFixedPerSample);
  EXPECT_NEAR(traj.scale.factor, 4.8, 1e-12);
  EXPECT_NEAR(traj.scale.seconds_per_sample, 0.08, 1e-15);
  EXPECT_EQ(traj.t_begin, 0.0);
  EXPECT_NEAR(traj.t_end, 4.8 * 3.5, 1e-10);
  // Speeds are divided by the factor: compare with the trajectory at factor 1.
  const JointTrajectories unit = BuildJointTrajectories(RealJoints(), FixedPerSample(1.0 / 60.0));
  EXPECT_NEAR(unit.scale.factor, 1.0, 1e-12);
  EXPECT_NEAR(traj.scale.peak_speed, unit.scale.peak_speed / 4.8, 1e-12);
  EXPECT_EQ(traj.scale.peak_joint, unit.scale.peak_joint);
  EXPECT_NEAR(traj.scale.peak_time, 4.8 * unit.scale.peak_time, 1e-9);
  EXPECT_LE(DenseMaxSpeed(traj, 211, 20), traj.scale.peak_speed * (1.0 + 1e-12));
}

TEST(MotionTest, DriveLimitPutsThePeakSpeedOnTheLimit) {
  const model::RobotModel robot =
      model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/trojnacki2011.urdf");
  const double limit = robot.drive_speed_limit;
  ASSERT_NEAR(limit, 200.0 * kDeg, 1e-12);
  for (double smoothing : {0.0, kDefaultSmoothingRms}) {
    SCOPED_TRACE(smoothing);
    const JointTrajectories traj =
        BuildJointTrajectories(RealJoints(), DriveLimit(limit, smoothing));
    EXPECT_EQ(traj.scale.mode, TimeScaleMode::kDriveLimit);
    EXPECT_GT(traj.scale.factor, 1.0);
    EXPECT_NEAR(traj.scale.peak_speed, limit, 1e-9 * limit);
    EXPECT_NEAR(traj.scale.seconds_per_sample, traj.scale.factor / 60.0, 1e-12);
    // The peak is a knee's, and it is where the trajectory says.
    const int knee_l = JointIndex(Side::kLeft, JointRole::kKnee);
    const int knee_r = JointIndex(Side::kRight, JointRole::kKnee);
    EXPECT_TRUE(traj.scale.peak_joint == knee_l || traj.scale.peak_joint == knee_r);
    const SmoothingSpline::Value v =
        traj.joint[traj.scale.peak_joint].Evaluate(traj.scale.peak_time);
    EXPECT_NEAR(std::abs(v.qd), limit, 1e-9 * limit);
    // No sampled speed anywhere exceeds the limit (the peak is exact, not sampled).
    const double dense = DenseMaxSpeed(traj, 211, 50);
    EXPECT_LE(dense, limit * (1.0 + 1e-12));
    EXPECT_GT(dense, limit * (1.0 - 1e-4));
  }
}

// Documented choice: kDriveLimit only slows down. A limit above the recorded
// peak keeps the recorded pace (factor 1) and the peak stays below the limit.
TEST(MotionTest, DriveLimitAboveTheRecordedPeakKeepsTheRecordedPace) {
  const JointTrajectories recorded =
      BuildJointTrajectories(RealJoints(), FixedPerSample(1.0 / 60.0));
  const double limit = 2.0 * recorded.scale.peak_speed;
  const JointTrajectories traj = BuildJointTrajectories(RealJoints(), DriveLimit(limit));
  EXPECT_EQ(traj.scale.factor, 1.0);
  EXPECT_NEAR(traj.scale.seconds_per_sample, 1.0 / 60.0, 1e-15);
  EXPECT_NEAR(traj.scale.peak_speed, recorded.scale.peak_speed, 1e-12);
  EXPECT_LT(traj.scale.peak_speed, limit);
  EXPECT_NEAR(traj.t_end, 3.5, 1e-12);
}

// Robot time maps to recorded time by t_robot = factor * (t_rec - t0), and
// without smoothing the trajectory passes through every recorded angle.
TEST(MotionTest, TrajectoryInterpolatesTheRecordingInRobotTime) {
  const RecordedJoints& rec = RealJoints();
  const JointTrajectories traj = BuildJointTrajectories(rec, FixedPerSample(0.08, 0.0));
  std::vector<double> q(kJointCount), qd(kJointCount), qdd(kJointCount);
  for (std::size_t i = 0; i < rec.time.size(); i += 7) {
    traj.Evaluate(4.8 * (rec.time[i] - rec.time.front()), q.data(), qd.data(), qdd.data());
    for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR(q[j], rec.q[j][i], 1e-12) << j << " " << i;
  }
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(traj.max_abs_smoothing[j], 0.0);
    EXPECT_EQ(traj.rms_smoothing[j], 0.0);
  }
}

TEST(MotionTest, DefaultSmoothingMovesThePitchJointsByTheTargetAndLeavesZerosZero) {
  const JointTrajectories traj = BuildJointTrajectories(RealJoints(), DriveLimit(200.0 * kDeg));
  std::vector<double> q(kJointCount), qd(kJointCount), qdd(kJointCount);
  traj.Evaluate(0.37 * traj.t_end, q.data(), qd.data(), qdd.data());
  for (const Side side : {Side::kLeft, Side::kRight}) {
    for (const JointRole role : {JointRole::kHipPitch, JointRole::kKnee, JointRole::kAnklePitch}) {
      const int j = JointIndex(side, role);
      // th5 is not smoothed on its own: it is -th3 - th4 (eq. 1), within the target.
      if (role == JointRole::kAnklePitch) {
        EXPECT_LE(traj.rms_smoothing[j], 2.0 * kDefaultSmoothingRms) << j;
      } else {
        EXPECT_NEAR(traj.rms_smoothing[j], kDefaultSmoothingRms, 1e-3 * kDefaultSmoothingRms) << j;
      }
      EXPECT_GT(traj.max_abs_smoothing[j], traj.rms_smoothing[j]) << j;
      EXPECT_LT(traj.max_abs_smoothing[j], 1.0 * kDeg) << j;
    }
    // The feet stay parallel to the body at every time, between the samples too.
    const int th3 = JointIndex(side, JointRole::kHipPitch), th4 = JointIndex(side, JointRole::kKnee);
    const int th5 = JointIndex(side, JointRole::kAnklePitch);
    for (double t = 0.0; t <= traj.t_end; t += 0.0137) {
      std::vector<double> a(kJointCount), ad(kJointCount), add(kJointCount);
      traj.Evaluate(t, a.data(), ad.data(), add.data());
      EXPECT_NEAR(a[th3] + a[th4] + a[th5], 0.0, 1e-15);
      EXPECT_NEAR(ad[th3] + ad[th4] + ad[th5], 0.0, 1e-12);
      EXPECT_NEAR(add[th3] + add[th4] + add[th5], 0.0, 1e-9);
    }
    for (const JointRole role : {JointRole::kHipYaw, JointRole::kHipRoll, JointRole::kAnkleRoll}) {
      const int j = JointIndex(side, role);
      EXPECT_EQ(traj.rms_smoothing[j], 0.0) << j;
      EXPECT_EQ(q[j], 0.0);
      EXPECT_EQ(qd[j], 0.0);
      EXPECT_EQ(qdd[j], 0.0);
    }
  }
}

// A gait-like recording at 100 Hz (harmonics of a 1 Hz stride on the hips
// and knees), with white noise of `sigma` [rad] on those joints (seeded), its
// sample times moved by up to `jitter` [s] either way (uniform, seeded).
RecordedJoints NoisyRecording(double sigma, double jitter = 0.0) {
  RecordedJoints r;
  const int n = 500;
  std::mt19937 clock(7);
  std::uniform_real_distribution<double> late(-jitter, jitter);
  for (int i = 0; i < n; ++i) r.time.push_back(0.01 * i + (jitter > 0.0 ? late(clock) : 0.0));
  for (auto& q : r.q) q.assign(n, 0.0);
  std::mt19937 rng(20261224);
  std::normal_distribution<double> noise(0.0, sigma);
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const double shift = side == Side::kLeft ? 0.0 : std::numbers::pi;
    const int th3 = JointIndex(side, JointRole::kHipPitch), th4 = JointIndex(side, JointRole::kKnee);
    const int th5 = JointIndex(side, JointRole::kAnklePitch);
    for (int i = 0; i < n; ++i) {
      const double w = 2.0 * std::numbers::pi * r.time[i] + shift;
      r.q[th3][i] = (5.0 + 25.0 * std::sin(w) + 4.0 * std::sin(2.0 * w)) * kDeg + noise(rng);
      r.q[th4][i] = (-30.0 + 28.0 * std::cos(w) - 8.0 * std::sin(3.0 * w)) * kDeg + noise(rng);
      r.q[th5][i] = -r.q[th3][i] - r.q[th4][i];
    }
  }
  return r;
}

TEST(MotionTest, RecordingNoiseFindsTheWhiteNoiseOfTheAngles) {
  EXPECT_LT(RecordingNoise(NoisyRecording(0.0)), 0.01 * kDeg);  // the gait's own fourth difference
  for (const double sigma : {0.1 * kDeg, 0.3 * kDeg, 1.0 * kDeg})
    EXPECT_NEAR(RecordingNoise(NoisyRecording(sigma)), sigma, 0.05 * sigma) << sigma / kDeg << " deg";
  // The default recording is within the default target (docs/motion.md: 0.094 deg).
  EXPECT_NEAR(RecordingNoise(RealJoints()), 0.094 * kDeg, 0.001 * kDeg);
  RecordedJoints short_one = NoisyRecording(0.3 * kDeg);
  short_one.time.resize(4);
  for (auto& q : short_one.q) q.resize(4);
  EXPECT_EQ(RecordingNoise(short_one), 0.0);
}

// Unevenly sampled (times off by up to 4 ms at 100 Hz, a recorder's jitter):
// the divided differences find the noise as on the even grid, where the plain
// fourth difference (1, -4, 6, -4, 1) / sqrt(70), the estimate before, takes
// the jitter for noise.
TEST(MotionTest, RecordingNoiseFindsTheNoiseOfAnUnevenlySampledRecording) {
  const auto plain = [](const RecordedJoints& r) {
    double sum = 0.0;
    for (const Side side : {Side::kLeft, Side::kRight})
      for (const JointRole role : {JointRole::kHipPitch, JointRole::kKnee}) {
        const std::vector<double>& y = r.q[JointIndex(side, role)];
        double squares = 0.0;
        for (std::size_t i = 0; i + 4 < y.size(); ++i) {
          const double d = y[i] - 4.0 * y[i + 1] + 6.0 * y[i + 2] - 4.0 * y[i + 3] + y[i + 4];
          squares += d * d / 70.0;
        }
        sum += squares / static_cast<double>(y.size() - 4) / 4.0;
      }
    return std::sqrt(sum);
  };
  // Without noise: the jitter alone reads as 0.34 deg of noise to the plain difference.
  const RecordedJoints clean = NoisyRecording(0.0, 0.004);
  EXPECT_LT(RecordingNoise(clean), 0.01 * kDeg);
  EXPECT_GT(plain(clean), 0.3 * kDeg);
  for (const double sigma : {0.1 * kDeg, 0.3 * kDeg}) {
    const RecordedJoints r = NoisyRecording(sigma, 0.004);
    EXPECT_NEAR(RecordingNoise(r), sigma, 0.05 * sigma) << sigma / kDeg << " deg";
    EXPECT_GT(plain(r), sigma + 0.1 * kDeg) << sigma / kDeg << " deg";
    // On the even grid the two are one estimate.
    EXPECT_NEAR(plain(NoisyRecording(sigma)), RecordingNoise(NoisyRecording(sigma)), 1e-12 * sigma);
  }
  // Repeated times give no difference, not a NaN.
  RecordedJoints still = NoisyRecording(0.3 * kDeg);
  std::fill(still.time.begin(), still.time.end(), 1.0);
  EXPECT_EQ(RecordingNoise(still), 0.0);
}

// With smoothing_to_noise the target is the noise where the noise is larger,
// and then the accelerations are closer to the clean gait's than at 0.1 deg.
TEST(MotionTest, SmoothingToNoiseRaisesTheTargetToANoisyRecordingsNoise) {
  const RecordedJoints clean = NoisyRecording(0.0), noisy = NoisyRecording(0.3 * kDeg);
  TimeScaleOptions to_noise = FixedPerSample(0.01);
  to_noise.smoothing_to_noise = true;
  const JointTrajectories raised = BuildJointTrajectories(noisy, to_noise);
  const JointTrajectories fixed = BuildJointTrajectories(noisy, FixedPerSample(0.01));
  const JointTrajectories truth = BuildJointTrajectories(clean, FixedPerSample(0.01, 0.0));
  EXPECT_EQ(raised.recording_noise, RecordingNoise(noisy));
  EXPECT_EQ(raised.smoothing_target, raised.recording_noise);
  EXPECT_EQ(fixed.smoothing_target, kDefaultSmoothingRms);
  const int th3 = JointIndex(Side::kLeft, JointRole::kHipPitch);
  EXPECT_NEAR(raised.rms_smoothing[th3], raised.smoothing_target, 1e-3 * raised.smoothing_target);

  double err_raised = 0.0, err_fixed = 0.0;
  std::vector<double> q(kJointCount), qd(kJointCount), a(kJointCount), b(kJointCount), c(kJointCount);
  for (int i = 20; i < 480; ++i) {
    const double t = 0.01 * i;
    raised.Evaluate(t, q.data(), qd.data(), a.data());
    fixed.Evaluate(t, q.data(), qd.data(), b.data());
    truth.Evaluate(t, q.data(), qd.data(), c.data());
    err_raised += (a[th3] - c[th3]) * (a[th3] - c[th3]);
    err_fixed += (b[th3] - c[th3]) * (b[th3] - c[th3]);
  }
  EXPECT_LT(err_raised, 0.5 * err_fixed);

  // A recording within the default target is smoothed exactly as without the raise.
  TimeScaleOptions real = DriveLimit(200.0 * kDeg);
  const JointTrajectories plain = BuildJointTrajectories(RealJoints(), real);
  real.smoothing_to_noise = true;
  const JointTrajectories auto_real = BuildJointTrajectories(RealJoints(), real);
  EXPECT_EQ(auto_real.smoothing_target, kDefaultSmoothingRms);
  EXPECT_EQ(auto_real.rms_smoothing, plain.rms_smoothing);
  EXPECT_EQ(auto_real.scale.factor, plain.scale.factor);
}

// The robot-time derivatives are the recorded-time ones divided by factor and
// factor^2, checked against central differences of Evaluate.
TEST(MotionTest, EvaluateDerivativesAgreeWithCentralDifferences) {
  const JointTrajectories traj = BuildJointTrajectories(RealJoints(), DriveLimit(200.0 * kDeg));
  std::vector<double> q(kJointCount), qd(kJointCount), qdd(kJointCount);
  std::vector<double> q_lo(kJointCount), qd_lo(kJointCount), q_hi(kJointCount), qd_hi(kJointCount),
      scratch(kJointCount);
  const double step = 1e-6;
  for (double frac : {0.1234, 0.4321, 0.777}) {
    const double t = frac * traj.t_end;
    traj.Evaluate(t, q.data(), qd.data(), qdd.data());
    traj.Evaluate(t - step, q_lo.data(), qd_lo.data(), scratch.data());
    traj.Evaluate(t + step, q_hi.data(), qd_hi.data(), scratch.data());
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_NEAR(qd[j], (q_hi[j] - q_lo[j]) / (2.0 * step), 1e-6 * (1.0 + std::abs(qd[j])));
      EXPECT_NEAR(qdd[j], (qd_hi[j] - qd_lo[j]) / (2.0 * step), 1e-5 * (1.0 + std::abs(qdd[j])));
    }
  }
}

// The numbers docs/motion.md quotes, so the prose cannot drift from the code.
TEST(MotionTest, DocumentedNumbersOfTheRealRecording) {
  const int knee_l = JointIndex(Side::kLeft, JointRole::kKnee);
  const JointTrajectories raw =
      BuildJointTrajectories(RealJoints(), FixedPerSample(1.0 / 60.0, 0.0));
  EXPECT_EQ(raw.scale.peak_joint, knee_l);
  EXPECT_NEAR(raw.scale.peak_speed / kDeg, 421.9, 0.05);
  const JointTrajectories rec = BuildJointTrajectories(RealJoints(), FixedPerSample(1.0 / 60.0));
  EXPECT_EQ(rec.scale.peak_joint, knee_l);
  EXPECT_NEAR(rec.scale.peak_speed / kDeg, 406.4, 0.05);
  const JointTrajectories paper = BuildJointTrajectories(RealJoints(), FixedPerSample(0.08));
  EXPECT_NEAR(paper.scale.peak_speed / kDeg, 84.66, 0.005);
  const JointTrajectories drive = BuildJointTrajectories(RealJoints(), DriveLimit(200.0 * kDeg));
  EXPECT_NEAR(drive.scale.factor, 2.0318, 5e-5);
}

TEST(MotionTest, RejectsBadOptionsAndInput) {
  const RecordedJoints& rec = RealJoints();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)BuildJointTrajectories(rec, DriveLimit(0.0)), InputError);
  EXPECT_THROW((void)BuildJointTrajectories(rec, DriveLimit(-1.0)), InputError);
  EXPECT_THROW((void)BuildJointTrajectories(rec, DriveLimit(nan)), InputError);
  EXPECT_THROW((void)BuildJointTrajectories(rec, TimeScaleOptions{}), InputError);  // limit unset
  EXPECT_THROW((void)BuildJointTrajectories(rec, FixedPerSample(0.0)), InputError);
  EXPECT_THROW((void)BuildJointTrajectories(rec, FixedPerSample(-0.08)), InputError);
  EXPECT_THROW((void)BuildJointTrajectories(rec, DriveLimit(1.0, -0.001)), InputError);
  EXPECT_THROW((void)BuildJointTrajectories(rec, DriveLimit(1.0, nan)), InputError);
  // Each mode reads only its own field.
  EXPECT_NO_THROW((void)BuildJointTrajectories(rec, FixedPerSample(0.08)));
  TimeScaleOptions drive = DriveLimit(1.0);
  drive.seconds_per_sample = -1.0;
  EXPECT_NO_THROW((void)BuildJointTrajectories(rec, drive));

  RecordedJoints bad = rec;
  bad.q[4].pop_back();
  try {
    (void)BuildJointTrajectories(bad, DriveLimit(1.0));
    ADD_FAILURE() << "no InputError for a short joint series";
  } catch (const InputError& e) {
    EXPECT_NE(e.parts().where.find("joint 4"), std::string::npos) << e.what();
  }
  RecordedJoints few;
  few.time = {0.0, 0.1, 0.2};
  for (auto& q : few.q) q = {0.0, 0.0, 0.0};
  EXPECT_THROW((void)BuildJointTrajectories(few, DriveLimit(1.0)), InputError);
  RecordedJoints unsorted = rec;
  std::swap(unsorted.time[3], unsorted.time[4]);
  EXPECT_THROW((void)BuildJointTrajectories(unsorted, DriveLimit(1.0)), InputError);
}

}  // namespace
}  // namespace bipedgen::runtime
