#include <bipedgen/runtime/analysis.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/paper_parameters.h>

namespace bipedgen::runtime {
namespace {

namespace k = bipedgen::kernels;
using model::JointRole;
using model::Side;

constexpr int kHipRoll = static_cast<int>(JointRole::kHipRoll);
constexpr int kAnkleRoll = static_cast<int>(JointRole::kAnkleRoll);

Point3 At(const double* out, int i) { return {out[i], out[i + 1], out[i + 2]}; }

// Double precision has a range: a time scale far from 1 overflows the joint
// speeds (x 1 / factor), accelerations (x 1 / factor^2) or the splines' cubic
// terms, and a NaN would pass the phase detection as a height.
void CheckFiniteMotion(const GaitPlan& plan, int i, const double* q, const double* qd, const double* qdd) {
  for (int j = 0; j < kJointCount; ++j) {
    if (std::isfinite(q[j]) && std::isfinite(qd[j]) && std::isfinite(qdd[j])) continue;
    const TimeScale& s = plan.joints.scale;
    throw InputError({.what = "the time scale takes the motion beyond double precision",
                      .where = fmt::format("gait plan, joint {}, t = {} s (sample {})", j, plan.t[i], i),
                      .expected = "finite joint angles, speeds and accelerations",
                      .got = fmt::format("q = {}, qd = {}, qdd = {} with robot time x{:g} the recorded "
                                         "({:g} s per recorded sample)",
                                         q[j], qd[j], qdd[j], s.factor, s.seconds_per_sample),
                      .hint = "choose a time scale nearer the recording's (the paper's is 0.08 s per sample)"});
  }
}

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// The ankle pitch is not recorded but the level foot's (eq. 1): where the
// robot's ankle cannot follow it (in the swing, the knee bent most, on a
// robot with a short ankle range) it stops at its limit and the foot tilts.
AnkleStop StopAnklesAtTheirLimits(const model::RobotModel& robot, RecordedJoints& rec) {
  AnkleStop stop;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const int j = JointIndex(side, JointRole::kAnklePitch);
    const model::JointModel& ankle = JointAt(robot, j);
    for (std::size_t i = 0; i < rec.time.size(); ++i) {
      double& q = rec.q[j][i];
      const double held = std::clamp(q, ankle.lower, ankle.upper);  // NaN stays NaN, named later
      if (held == q || std::isnan(q)) continue;
      ++stop.samples;
      if (std::abs(q - held) > stop.tilt) stop.tilt = std::abs(q - held), stop.joint = j, stop.recorded_t = rec.time[i];
      q = held;
    }
  }
  return stop;
}

// The retargeted recording within the robot's joint limits: a knee past its
// limit is most often a recording of the other knee convention, read as
// bending backwards.
void CheckRecordedJointLimits(const model::RobotModel& robot, const GaitRecording& gait, const RecordedJoints& rec) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (int j = 0; j < kJointCount; ++j) {
    const model::JointModel& joint = JointAt(robot, j);
    for (std::size_t i = 0; i < rec.time.size(); ++i) {
      const double q = rec.q[j][i];
      if (!std::isfinite(q) || (q >= joint.lower && q <= joint.upper)) continue;  // non-finite: named later
      const bool knee = j % model::kJointsPerLeg == static_cast<int>(JointRole::kKnee);
      const KneeSign other = gait.knee_convention.file_sign == KneeSign::kFlexionPositive ? KneeSign::kFlexionNegative
                                                                                          : KneeSign::kFlexionPositive;
      throw InputError(
          {.what = "the retargeted recording bends a joint past its limit",
           .where = fmt::format("{}, sample {} (t = {:.4f} s), joint {}", gait.source, i, rec.time[i], joint.name),
           .expected = fmt::format("{:.4f} <= q <= {:.4f} rad (the URDF's limits)", joint.lower, joint.upper),
           .got = fmt::format("q = {:.4f} rad ({:+.1f} deg)", q, q * kDeg),
           .hint = knee ? fmt::format("the file's knee_angle was read as {} ({}); if its knees bend the other way, "
                                      "give --knee-sign {}",
                                      KneeSignName(gait.knee_convention.file_sign), gait.knee_convention.decided_by,
                                      other == KneeSign::kFlexionPositive ? "positive" : "negative")
                        : "the recorded motion exceeds what this robot's joint allows; trim the recording or widen "
                          "the limit in the URDF if the hardware allows it"});
    }
  }
}

