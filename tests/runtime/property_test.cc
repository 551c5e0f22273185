// Property tests of the runtime with seeded random inputs: perturbed walks
// plan and analyse to finite numbers; corrupted recordings, options, event
// lists and gait files give an InputError that names what, where, what was
// expected and what was found; the phases, the sway and the support margin
// keep their defining properties for any input; the controller's tick flags
// every non-finite input. Deterministic (fixed seeds), about a second.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/controller.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/phases.h>
#include <bipedgen/runtime/sensitivity.h>
#include <bipedgen/runtime/smoothing_spline.h>
#include <bipedgen/runtime/sway.h>

namespace bipedgen::runtime {
namespace {

namespace fs = std::filesystem;
using model::Side;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;

std::string Source(const std::string& rel) { return std::string(BIPEDGEN_SOURCE_DIR) + "/" + rel; }

const model::RobotModel& Robot() {
  static const model::RobotModel robot = model::LoadRobot(Source("robots/trojnacki2011.urdf"));
  return robot;
}

const GaitRecording& Walk() {
  static const GaitRecording gait = ReadGait(Source("data/gait/subject01_walk1_ik.mot"));
  return gait;
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int UniformInt(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

std::vector<double> GaitRecording::*const kSeries[] = {
    &GaitRecording::hip_flexion_left, &GaitRecording::hip_flexion_right, &GaitRecording::knee_angle_left,
    &GaitRecording::knee_angle_right};
const char* const kSeriesNames[] = {"hip_flexion_left", "hip_flexion_right", "knee_angle_left", "knee_angle_right"};

// Every part of the message is there: what, where, expected and got.
void ExpectComplete(const InputError& e) {
  EXPECT_FALSE(e.parts().what.empty()) << e.what();
  EXPECT_FALSE(e.parts().where.empty()) << e.what();
  EXPECT_FALSE(e.parts().expected.empty()) << e.what();
  EXPECT_FALSE(e.parts().got.empty()) << e.what();
}

// Runs f; it must throw an InputError (nothing else), complete, whose what
// starts with `what` and whose where contains `where`.
void ExpectInputError(const std::function<void()>& f, const std::string& what, const std::string& where,
                      const std::string& context) {
  try {
    f();
    ADD_FAILURE() << context << ": no error, expected \"" << what << "\"";
  } catch (const InputError& e) {
    ExpectComplete(e);
    EXPECT_EQ(e.parts().what.rfind(what, 0), 0u) << context << ": " << e.what();
    EXPECT_NE(e.parts().where.find(where), std::string::npos) << context << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << context << ": not an InputError: " << e.what();
  }
}

bool Finite(const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
bool Finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

bool AllFinite(const SampleResult& r) {
  bool ok = std::isfinite(r.t) && std::isfinite(r.margin) && std::isfinite(r.margin_lateral) &&
            std::isfinite(r.margin_sagittal) && std::isfinite(r.force_residual) && Finite(r.zmp5) && Finite(r.zmp6) &&
            Finite(r.cg) && Finite(r.v_cg) && Finite(r.a_cg) && Finite(r.O_R) && Finite(r.O_cg) && Finite(r.O_zmp5) &&
            Finite(r.O_zmp6);
  for (int j = 0; j < 2; ++j) {
    ok = ok && Finite(r.F[j]) && Finite(r.S[j]) && Finite(r.O_F[j]) && Finite(r.reaction[j]) &&
         Finite(r.contact_point[j]) && std::isfinite(r.reaction_moment_x[j]) && std::isfinite(r.reaction_moment_y[j]) &&
         std::isfinite(r.spring[j]) && std::isfinite(r.mu[j]);
    for (const Point3& p : r.skeleton[j]) ok = ok && Finite(p);
  }
  for (int j = 0; j < kJointCount; ++j)
    ok = ok && std::isfinite(r.q[j]) && std::isfinite(r.qd[j]) && std::isfinite(r.qdd[j]);
  return ok;
}

// --- random walks -------------------------------------------------------------------

// The recording, cropped, with its own sample rate, jittered sample times, a
// time offset, each angle series scaled, offset and noisy.
GaitRecording PerturbedWalk(std::mt19937_64& rng) {
  const GaitRecording& w = Walk();
  const int first = UniformInt(rng, 0, 30), last = UniformInt(rng, w.size() - 31, w.size() - 1);
  const double dt = Uniform(rng, 0.5, 2.0) / w.sample_rate_hz, t0 = Uniform(rng, -10.0, 10.0);
  const double jitter = Uniform(rng, 0.0, 0.3);
  const double noise = std::array{0.0, 0.1, 0.3}[UniformInt(rng, 0, 2)] * kDeg;
  std::normal_distribution<double> gauss(0.0, 1.0);
  GaitRecording g;
  g.source = "perturbed walk";
  for (int i = first; i <= last; ++i) g.time.push_back(t0 + dt * (i - first + jitter * Uniform(rng, -0.5, 0.5)));
  for (auto series : kSeries) {
    const double scale = Uniform(rng, 0.85, 1.15), offset = Uniform(rng, -2.0, 2.0) * kDeg;
    for (int i = first; i <= last; ++i) (g.*series).push_back(scale * (w.*series)[i] + offset + noise * gauss(rng));
  }
  g.sample_rate_hz = (g.size() - 1) / g.duration();
  return g;
}

TEST(RandomWalks, PlanAnalyzeAndSensitivitiesAreFinite) {
  std::mt19937_64 rng(20110613);
  constexpr int kWalks = 60;
  int planned = 0, refused = 0, out_of_domain = 0, samples = 0;
  for (int k = 0; k < kWalks; ++k) {
    const GaitRecording g = PerturbedWalk(rng);
    PlanOptions options;
    if (UniformInt(rng, 0, 1)) {
      options.time_scale.mode = TimeScaleMode::kFixedPerSample;
      options.time_scale.seconds_per_sample = Uniform(rng, 1.0, 5.0) / g.sample_rate_hz;  // a slow-down
    }
    options.time_scale.smoothing_rms = std::array{0.0, 0.05, 0.1, 0.3}[UniformInt(rng, 0, 3)] * kDeg;
    options.oversample = UniformInt(rng, 1, 3);
    const std::string context = "walk " + std::to_string(k);
    GaitPlan plan;
    try {
      plan = PlanGait(Robot(), g, options);
    } catch (const InputError& e) {
      // Cropping can leave too few steps: refused, and said so completely.
      ++refused;
      ExpectComplete(e);
      continue;
    }
    ++planned;
    ASSERT_GE(plan.t.size(), 2u);
    EXPECT_EQ(plan.t.front(), 0.0) << context;
    EXPECT_NEAR(plan.t.back(), plan.joints.t_end, 1e-9 * plan.joints.t_end) << context;
    for (std::size_t i = 1; i < plan.t.size(); ++i) ASSERT_GT(plan.t[i], plan.t[i - 1]) << context;

    SwayParameters sway;
    const bool per_step = UniformInt(rng, 0, 1);
    sway.amplitude.assign(per_step ? plan.sway.num_events() : 1, 0.0);
    for (double& a : sway.amplitude) a = Uniform(rng, 0.0, 0.3);
    sway.phase = Uniform(rng, -std::numbers::pi, std::numbers::pi);
    const ZmpForm form = UniformInt(rng, 0, 1) ? ZmpForm::kCgOnly : ZmpForm::kPointMasses;
    Workspace ws(plan);
    Analyze(plan, sway, form, ws);
    for (const SampleResult& r : ws.samples) {
      ++samples;
      out_of_domain += r.in_domain ? 0 : 1;
      ASSERT_TRUE(AllFinite(r)) << context << ": a non-finite output at t = " << r.t;
      // Eq. (7): the reported reactions carry the CG's acceleration.
      EXPECT_LT(r.force_residual, 1e-9) << context << ", t = " << r.t;
      // th6 = -th2 and th2L = th2R (eq. 3) on top of the recorded zeros.
      EXPECT_EQ(r.q[5], -r.q[1]);
      EXPECT_EQ(r.q[7], r.q[1]);
    }

    // The sensitivities are finite and agree with central differences of the
    // analysis in the first amplitude.
    SensitivityWorkspace sens(plan);
    AnalyzeSensitivity(plan, sway, form, sens);
    SwayParameters up = sway, down = sway;
    const double h = 1e-6;
    up.amplitude[0] += h;
    down.amplitude[0] -= h;
    Workspace wu(plan), wd(plan);
    Analyze(plan, up, form, wu);
    Analyze(plan, down, form, wd);
    for (std::size_t i = 0; i < plan.t.size(); ++i) {
      const SwaySample& s = sens.samples[i];
      ASSERT_TRUE(Finite(s.zmp) && Finite(s.sole[0]) && Finite(s.sole[1])) << context;
      for (int p = 0; p < s.n_nonzero; ++p) {
        ASSERT_TRUE(Finite(s.d_zmp[p]) && Finite(s.d_sole[p][0]) && Finite(s.d_sole[p][1])) << context;
        if (s.param[p] != 0) continue;
        const Vec2 zu = form == ZmpForm::kCgOnly ? wu.samples[i].zmp6 : wu.samples[i].zmp5;
        const Vec2 zd = form == ZmpForm::kCgOnly ? wd.samples[i].zmp6 : wd.samples[i].zmp5;
        const double fd = (zu.y - zd.y) / (2 * h);
        EXPECT_NEAR(s.d_zmp[p].y, fd, 1e-5 * (1.0 + std::abs(fd))) << context << ", t = " << plan.t[i];
      }
    }
  }
  std::printf("[ property ] %d random walks: %d planned (%d samples, %d outside the kernels' domain), %d refused\n",
              kWalks, planned, samples, out_of_domain, refused);
  EXPECT_GE(planned, kWalks * 3 / 4) << "the perturbations are too strong to test the analysis";
}

// --- corrupted recordings and options -------------------------------------------------

TEST(RandomInvalidInputs, RecordingsAndOptionsThrowInputErrorsSayingWhere) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 200; ++k) {
    GaitRecording g = Walk();
    PlanOptions options;
    const int n = g.size(), i = UniformInt(rng, 1, n - 1), s = UniformInt(rng, 0, 3);
    const std::string context = "case " + std::to_string(k);
    std::string what, where;
    switch (UniformInt(rng, 0, 8)) {
      case 0: {  // a dropout in an angle series: the first joint it reaches is named
        (g.*kSeries[s])[i] = UniformInt(rng, 0, 1) ? kNan : -kInf;
        // A hip reaches th3 first (th3 = -hip), a knee th4 (th4 = -knee).
        const char* const joints[] = {"2 (thL3)", "8 (thR3)", "3 (thL4)", "9 (thR4)"};
        what = "non-finite joint angle";
        where = std::string("joint ") + joints[s] + ", sample " + std::to_string(i);
        break;
      }
      case 1:  // a dropout in the time
        g.time[i] = kNan;
        what = "non-finite time", where = "sample " + std::to_string(i);
        break;
      case 2:  // a repeated or earlier time
        g.time[i] = g.time[i - 1] - Uniform(rng, 0.0, 0.01) * UniformInt(rng, 0, 1);
        what = "time not strictly increasing", where = "sample " + std::to_string(i);
        break;
      case 3:  // one series longer or shorter than the times
        if (UniformInt(rng, 0, 1)) (g.*kSeries[s]).pop_back();
        else (g.*kSeries[s]).push_back(0.0);
        what = "angle series length differs from the time series", where = kSeriesNames[s];
        break;
      case 4: {  // fewer than 4 samples
        const int m = UniformInt(rng, 0, 3);
        g.time.resize(m);
        for (auto series : kSeries) (g.*series).resize(m);
        what = "too few points", where = "SmoothingSpline";
        break;
      }
      case 5:
        options.oversample = std::array{0, -1, std::numeric_limits<int>::min()}[UniformInt(rng, 0, 2)];
        what = "invalid oversampling", where = "analysis options";
        break;
      case 6:
        options.time_scale.mode = TimeScaleMode::kFixedPerSample;
        options.time_scale.seconds_per_sample = std::array{0.0, -0.08, kNan, kInf}[UniformInt(rng, 0, 3)];
        what = "invalid seconds_per_sample", where = "BuildJointTrajectories";
        break;
      case 7:
        options.time_scale.smoothing_rms = std::array{-1e-3, kNan, kInf}[UniformInt(rng, 0, 2)];
        what = "invalid smoothing target", where = "BuildJointTrajectories";
        break;
      case 8:  // 0 and negative mean "the robot's"; these do not
        options.time_scale.speed_limit = std::array{kNan, kInf}[UniformInt(rng, 0, 1)];
        what = "invalid speed_limit", where = "BuildJointTrajectories";
        break;
    }
    ExpectInputError([&] { (void)PlanGait(Robot(), g, options); }, what, where, context);
  }
}

// --- phases -----------------------------------------------------------------------------

// Random heights: the difference z_FL - z_FR follows random segments, each
// either a flat stretch or a ramp, so the support and contacts change at
// random; the common height varies too (DetectPhases must not see it).
struct RandomHeights {
  std::vector<double> t, zL, zR;
};
RandomHeights MakeHeights(std::mt19937_64& rng) {
  RandomHeights h;
  const int n = UniformInt(rng, 5, 120);
  double d = Uniform(rng, -0.04, 0.04), slope = 0.0;
  for (int i = 0; i < n; ++i) {
    if (UniformInt(rng, 0, 5) == 0) slope = UniformInt(rng, 0, 2) ? Uniform(rng, -0.01, 0.01) : 0.0;
    d = std::clamp(d + slope, -0.04, 0.04);
    const double common = Uniform(rng, -0.2, -0.1);
    h.t.push_back(i * 0.02);
    h.zL.push_back(common + d);
    h.zR.push_back(common);
  }
  return h;
}

// The contact rule restated: within the travel; between two crossings of it
// that do not go the dead band past it, the state before them holds (gaps
// first, then dips, the runs at the ends as they are).
std::vector<bool> DeadBandContacts(const std::vector<double>& h, double travel) {
  const std::size_t n = h.size();
  std::vector<bool> c(n);
  std::transform(h.begin(), h.end(), c.begin(), [&](double x) { return x <= travel; });
  for (const bool gaps : {true, false}) {
    std::vector<std::size_t> starts;  // where each run begins
    for (std::size_t i = 0; i < n; ++i)
      if (i == 0 || c[i] != c[i - 1]) starts.push_back(i);
    starts.push_back(n);
    for (std::size_t r = 1; r + 2 < starts.size(); ++r) {
      const std::size_t a = starts[r], b = starts[r + 1];
      if (c[a] == gaps) continue;  // gaps: runs out of contact
      const auto [lo, hi] = std::minmax_element(h.begin() + a, h.begin() + b);
      const bool shallow = gaps ? *hi <= travel + kContactHysteresis : *lo > travel - kContactHysteresis;
      if (shallow) std::fill(c.begin() + a, c.begin() + b, gaps);
    }
  }
  return c;
}

TEST(RandomPhases, WindowsAreCompleteHandOversOrTheErrorSaysWhichRuleFailed) {
  std::mt19937_64 rng(4);
  constexpr double kTravel = 0.01;
  int accepted = 0, touched = 0;
  std::map<std::string, int> refused;
  for (int k = 0; k < 2000; ++k) {
    const RandomHeights h = MakeHeights(rng);
    const std::size_t n = h.t.size();
    // The rules, restated: support, contacts, and the complete double-support runs.
    std::vector<Side> support(n);
    std::vector<bool> left(n), right(n);
    std::vector<double> hl(n), hr(n);
    bool changes = false, left_lifts = false, right_lifts = false;
    for (std::size_t i = 0; i < n; ++i) {
      support[i] = h.zL[i] <= h.zR[i] ? Side::kLeft : Side::kRight;
      const double ground = std::min(h.zL[i], h.zR[i]);
      hl[i] = h.zL[i] - ground;
      hr[i] = h.zR[i] - ground;
      changes = changes || (i > 0 && support[i] != support[i - 1]);
    }
    left = DeadBandContacts(hl, kTravel);
    right = DeadBandContacts(hr, kTravel);
    for (std::size_t i = 0; i < n; ++i) left_lifts = left_lifts || !left[i], right_lifts = right_lifts || !right[i];
    struct Run {
      std::size_t first, last;
    };
    std::vector<Run> runs;  // both feet down, single support on both sides
    for (std::size_t i = 1; i + 1 < n; ++i) {
      if (!(left[i] && right[i]) || (left[i - 1] && right[i - 1])) continue;
      std::size_t j = i;
      while (j + 1 < n && left[j + 1] && right[j + 1]) ++j;
      if (j + 1 < n) runs.push_back({i, j});
      i = j;
    }
    std::vector<Run> hand_overs, touches;
    for (const Run& r : runs) (support[r.first - 1] != support[r.last + 1] ? hand_overs : touches).push_back(r);

    const std::string context = "case " + std::to_string(k);
    std::string expected;  // the first rule that fails, in the documented order
    if (!changes) expected = "the support never changes between the legs";
    else if (runs.empty()) expected = "no double support in the recording";
    else if (!left_lifts) expected = "the left foot never lifts";
    else if (!right_lifts) expected = "the right foot never lifts";
    else if (hand_overs.empty()) expected = "no double support hands the support over";
    try {
      const Phases p = DetectPhases(h.t, h.zL, h.zR, kTravel);
      ASSERT_EQ(expected, "") << context << ": accepted";
      ++accepted;
      ASSERT_EQ(p.samples.size(), n);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(p.samples[i].support, support[i]) << context;
        EXPECT_EQ(p.samples[i].contact_left, left[i]) << context;
        EXPECT_EQ(p.samples[i].contact_right, right[i]) << context;
      }
      ASSERT_EQ(p.windows.size(), hand_overs.size()) << context;
      for (std::size_t w = 0; w < hand_overs.size(); ++w) {
        const DoubleSupportWindow& win = p.windows[w];
        const Run& r = hand_overs[w];
        EXPECT_EQ(win.first, static_cast<int>(r.first));
        EXPECT_EQ(win.last, static_cast<int>(r.last));
        EXPECT_EQ(win.next, support[r.last + 1]);
        EXPECT_EQ(win.t_begin, 0.5 * (h.t[r.first - 1] + h.t[r.first]));
        EXPECT_EQ(win.t_end, 0.5 * (h.t[r.last] + h.t[r.last + 1]));
      }
      ASSERT_EQ(p.touches.size(), touches.size()) << context;
      for (std::size_t w = 0; w < touches.size(); ++w) {
        const BriefTouch& touch = p.touches[w];
        const Run& r = touches[w];
        const Side standing = support[r.first - 1];
        EXPECT_EQ(touch.first, static_cast<int>(r.first));
        EXPECT_EQ(touch.last, static_cast<int>(r.last));
        EXPECT_NE(touch.side, standing) << context;
        EXPECT_EQ(touch.t_begin, h.t[r.first]);
        EXPECT_EQ(touch.t_end, h.t[r.last]);
      }
      touched += !touches.empty();
      // The sway events are the windows' middles.
      const std::vector<SwayEvent> events = p.SwayEvents();
      ASSERT_EQ(events.size(), p.windows.size());
      for (std::size_t w = 0; w < events.size(); ++w) EXPECT_EQ(events[w].time, p.windows[w].middle());
    } catch (const InputError& e) {
      ExpectComplete(e);
      EXPECT_NE(expected, "") << context << ": refused: " << e.what();
      EXPECT_NE(e.parts().what.find(expected), std::string::npos) << context << ": " << e.what();
      ++refused[e.parts().what];
    }
  }
  std::printf("[ property ] 2000 random height series: %d accepted (%d with brief touches)", accepted, touched);
  for (const auto& [what, count] : refused) std::printf("; %d \"%s\"", count, what.c_str());
  std::printf("\n");
  // Every rule was exercised, and acceptance too.
  EXPECT_GE(accepted, 20);
  EXPECT_GE(touched, 5);
  EXPECT_GE(refused.size(), 4u);  // the fifth rule, below
}

// Touches but no hand-over: the support changes only by a jump (a hop), and
// each swing foot dips into the travel and leaves it again.
TEST(Phases, TouchesWithoutAHandOverAreRefused) {
  RandomHeights h;
  const double d[] = {-0.03, -0.03, -0.005, -0.005, -0.03, -0.03, 0.03, 0.03, 0.005, 0.005, 0.03, 0.03};
  for (int i = 0; i < 12; ++i) h.t.push_back(0.02 * i), h.zL.push_back(-0.1 + d[i]), h.zR.push_back(-0.1);
  ExpectInputError([&] { (void)DetectPhases(h.t, h.zL, h.zR, 0.01); }, "no double support hands the support over",
                   "gait phases", "hop");
}

// A wiggle of a tenth of a millimetre across the travel neither makes nor
// breaks a double support: the dead band holds it (without it, the first case
// has two touches before its window, the second three touches).
TEST(Phases, WigglesAtTheThresholdDoNotMakeOrBreakAContact) {
  RandomHeights h;
  // L stands; R swings, comes down to the travel's edge, wiggles across it, lands, hands over.
  const double rz[] = {0.03, 0.02, 0.0101, 0.0099, 0.0101, 0.0099, 0.0101, 0.005, 0.0, 0.0, 0.0};
  const double lz[] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.02, 0.03};
  for (int i = 0; i < 11; ++i) h.t.push_back(0.02 * i), h.zL.push_back(lz[i]), h.zR.push_back(rz[i] - 1e-4 * (i >= 9));
  const Phases p = DetectPhases(h.t, h.zL, h.zR, 0.01);
  EXPECT_TRUE(p.touches.empty());
  ASSERT_EQ(p.windows.size(), 1u);
  EXPECT_EQ(p.windows[0].first, 3);  // the crossing that counts keeps its time
  EXPECT_EQ(p.windows[0].next, Side::kRight);
  // A touch that wiggles across the travel before it lifts is one touch.
  h.zR = {0.03, 0.02, 0.005, 0.0101, 0.0099, 0.0101, 0.0099, 0.02, 0.03, 0.005, -1e-4, -1e-4};
  h.zL = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.02, 0.03};
  h.t.push_back(0.22);
  const Phases q = DetectPhases(h.t, h.zL, h.zR, 0.01);
  ASSERT_EQ(q.touches.size(), 1u);
  EXPECT_EQ(q.touches[0].first, 2);
  EXPECT_EQ(q.touches[0].last, 6);  // one touch, not three
  EXPECT_EQ(q.touches[0].side, Side::kRight);
}

