// A fixed-rate balance monitor on an installed bipedgen (docs/controller.md).
//
// Start-up (may allocate and throw): load the robot, build the controller
// model and the workspace. Then, every period: read the joint states, one
// runtime::Tick (the standing leg's generated Balance kernel: CG, ZMP of eq. 5
// and 6, reactions and contact points), check the ZMP's margin to the support
// polygon, estimate the next support state. The loop allocates nothing and
// prints nothing; the summary comes after it.
//
//   balance_controller [--seconds S] [--rate HZ] [--no-sleep] [--robot FILE.urdf]
// Exit 0 when every tick gave finite results, 1 otherwise, 2 for bad arguments.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/controller.h>

namespace {

using bipedgen::model::Side;
using bipedgen::runtime::JointState;
using bipedgen::runtime::SupportState;
using bipedgen::runtime::TickResult;

// Stands in for the encoders and the joint-state estimator: a slow walk in
// place. Each leg in turn bends its knee (lift), the hips roll the body over
// the standing foot (th2L = th2R = A cos wt, th6 = -th2, eq. 3), the feet stay
// parallel to the body (th5 = -th3 - th4, eq. 1). Exact derivatives.
class JointStateSource {
 public:
  explicit JointStateSource(double step_hz) : w_(2.0 * std::numbers::pi * step_hz / 2.0) {}

  void Read(double t, JointState& js) const noexcept {
    const double c = std::cos(w_ * t), s = std::sin(w_ * t);
    // lift_L = a (1 + cos wt), lift_R = a (1 - cos wt): the left foot is up at t = 0.
    const double lift[2] = {kLift * (1 + c), kLift * (1 - c)};
    const double lift_d[2] = {-kLift * w_ * s, kLift * w_ * s};
    const double lift_dd[2] = {-kLift * w_ * w_ * c, kLift * w_ * w_ * c};
    const double roll = kSway * c, roll_d = -kSway * w_ * s, roll_dd = -kSway * w_ * w_ * c;
    for (int leg = 0; leg < 2; ++leg) {
      const int o = 6 * leg;
      const double th3[3] = {-0.3 - lift[leg], -lift_d[leg], -lift_dd[leg]};
      const double th4[3] = {0.6 + 2 * lift[leg], 2 * lift_d[leg], 2 * lift_dd[leg]};
      const double th2[3] = {roll, roll_d, roll_dd};
      double* out[3] = {js.q.data(), js.qd.data(), js.qdd.data()};
      for (int d = 0; d < 3; ++d) {
        out[d][o + 0] = 0.0;
        out[d][o + 1] = th2[d];
        out[d][o + 2] = th3[d];
        out[d][o + 3] = th4[d];
        out[d][o + 4] = -th3[d] - th4[d];
        out[d][o + 5] = -th2[d];
      }
    }
  }

 private:
  static constexpr double kLift = 0.1;    // [rad]
  static constexpr double kSway = 0.12;   // [rad]: about d0/2 over the leg's length
  double w_;
};

// The support state a controller would get from its foot switches: here from
// the last tick's F heights, as runtime/phases.h decides it (the lower foot
// stands; both carry load within the spring's travel of each other).
SupportState NextSupport(const TickResult& r, double contact_travel) noexcept {
  const double zL = r.F[0].z, zR = r.F[1].z;
  return {zL <= zR ? Side::kLeft : Side::kRight, std::abs(zL - zR) < contact_travel};
}

struct Options {
  double seconds = 2.0, rate = 1000.0;
  bool sleep = true;
  std::string robot = BIPEDGEN_ROBOT;
};

bool Parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--seconds") && has_value) o.seconds = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--rate") && has_value) o.rate = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--robot") && has_value) o.robot = argv[++i];
    else if (!std::strcmp(argv[i], "--no-sleep")) o.sleep = false;
    else return false;
  }
  return o.seconds > 0 && o.rate > 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!Parse(argc, argv, opt)) {
    std::fprintf(stderr, "usage: %s [--seconds S] [--rate HZ] [--no-sleep] [--robot FILE.urdf]\n", argv[0]);
    return 2;
  }
  // ---- start-up: everything that can allocate or throw
  bipedgen::runtime::ControllerModel model;
  double contact_travel = 0.0;  // the foot spring's travel h_max - h_min (eq. 21)
  try {
    const bipedgen::model::RobotModel robot = bipedgen::model::LoadRobot(opt.robot);
    model = bipedgen::runtime::MakeControllerModel(robot);
    contact_travel = robot.spring.h_max - robot.spring.h_min;
  } catch (const bipedgen::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  bipedgen::runtime::ControllerWorkspace ws;
  const JointStateSource source(0.5);
  const long n = std::lround(opt.seconds * opt.rate);
  std::vector<long> tick_ns(static_cast<std::size_t>(n));
  struct Snapshot {
    double t;
    TickResult r;
  };
  std::vector<Snapshot> log;
  log.reserve(64);
  const long log_every = std::max(1L, std::lround(0.25 * opt.rate));

  // ---- the fixed-rate loop
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / opt.rate));
  JointState js;
  SupportState support{Side::kRight, true};
  long outside = 0, missed = 0, non_finite = 0, out_of_domain = 0;
  double min_margin = 1e300, t_min_margin = 0.0;
  auto next = Clock::now() + period;
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / opt.rate;
    source.Read(t, js);
    const auto t0 = Clock::now();
    const TickResult& r = bipedgen::runtime::Tick(model, js, support, ws);
    tick_ns[i] = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
    // The margin check: a real controller would shift its CG reference or
    // widen the stance here; this one counts.
    if (!r.finite) ++non_finite;
    if (!r.in_domain) ++out_of_domain;
    if (r.margin.signed_distance < 0) ++outside;
    if (r.margin.signed_distance < min_margin) min_margin = r.margin.signed_distance, t_min_margin = t;
    if (i % log_every == 0 && log.size() < log.capacity()) log.push_back({t, r});
    support = NextSupport(r, contact_travel);
    if (opt.sleep) {
      if (Clock::now() > next) ++missed;
      std::this_thread::sleep_until(next);
      next += period;
    }
  }

  // ---- after the loop: the report
  std::printf("%-6s %-7s %10s %10s %10s %10s %9s %9s\n", "t[s]", "support", "ZMP5_x[m]", "ZMP5_y[m]", "ZMP6_y[m]",
              "margin[m]", "RZ_L[N]", "RZ_R[N]");
  for (const Snapshot& s : log) {
    const TickResult& r = s.r;
    std::printf("%-6.2f %-7s %10.4f %10.4f %10.4f %10.4f %9.3f %9.3f\n", s.t,
                r.support.double_support ? "double" : (r.support.standing == Side::kLeft ? "left" : "right"),
                r.zmp5.x, r.zmp5.y, r.zmp6.y, r.margin.signed_distance, r.reaction[0].z, r.reaction[1].z);
  }
  std::vector<long> sorted = tick_ns;
  std::sort(sorted.begin(), sorted.end());
  std::printf("%ld ticks at %.0f Hz%s; tick compute: median %ld ns, 99th percentile %ld ns, max %ld ns\n", n, opt.rate,
              opt.sleep ? "" : " (not paced)", sorted[n / 2], sorted[(n * 99) / 100], sorted[n - 1]);
  std::printf("deadline misses %ld; ZMP outside the support polygon in %ld ticks; min margin %.4f m at t = %.3f s; "
              "outside the kernels' domain %ld; non-finite %ld\n",
              missed, outside, min_margin, t_min_margin, out_of_domain, non_finite);
  return non_finite == 0 ? 0 : 1;
}