// The joints on the time scale ts, the samples, the phases and, on the flat
// floor, the walk on it.
void PlanMotion(const model::RobotModel& robot, const GaitRecording& gait, const PlanOptions& options,
                const TimeScaleOptions& ts, GaitPlan& plan) {
  RecordedJoints recorded = Retarget(gait, options.stride_scale);
  for (int j = 0; j < kJointCount; ++j)
    for (double& q : recorded.q[j]) q *= plan.biped.joint_sign[j];
  plan.ankle_stop = StopAnklesAtTheirLimits(robot, recorded);
  CheckRecordedJointLimits(robot, gait, recorded);
  plan.joints = BuildJointTrajectories(recorded, ts);

  const double dt = plan.joints.scale.seconds_per_sample / options.oversample;
  const int n = (gait.size() - 1) * options.oversample + 1;
  plan.t.resize(n);
  for (int i = 0; i < n; ++i) plan.t[i] = std::min(plan.joints.t_end, i * dt);

  // Phases of the recorded motion, from the F points' heights in R: the
  // Balance kernel's batch form on blocks of the recording (bit-identical to
  // BalanceLeft per sample).
  {
    const std::size_t m = static_cast<std::size_t>(n);
    std::vector<double> zL(m), zR(m);
    SampleBlock b(plan.biped);
    double q[kJointCount], qd[kJointCount], qdd[kJointCount];
    for (std::size_t first = 0; first < m; first += static_cast<std::size_t>(kSampleBlock)) {
      const std::size_t count = std::min<std::size_t>(m - first, static_cast<std::size_t>(kSampleBlock));
      for (std::size_t s = 0; s < count; ++s) {
        const std::size_t i = first + s;
        plan.joints.Evaluate(plan.t[i], q, qd, qdd);
        CheckFiniteMotion(plan, static_cast<int>(i), q, qd, qdd);
        b.Set(s, count, q, qd, qdd, plan.biped.params.data());
      }
      plan.biped.balance_batch[0](static_cast<int>(count), b.q.data(), b.qd.data(), b.qdd.data(), b.params.data(),
                                    b.out.data());
      for (std::size_t s = 0; s < count; ++s) {
        zL[first + s] = b.Out(k::BalanceOut::kF_L_z, s, count);
        zR[first + s] = b.Out(k::BalanceOut::kF_R_z, s, count);
      }
    }
    plan.phases = DetectPhases(plan.t, zL, zR, robot.spring.h_max - robot.spring.h_min);
  }
  plan.floor = options.floor;
  if (options.floor == Floor::kFlat) {
    // The contacts of the recorded motion become the footprints, so the
    // phases stay the recording's: a foot is in contact exactly while it
    // stands on its footprint.
    plan.flat =
        FlatFloorTargetsOf(plan.joints, plan.phases, plan.t, plan.biped, robot.spring.h_max - robot.spring.h_min);
    // ...except at brief touches, which the flat walk lifts clear.
    for (const BriefTouch& b : plan.phases.touches)
      for (int i = b.first; i <= b.last; ++i)
        (b.side == Side::kLeft ? plan.phases.samples[i].contact_left : plan.phases.samples[i].contact_right) = false;
    plan.body_lowering = RequiredLowering(plan.flat, plan.biped, {});
    plan.offset_room = options.offset_room;
    if (options.offset_room > 0.0)
      for (const double side : {-1.0, 1.0}) {
        const std::vector<Eigen::Vector3d> d(plan.t.size(), Eigen::Vector3d(side * options.offset_room, 0, 0));
        plan.body_lowering = std::max(plan.body_lowering, RequiredLowering(plan.flat, plan.biped, d));
      }
    FlatFloorWalk walk = RealizeFlatFloor(plan.flat, plan.biped, {}, plan.body_lowering);
    plan.joints = std::move(walk.joints);
    plan.footprints = std::move(walk.footprints);
  }
}