TEST(RandomPhases, NonFiniteOrMismatchedHeightsAreNamed) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 100; ++k) {
    RandomHeights h = MakeHeights(rng);
    const std::string context = "case " + std::to_string(k);
    if (UniformInt(rng, 0, 3) == 0) {
      (UniformInt(rng, 0, 1) ? h.zL : h.zR).pop_back();
      ExpectInputError([&] { (void)DetectPhases(h.t, h.zL, h.zR, 0.01); },
                       "height series of another length than the times", "gait phases", context);
      continue;
    }
    const int i = UniformInt(rng, 0, static_cast<int>(h.t.size()) - 1);
    (UniformInt(rng, 0, 1) ? h.zL : h.zR)[i] = std::array{kNan, kInf, -kInf}[UniformInt(rng, 0, 2)];
    ExpectInputError([&] { (void)DetectPhases(h.t, h.zL, h.zR, 0.01); }, "non-finite F height",
                     "gait phases, sample " + std::to_string(i), context);
  }
}

// --- the sway ----------------------------------------------------------------------------

std::vector<SwayEvent> RandomEvents(std::mt19937_64& rng, int n) {
  std::vector<SwayEvent> e(n);
  Side side = UniformInt(rng, 0, 1) ? Side::kLeft : Side::kRight;
  double t = Uniform(rng, 0.0, 2.0);
  for (SwayEvent& ev : e) {
    ev = {t, side};
    t += Uniform(rng, 0.2, 1.5);
    side = side == Side::kLeft ? Side::kRight : Side::kLeft;
  }
  return e;
}