// The largest joint speed of the plan's splines, where.
TimeScale PeakSpeed(const JointTrajectories& joints) {
  TimeScale peak;
  for (int j = 0; j < kJointCount; ++j) {
    const SmoothingSpline::Peak p = joints.joint[j].MaxAbsSpeed();
    if (p.speed > peak.peak_speed) peak.peak_speed = p.speed, peak.peak_joint = j, peak.peak_time = p.t;
  }
  return peak;
}

// The time scale's peak speed made the joints' own (the flat walk's, not the
// recording's it was built from).
void RecordPeakSpeed(JointTrajectories& joints) {
  const TimeScale p = PeakSpeed(joints);
  joints.scale.peak_speed = p.peak_speed, joints.scale.peak_joint = p.peak_joint, joints.scale.peak_time = p.peak_time;
}

// The flat floor's legs move faster than the recorded ones (the swing feet
// brought to rest on their footprints, over a blend of fixed length), and not
// in inverse proportion to the time scale. With the drive limit, the slowest
// time scale is bracketed, then bisected (on log speed) to the fastest one
// whose flat walk keeps every joint within the limit.
void SlowFlatWalkToDriveLimit(const model::RobotModel& robot, const GaitRecording& gait, const PlanOptions& options,
                              TimeScaleOptions ts, GaitPlan& plan) {
  constexpr int kBracketPasses = 8, kBisections = 8;
  const double limit = ts.speed_limit;
  const auto peak_of = [](const GaitPlan& p) { return PeakSpeed(p.joints).peak_speed; };
  double peak = peak_of(plan);
  if (peak <= limit * (1.0 + 1e-9)) return;
  double fast = ts.speed_limit, slow = ts.speed_limit;  // fast: above the limit; slow: within it
  GaitPlan within;
  for (int pass = 0;; ++pass) {
    slow *= std::min(limit / peak, 0.95);  // at least 5% slower: near the limit the speed falls slowly
    ts.speed_limit = slow;
    within = plan;
    PlanMotion(robot, gait, options, ts, within);
    peak = peak_of(within);
    if (peak <= limit * (1.0 + 1e-9)) break;
    fast = slow;
    if (pass == kBracketPasses)
      throw InputError({.what = "the flat walk stays above the drive speed limit",
                        .where = "gait plan, time scale",
                        .expected = fmt::format("every joint within {:.1f} deg/s", limit * 180 / std::numbers::pi),
                        .got = fmt::format("{:.1f} deg/s after slowing {} times", peak * 180 / std::numbers::pi, pass + 1),
                        .hint = "use --time-scale fixed with a larger --seconds-per-sample, or --floor recorded"});
  }
  for (int k = 0; k < kBisections; ++k) {
    ts.speed_limit = std::sqrt(fast * slow);
    GaitPlan trial = plan;
    PlanMotion(robot, gait, options, ts, trial);
    if (peak_of(trial) <= limit * (1.0 + 1e-9)) {
      slow = ts.speed_limit;
      within = std::move(trial);
    } else {
      fast = ts.speed_limit;
    }
  }
  plan = std::move(within);
}

}  // namespace