TEST(RandomSway, InclinesTowardTheNextSupportIsC2AndHasExactSparseDerivatives) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) {
    const std::vector<SwayEvent> events = RandomEvents(rng, UniformInt(rng, 2, 10));
    const Sway sway = Sway::Build(events);
    ASSERT_EQ(sway.num_events(), static_cast<int>(events.size()));
    SwayParameters p;
    p.amplitude.resize(UniformInt(rng, 0, 1) ? events.size() : 1);
    for (double& a : p.amplitude) a = Uniform(rng, 0.0, 0.4);
    const double a_max = *std::max_element(p.amplitude.begin(), p.amplitude.end());
    const std::string context = "case " + std::to_string(k);
    // At delta = 0 the largest inclination, the event's amplitude, is toward
    // the leg that supports next (th2 < 0 leans over the left foot).
    p.phase = 0.0;
    for (std::size_t e = 0; e < events.size(); ++e) {
      const double a = p.amplitude[p.amplitude.size() == 1 ? 0 : e];
      EXPECT_NEAR(sway.Evaluate(events[e].time, p).q, -model::SideSign(events[e].toward) * a, 1e-12) << context;
    }
    p.phase = Uniform(rng, -std::numbers::pi, std::numbers::pi);
    // C2 across the events: no jump in th2, its speed or acceleration.
    for (const SwayEvent& e : events) {
      const SwayValue a = sway.Evaluate(e.time - 1e-8, p), b = sway.Evaluate(e.time + 1e-8, p);
      EXPECT_NEAR(a.q, b.q, 1e-6) << context;
      EXPECT_NEAR(a.qd, b.qd, 1e-4) << context;
      EXPECT_NEAR(a.qdd, b.qdd, 1e-3 * (1.0 + std::abs(a.qdd))) << context;
    }
    const int n_params = static_cast<int>(p.amplitude.size()) + 1;
    for (int r = 0; r < 10; ++r) {
      const double t = Uniform(rng, events.front().time - 1.0, events.back().time + 1.0);
      const SwayValue v = sway.Evaluate(t, p);
      ASSERT_TRUE(std::isfinite(v.q) && std::isfinite(v.qd) && std::isfinite(v.qdd)) << context;
      EXPECT_LE(std::abs(v.q), a_max + 1e-12) << context << ", t = " << t;
      const auto [k0, k1] = sway.AmplitudesAt(t, p.amplitude.size());
      for (int param = 0; param < n_params; ++param) {
        const SwayValue d = sway.Derivative(t, p, param);
        const bool phase = param == n_params - 1;
        if (!phase && (param < k0 || param > k1)) {
          // The optimizer's Jacobian leaves these entries out: they must be zero.
          EXPECT_EQ(d.q, 0.0) << context;
          EXPECT_EQ(d.qd, 0.0) << context;
          EXPECT_EQ(d.qdd, 0.0) << context;
          continue;
        }
        SwayParameters up = p, down = p;
        const double h = 1e-6;
        (phase ? up.phase : up.amplitude[param]) += h;
        (phase ? down.phase : down.amplitude[param]) -= h;
        const SwayValue u = sway.Evaluate(t, up), w = sway.Evaluate(t, down);
        EXPECT_NEAR(d.q, (u.q - w.q) / (2 * h), 1e-7) << context;
        EXPECT_NEAR(d.qd, (u.qd - w.qd) / (2 * h), 1e-6 * (1.0 + std::abs(d.qd))) << context;
        EXPECT_NEAR(d.qdd, (u.qdd - w.qdd) / (2 * h), 1e-5 * (1.0 + std::abs(d.qdd))) << context;
      }
    }
  }
}