void AddSway(const GaitPlan& plan, const SwayValue& s, double* q, double* qd, double* qdd) noexcept {
  for (int leg = 0; leg < 2; ++leg) {
    const int roll = leg * model::kJointsPerLeg + kHipRoll, ankle = leg * model::kJointsPerLeg + kAnkleRoll;
    const double r = plan.biped.joint_sign[roll], a = plan.biped.joint_sign[ankle];
    q[roll] += r * s.q;
    qd[roll] += r * s.qd;
    qdd[roll] += r * s.qdd;
    q[ankle] -= a * s.q;
    qd[ankle] -= a * s.qd;
    qdd[ankle] -= a * s.qdd;
  }
}

GaitPlan PlanGait(const model::RobotModel& robot, const GaitRecording& gait, const PlanOptions& options) {
  return PlanGait(robot, gait, options, ShippedKernels(robot));
}

GaitPlan PlanGait(const model::RobotModel& robot, const GaitRecording& gait, const PlanOptions& options,
                  BipedModel biped) {
  if (options.oversample < 1)
    throw InputError({.what = "invalid oversampling",
                      .where = "analysis options",
                      .expected = "at least 1 analysis sample per recorded sample",
                      .got = fmt::format("{}", options.oversample),
                      .hint = "use 1 for the recorded sample times"});
  GaitPlan plan;
  plan.biped = std::move(biped);
  plan.spring = robot.spring;
  plan.drive_speed_limit = robot.drive_speed_limit;
  plan.hip_roll_lower = std::max(robot.joint(Side::kLeft, JointRole::kHipRoll).lower,
                                 robot.joint(Side::kRight, JointRole::kHipRoll).lower);
  plan.hip_roll_upper = std::min(robot.joint(Side::kLeft, JointRole::kHipRoll).upper,
                                 robot.joint(Side::kRight, JointRole::kHipRoll).upper);
  plan.ankle_roll_lower = std::max(robot.joint(Side::kLeft, JointRole::kAnkleRoll).lower,
                                   robot.joint(Side::kRight, JointRole::kAnkleRoll).lower);
  plan.ankle_roll_upper = std::min(robot.joint(Side::kLeft, JointRole::kAnkleRoll).upper,
                                   robot.joint(Side::kRight, JointRole::kAnkleRoll).upper);

  for (int j = 0; j < kJointCount; ++j) {
    const model::JointModel& joint = JointAt(robot, j);
    plan.joint_lower[j] = joint.lower, plan.joint_upper[j] = joint.upper, plan.joint_effort[j] = joint.effort_limit;
  }
  TimeScaleOptions ts = options.time_scale;
  if (ts.speed_limit <= 0.0) ts.speed_limit = robot.drive_speed_limit;
  if (options.floor == Floor::kFlat && options.offset_room > 0.0) ts.speed_limit *= kSampledSpeedShare;
  PlanOptions chosen = options;
  std::vector<double> strides;  // to try, longest first
  if (options.stride_auto && options.floor == Floor::kFlat)
    for (const double s : kStrideLadder)
      if (s < options.stride_scale) strides.push_back(s);
  strides.insert(strides.begin(), options.stride_scale);
  for (std::size_t k = 0; k < strides.size(); ++k) {
    chosen.stride_scale = strides[k];
    try {
      PlanMotion(robot, gait, chosen, ts, plan);
      break;
    } catch (const OutOfReach&) {
      if (k + 1 == strides.size()) throw;
    }
  }
  plan.stride_scale = chosen.stride_scale;
  if (options.floor == Floor::kFlat && ts.mode == TimeScaleMode::kDriveLimit) SlowFlatWalkToDriveLimit(robot, gait, chosen, ts, plan);
  if (options.floor == Floor::kFlat) RecordPeakSpeed(plan.joints);
  const std::vector<SwayEvent> events = plan.phases.SwayEvents();
  plan.sway = Sway::Build(events);
  return plan;
}

OffsetSpline ZeroBodyOffset(const GaitPlan& plan, double spacing) {
  return OffsetSpline(plan.t.front(), plan.t.back(), spacing);
}