TEST(RandomSway, BrokenEventListsThrowInputErrorsNamingTheWindow) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < 100; ++k) {
    std::vector<SwayEvent> events = RandomEvents(rng, UniformInt(rng, 3, 10));
    const int e = UniformInt(rng, 1, static_cast<int>(events.size()) - 1);
    const std::string context = "case " + std::to_string(k);
    switch (UniformInt(rng, 0, 2)) {
      case 0:
        events[e].toward = events[e - 1].toward;
        ExpectInputError([&] { (void)Sway::Build(events); }, "the support does not alternate between the legs",
                         fmt::format("double support at {:.3f} s", events[e].time), context);
        break;
      case 1:
        events[e].time = events[e - 1].time - Uniform(rng, 0.0, 0.5) * UniformInt(rng, 0, 1);
        ExpectInputError([&] { (void)Sway::Build(events); }, "double-support windows out of order",
                         fmt::format("window {}", e + 1), context);
        break;
      case 2:
        events.resize(UniformInt(rng, 0, 1));
        ExpectInputError([&] { (void)Sway::Build(events); }, "too few double-support windows", "gait phases", context);
        break;
    }
  }
}

// --- the support margin ----------------------------------------------------------------

// Signed distance of p to a rectangle's edge (positive inside), by its geometry.
double RectangleDistance(const Vec2& p, const Point3& c, double length, double width) {
  const double dx = std::abs(p.x - c.x) - length / 2, dy = std::abs(p.y - c.y) - width / 2;
  if (dx <= 0.0 && dy <= 0.0) return -std::max(dx, dy);
  return -std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
}