void SetBodyOffset(GaitPlan& plan, const OffsetSpline& offset, std::vector<JointOffsetJacobian>* dq_doffset) {
  if (plan.floor != Floor::kFlat)
    throw InputError({.what = "a body offset needs the flat floor",
                      .where = "gait plan",
                      .expected = "a plan made with --floor flat",
                      .got = "the recorded floor",
                      .hint = "the sagittal balance moves the body over feet that keep their paths on the floor; "
                              "use --floor flat"});
  if (!offset.empty() && (offset.t_begin() != plan.t.front() ||
                          std::abs(offset.t_begin() + offset.spacing() * (offset.size() - 3) - plan.t.back()) >
                              1e-9 * (1.0 + plan.t.back())))
    throw InputError({.what = "the body offset does not span the gait",
                      .where = "gait plan",
                      .expected = fmt::format("knots over [{}, {}] s", plan.t.front(), plan.t.back()),
                      .got = fmt::format("{} coefficients from {} s, {} s apart", offset.size(), offset.t_begin(),
                                         offset.spacing()),
                      .hint = "the offset belongs to another gait or time scale; rerun optimize"});
  std::vector<Eigen::Vector3d> d;
  if (!offset.empty()) {
    d.reserve(plan.t.size());
    for (const double t : plan.t) d.emplace_back(offset.Evaluate(t).b, 0.0, 0.0);
  }
  FlatFloorWalk walk = RealizeFlatFloor(plan.flat, plan.biped, d, plan.body_lowering, dq_doffset);
  const TimeScale scale = plan.joints.scale;  // the plan's, not the recorded joints' the walk starts from
  plan.joints = std::move(walk.joints);
  plan.joints.scale = scale;
  RecordPeakSpeed(plan.joints);
  plan.body_offset = offset;
}

PolygonMargin SupportMargin(const Vec2& p, const std::array<Point3, 2>& soles, const SupportState& support,
                            const SoleSize& sole) noexcept {
  std::array<Vec2, 8> pts;
  int n = 0;
  for (const Side side : model::kSides) {
    if (!support.Carries(side)) continue;
    const Point3& c = soles[model::SideIndex(side)];
    for (const double sx : {-0.5, 0.5})
      for (const double sy : {-0.5, 0.5}) pts[n++] = {c.x + sx * sole.length, c.y + sy * sole.width};
  }
  PolygonMargin m;
  if (n == 0) return {-1.0, -1.0, -1.0};
  // Convex hull, counter-clockwise (Andrew's monotone chain).
  // Insertion sort by (x, y): at most 8 points.
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && (pts[j].x < pts[j - 1].x || (pts[j].x == pts[j - 1].x && pts[j].y < pts[j - 1].y)); --j)
      std::swap(pts[j], pts[j - 1]);
  std::array<Vec2, 16> hull;
  int h = 0;
  for (int i = 0; i < n; ++i) {
    while (h >= 2 && Cross(hull[h - 2], hull[h - 1], pts[i]) <= 0) --h;
    hull[h++] = pts[i];
  }
  for (int i = n - 2, lower = h + 1; i >= 0; --i) {
    while (h >= lower && Cross(hull[h - 2], hull[h - 1], pts[i]) <= 0) --h;
    hull[h++] = pts[i];
  }
  --h;  // the last point repeats the first
  // Edges are a sole's (centimetres: sqrt cannot overflow); the distance to p,
  // which can be far off, is compared squared and taken with hypot once.
  double max_out = -1e300, nearest_squared = INFINITY, nearest_x = 0.0, nearest_y = 0.0;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (int i = 0; i < h; ++i) {
    const Vec2 a = hull[i], b = hull[(i + 1) % h];
    xmin = std::min(xmin, a.x), xmax = std::max(xmax, a.x), ymin = std::min(ymin, a.y), ymax = std::max(ymax, a.y);
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const double outward = (ex * (p.y - a.y) - ey * (p.x - a.x)) / std::sqrt(len2);  // > 0 right of a->b: outside a CCW hull
    max_out = std::max(max_out, -outward);
    const double u = std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / len2, 0.0, 1.0);
    const double dx = p.x - (a.x + u * ex), dy = p.y - (a.y + u * ey), d2 = dx * dx + dy * dy;
    if (i == 0 || d2 < nearest_squared) nearest_squared = d2, nearest_x = dx, nearest_y = dy;
  }
  m.signed_distance = max_out <= 0.0 ? -max_out : -std::hypot(nearest_x, nearest_y);
  m.lateral = std::min(p.y - ymin, ymax - p.y);
  m.sagittal = std::min(p.x - xmin, xmax - p.x);
  return m;
}