// The grid's factorization done once against NaturalSplineRates' own
// elimination, on uneven grids of 2 to 60 knots; and a line's rates exact.
TEST(RandomSplineGrids, RatesAgreeWithNaturalSplineRatesToRounding) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> step(0.005, 0.05), value(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 59;
    std::vector<double> t(n), y(n), yd(n), ydd(n), work(2 * n), grid_yd(n), grid_ydd(n);
    t[0] = value(rng);
    for (int i = 1; i < n; ++i) t[i] = t[i - 1] + step(rng);
    for (double& v : y) v = value(rng);
    runtime::NaturalSplineRates(t, y, yd, ydd, work);
    const runtime::NaturalSplineGrid grid(t);
    ASSERT_EQ(grid.size(), static_cast<std::size_t>(n));
    grid.Rates(y, grid_yd, grid_ydd);
    double scale = 0.0;
    for (int i = 0; i < n; ++i) scale = std::max({scale, std::abs(yd[i]), std::abs(ydd[i])});
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(grid_yd[i], yd[i], 1e-12 * scale) << "trial " << trial << " knot " << i;
      EXPECT_NEAR(grid_ydd[i], ydd[i], 1e-12 * scale) << "trial " << trial << " knot " << i;
    }
    for (int i = 0; i < n; ++i) y[i] = 0.3 - 2.0 * t[i];
    grid.Rates(y, grid_yd, grid_ydd);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(grid_yd[i], -2.0, 1e-9) << "trial " << trial << " knot " << i;
      EXPECT_NEAR(grid_ydd[i], 0.0, 1e-8) << "trial " << trial << " knot " << i;
    }
  }
}

TEST(RandomSupportMargin, LiesBetweenTheSolesAndTheirBoundingBox) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 5000; ++k) {
    const double length = Uniform(rng, 0.05, 0.2), width = Uniform(rng, 0.03, 0.1);
    const std::array<Point3, 2> soles = {Point3{Uniform(rng, -0.1, 0.1), Uniform(rng, 0.0, 0.1), 0.0},
                                         Point3{Uniform(rng, -0.1, 0.1), Uniform(rng, -0.1, 0.0), 0.0}};
    const Vec2 p{Uniform(rng, -0.25, 0.25), Uniform(rng, -0.2, 0.2)};
    const std::string context = "case " + std::to_string(k);
    // One foot: the rectangle, exactly.
    for (int j = 0; j < 2; ++j) {
      const PolygonMargin m = SupportMargin(p, soles, {model::kSides[j], false}, {length, width});
      EXPECT_NEAR(m.signed_distance, RectangleDistance(p, soles[j], length, width), 1e-12) << context;
      EXPECT_NEAR(m.lateral, width / 2 - std::abs(p.y - soles[j].y), 1e-15) << context;
      EXPECT_NEAR(m.sagittal, length / 2 - std::abs(p.x - soles[j].x), 1e-15) << context;
    }
    // Both feet: the hull holds both soles and lies in their bounding box, so
    // its signed distance lies between theirs.
    const PolygonMargin m = SupportMargin(p, soles, {model::Side::kLeft, true}, {length, width});
    const double inner = std::max(RectangleDistance(p, soles[0], length, width),
                                  RectangleDistance(p, soles[1], length, width));
    const double x_lo = std::min(soles[0].x, soles[1].x) - length / 2;
    const double x_hi = std::max(soles[0].x, soles[1].x) + length / 2;
    const double y_lo = soles[1].y - width / 2, y_hi = soles[0].y + width / 2;
    const Point3 box_centre{(x_lo + x_hi) / 2, (y_lo + y_hi) / 2, 0.0};
    const double outer = RectangleDistance(p, box_centre, x_hi - x_lo, y_hi - y_lo);
    EXPECT_GE(m.signed_distance, inner - 1e-12) << context;
    EXPECT_LE(m.signed_distance, outer + 1e-12) << context;
    EXPECT_NEAR(m.lateral, std::min(p.y - y_lo, y_hi - p.y), 1e-15) << context;
    EXPECT_NEAR(m.sagittal, std::min(p.x - x_lo, x_hi - p.x), 1e-15) << context;
    // The segment between the soles' centres is inside the hull.
    const double u = Uniform(rng, 0.0, 1.0);
    const Vec2 between{soles[0].x + u * (soles[1].x - soles[0].x), soles[0].y + u * (soles[1].y - soles[0].y)};
    EXPECT_GT(SupportMargin(between, soles, {model::Side::kLeft, true}, {length, width}).signed_distance, 0.0)
        << context;
  }
}