void EvaluateBalance(const BipedModel& biped, const double* q, const double* qd, const double* qdd, Side support,
                     bool double_support, double* out, BalanceSample& s) noexcept {
  biped.balance[model::SideIndex(support)](q, qd, qdd, biped.params.data(), out);
  ReadBalance(biped, out, support, double_support, s);
}

void ReadBalance(const BipedModel& biped, const double* out, Side support, bool double_support,
                 BalanceSample& s) noexcept {
  using Out = k::BalanceOut;
  const double gZ = biped.gravity;
  s.F = {At(out, Out::kF_L_x), At(out, Out::kF_R_x)};
  s.S = {At(out, Out::kS_L_x), At(out, Out::kS_R_x)};
  s.cg = At(out, Out::kCG_x);
  s.v_cg = At(out, Out::kvCG_x);
  s.a_cg = At(out, Out::kaCG_x);
  s.zmp5 = {out[Out::kZMP5_x], out[Out::kZMP5_y]};
  s.zmp6 = {out[Out::kZMP6_x], out[Out::kZMP6_y]};
  s.Oz_R = out[Out::kOz_R];
  for (int j = 0; j < 2; ++j) {
    s.reaction[j] = {};
    s.contact_point[j] = {s.S[j].x, s.S[j].y, s.F[j].z - biped.sole_depth[j]};
    s.reaction_moment_x[j] = s.reaction_moment_y[j] = 0.0;
    s.contact_point_valid[j] = false;
    s.mu[j] = 0.0;
  }
  if (double_support) {
    for (int j = 0; j < 2; ++j) {
      s.reaction[j] = {out[Out::kRX_L + j], out[Out::kRY_L + j], out[Out::kRZ_L + j]};
      s.reaction_moment_x[j] = out[Out::kRZdx_L + j];
      s.reaction_moment_y[j] = out[Out::kRZdy_L + j];
      s.contact_point_valid[j] = out[Out::kcontact_ok_L + j] != 0.0;
      s.contact_point[j] = {s.F[j].x + out[Out::kdx_L + j], s.F[j].y + out[Out::kdy_L + j],
                           s.F[j].z - biped.sole_depth[j]};
      s.mu[j] = out[Out::kmu_L + j];
    }
  } else {
    const int s1 = model::SideIndex(support);
    s.reaction[s1] = At(out, Out::kRSS_x);
    s.contact_point[s1] = {s.zmp5.x, s.zmp5.y, -s.Oz_R};
    s.contact_point_valid[s1] = true;
    s.mu[s1] = out[Out::kmu_L + s1];
  }
  s.in_domain = s.a_cg.z - gZ >= biped.min_vertical_load_fraction * std::abs(gZ) &&
                std::abs(s.F[0].y - s.F[1].y) >= biped.min_foot_separation;
}

SampleBlock::SampleBlock(const BipedModel& biped)
    : num_params(biped.params.size()),
      q(kJointCount * kSampleBlock),
      qd(kJointCount * kSampleBlock),
      qdd(kJointCount * kSampleBlock),
      params(num_params * kSampleBlock),
      reactions(6 * kSampleBlock),
      contacts(6 * kSampleBlock),
      out(static_cast<std::size_t>(kSampleBlock) *
          static_cast<std::size_t>(std::max({static_cast<int>(k::BalanceOut::kCount),
                                             static_cast<int>(k::SkeletonOut::kCount),
                                             static_cast<int>(k::JointTorquesOut::kCount)}))),
      sample(kSampleBlock) {}