// --- the controller's tick ----------------------------------------------------------------

TEST(RandomControllerStates, FiniteInputsGiveFiniteOutputsAndEveryNonFiniteInputIsFlagged) {
  const ControllerModel model = DefaultControllerModel();
  ControllerWorkspace ws;
  std::mt19937_64 rng(14);
  int outside_domain = 0;
  for (int k = 0; k < 2000; ++k) {
    // Far wider than any walk, in and out of the kernels' domain.
    JointState js;
    for (int j = 0; j < kJointCount; ++j) {
      js.q[j] = Uniform(rng, -1.0, 1.0);
      js.qd[j] = Uniform(rng, -10.0, 10.0);
      js.qdd[j] = Uniform(rng, -200.0, 200.0);
    }
    const SupportState support{UniformInt(rng, 0, 1) ? Side::kRight : Side::kLeft, UniformInt(rng, 0, 1) == 1};
    const TickResult& r = Tick(model, js, support, ws);
    outside_domain += r.in_domain ? 0 : 1;
    EXPECT_TRUE(r.finite) << "state " << k;
    // One measurement lost: any of the 36 inputs, NaN or infinite.
    const int slot = UniformInt(rng, 0, 3 * kJointCount - 1);
    std::array<double, kJointCount>& v = slot < kJointCount ? js.q : slot < 2 * kJointCount ? js.qd : js.qdd;
    v[slot % kJointCount] = std::array{kNan, kInf, -kInf}[UniformInt(rng, 0, 2)];
    EXPECT_FALSE(Tick(model, js, support, ws).finite) << "state " << k << ", input " << slot;
  }
  std::printf("[ property ] 2000 random controller states, %d outside the kernels' domain\n", outside_domain);
  EXPECT_GT(outside_domain, 100) << "the states should leave the domain often";
}