void SampleBlock::Set(std::size_t s, std::size_t count, const double* q_s, const double* qd_s, const double* qdd_s,
                      const double* params_s) noexcept {
  for (std::size_t j = 0; j < static_cast<std::size_t>(kJointCount); ++j) {
    q[j * count + s] = q_s[j];
    if (qd_s) qd[j * count + s] = qd_s[j];
    if (qdd_s) qdd[j * count + s] = qdd_s[j];
  }
  for (std::size_t j = 0; j < num_params; ++j) params[j * count + s] = params_s[j];
}

std::size_t SampleBlock::NextOfSupport(const std::vector<SampleResult>& samples, Side support, std::size_t& i,
                                       const double* params_s) noexcept {
  // The block's samples first: their count is the arrays' stride.
  std::size_t count = 0;
  for (; i < samples.size() && count < static_cast<std::size_t>(kSampleBlock); ++i)
    if (samples[i].support == support) sample[count++] = i;
  for (std::size_t s = 0; s < count; ++s) {
    const SampleResult& r = samples[sample[s]];
    Set(s, count, r.q.data(), r.qd.data(), r.qdd.data(), params_s);
  }
  return count;
}

namespace {

// The Balance kernel of one support leg on every sample that stands on it,
// kSampleBlock at a time, each sample read as EvaluateBalance reads it (the
// batch kernels give the per-sample kernels' bits).
void BalanceOfSupport(const GaitPlan& plan, Side support, Workspace& ws) noexcept {
  SampleBlock& b = ws.block;
  std::size_t i = 0;
  while (const std::size_t count = b.NextOfSupport(ws.samples, support, i, plan.biped.params.data())) {
    plan.biped.balance_batch[model::SideIndex(support)](static_cast<int>(count), b.q.data(), b.qd.data(), b.qdd.data(),
                                        b.params.data(), b.out.data());
    double out[k::BalanceOut::kCount];
    for (std::size_t s = 0; s < count; ++s) {
      for (std::size_t e = 0; e < static_cast<std::size_t>(k::BalanceOut::kCount); ++e) out[e] = b.Out(e, s, count);
      SampleResult& r = ws.samples[b.sample[s]];
      ReadBalance(plan.biped, out, support, r.double_support, r);
    }
  }
}

// The Skeleton kernel on every sample, kSampleBlock at a time (its batch
// form, the per-sample kernel's bits), into r.skeleton.
void SkeletonOfSamples(const GaitPlan& plan, Workspace& ws) noexcept {
  SampleBlock& b = ws.block;
  const double* params = plan.biped.params.data();
  const std::size_t n = ws.samples.size();
  for (std::size_t first = 0; first < n; first += static_cast<std::size_t>(kSampleBlock)) {
    const std::size_t count = std::min<std::size_t>(n - first, static_cast<std::size_t>(kSampleBlock));
    for (std::size_t s = 0; s < count; ++s) b.Set(s, count, ws.samples[first + s].q.data(), nullptr, nullptr, params);
    plan.biped.skeleton_batch(static_cast<int>(count), b.q.data(), b.params.data(), b.out.data());
    for (std::size_t s = 0; s < count; ++s) {
      SampleResult& r = ws.samples[first + s];
      for (int j = 0; j < 2; ++j)
        for (int p = 0; p < 7; ++p) {
          const std::size_t e = static_cast<std::size_t>(3 * (7 * j + p));
          r.skeleton[j][p] = {b.Out(e, s, count), b.Out(e + 1, s, count), b.Out(e + 2, s, count)};
        }
    }
  }
}

}  // namespace

void Analyze(const GaitPlan& plan, const SwayParameters& sway, ZmpForm form, Workspace& ws) noexcept {
  const BipedModel& biped = plan.biped;
  const double gZ = biped.gravity, m = biped.total_mass;
  const std::size_t n = plan.t.size();
  for (std::size_t i = 0; i < n; ++i) {
    SampleResult& r = ws.samples[i];
    const PhaseSample& ph = plan.phases.samples[i];
    r.t = plan.t[i];
    plan.joints.Evaluate(r.t, r.q.data(), r.qd.data(), r.qdd.data());
    AddSway(plan, plan.sway.Evaluate(r.t, sway), r.q.data(), r.qd.data(), r.qdd.data());
    r.support = ph.support;
    r.contact = {ph.contact_left, ph.contact_right};
    r.double_support = ph.double_support();
  }
  for (const Side support : model::kSides) BalanceOfSupport(plan, support, ws);
  SkeletonOfSamples(plan, ws);

  Point3 O_Fs1{};
  int prev_support = -1;
  for (std::size_t i = 0; i < n; ++i) {
    SampleResult& r = ws.samples[i];
    const double Oz_R = r.Oz_R;
    const int s1 = model::SideIndex(r.support);

    // World frame (section 4.5): the standing foot keeps its place in O; at a
    // change of support the new standing foot keeps the place it has then.
    const Point3& Fs1 = r.F[s1];
    if (prev_support < 0) {
      O_Fs1 = {Fs1.x, Fs1.y, biped.sole_depth[s1]};
    } else if (s1 != prev_support) {
      const Point3& Fold = r.F[prev_support];
      const Point3 O_R{O_Fs1.x - Fold.x, O_Fs1.y - Fold.y, O_Fs1.z - Fold.z};
      O_Fs1 = {O_R.x + Fs1.x, O_R.y + Fs1.y, O_R.z + Fs1.z};
    }
    prev_support = s1;
    r.O_R = {O_Fs1.x - Fs1.x, O_Fs1.y - Fs1.y, O_Fs1.z - Fs1.z};
    for (int j = 0; j < 2; ++j) r.O_F[j] = {r.O_R.x + r.F[j].x, r.O_R.y + r.F[j].y, r.O_R.z + r.F[j].z};
    r.O_cg = {r.O_R.x + r.cg.x, r.O_R.y + r.cg.y, r.O_R.z + r.cg.z};
    r.O_zmp5 = {r.O_R.x + r.zmp5.x, r.O_R.y + r.zmp5.y, r.O_R.z - Oz_R};
    r.O_zmp6 = {r.O_R.x + r.zmp6.x, r.O_R.y + r.zmp6.y, r.O_R.z - Oz_R};

    const Vec2& zmp = form == ZmpForm::kPointMasses ? r.zmp5 : r.zmp6;
    const PolygonMargin pm = SupportMargin(zmp, r.S, r.support_state(), biped.sole);
    r.margin = pm.signed_distance;
    r.margin_lateral = pm.lateral;
    r.margin_sagittal = pm.sagittal;

    // The foot spring (eq. 21): the standing foot fully compressed at h_min,
    // the other at h_min plus its F point's height above the standing one.
    const model::SpringModel& sp = plan.spring;
    for (int j = 0; j < 2; ++j) {
      const double h = std::min(sp.h_max, sp.h_min + (r.F[j].z - Fs1.z));
      if (j == s1) r.spring[j] = r.reaction[j].z - biped.foot_mass[j] * gZ;
      else if (h >= sp.h_max) r.spring[j] = 0.0;
      else r.spring[j] = sp.k_S * (sp.h_max - h);
    }

    const double fx = m * r.a_cg.x - r.reaction[0].x - r.reaction[1].x;
    const double fy = m * r.a_cg.y - r.reaction[0].y - r.reaction[1].y;
    const double fz = m * (r.a_cg.z - gZ) - r.reaction[0].z - r.reaction[1].z;
    r.force_residual = std::sqrt(fx * fx + fy * fy + fz * fz);
  }
}

}  // namespace bipedgen::runtime