// --- gait files -------------------------------------------------------------------------

// A valid OpenSim file of 60 recorded samples (1 s at 60 Hz) with an unused
// column, one defect written into it at a random row and column; the reader
// must name that line and column.
TEST(RandomGaitFiles, TheDefectIsReportedAtItsLineAndColumn) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("bipedgen_property_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const GaitRecording& w = Walk();
  constexpr int kRows = 60, kHeaderLines = 5;  // rows start on line 6
  const std::vector<std::string> names = {"time", "pelvis_tilt", "hip_flexion_r", "knee_angle_r", "hip_flexion_l",
                                          "knee_angle_l"};
  std::mt19937_64 rng(15);
  for (int k = 0; k < 300; ++k) {
    std::vector<std::vector<std::string>> rows(kRows);
    for (int i = 0; i < kRows; ++i)
      for (double v : {w.time[i], 1.0, w.hip_flexion_right[i] / kDeg, w.knee_angle_right[i] / kDeg,
                       w.hip_flexion_left[i] / kDeg, w.knee_angle_left[i] / kDeg})
        rows[i].push_back(fmt::format("{:.8f}", v));
    const int row = UniformInt(rng, 1, kRows - 1);
    const int used[] = {0, 2, 3, 4, 5};  // pelvis_tilt is never parsed
    const int col = used[UniformInt(rng, 0, 4)];
    std::string what;
    int where_col = col + 1;
    switch (UniformInt(rng, 0, 6)) {
      case 0: rows[row][col] = "1.5abc", what = "non-numeric field in column " + std::to_string(col + 1); break;
      case 1: rows[row][col] = "nan", what = "not a finite number in column " + std::to_string(col + 1); break;
      case 2: rows[row][col] = "-1e999", what = "number out of range in column " + std::to_string(col + 1); break;
      case 3:
        if (col == 0) {
          rows[row][0] = rows[row - 1][0], what = "time repeated";
        } else {
          rows[row][col] = "-181", what = "angle out of range in column " + std::to_string(col + 1);
        }
        break;
      case 4:
        rows[row][0] = fmt::format("{:.8f}", w.time[row] - 0.1), what = "time goes backwards", where_col = 1;
        break;
      case 5: rows[row].pop_back(), what = "truncated row", where_col = static_cast<int>(names.size()); break;
      case 6: rows[row].push_back("0.5"), what = "extra fields", where_col = static_cast<int>(names.size()) + 1; break;
    }
    const fs::path path = dir / ("case" + std::to_string(k) + ".mot");
    {
      std::ofstream os(path);
      os << "Coordinates\nversion=1\ninDegrees=yes\nendheader\n";
      for (std::size_t c = 0; c < names.size(); ++c) os << (c ? "\t" : "") << names[c];
      os << "\n";
      for (const auto& r : rows) {
        for (std::size_t c = 0; c < r.size(); ++c) os << (c ? "\t" : "") << r[c];
        os << "\n";
      }
    }
    const std::string where = fmt::format("{}:{}:{}", path.string(), kHeaderLines + row + 1, where_col);
    try {
      (void)ReadGait(path.string());
      ADD_FAILURE() << "case " << k << ": accepted, expected " << what;
    } catch (const InputError& e) {
      ExpectComplete(e);
      EXPECT_EQ(e.parts().where, where) << e.what();
      EXPECT_EQ(e.parts().what.rfind(what, 0), 0u) << e.what();
    }
    fs::remove(path);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace bipedgen::runtime
