#include <bipedgen/runtime/flat_floor.h>

#include <Eigen/LU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/leg_ik.h>

namespace bipedgen::runtime {
namespace {

using model::JointRole;
using model::Side;

using model::kSides;
constexpr double kDifferenceStep = 1e-5;  // [s], for the swing ends' rates
constexpr double kMaxLowering = 0.25;     // of l3 + l4: beyond, the walk would be a crouch
constexpr double kRateBlend = 0.1;  // [s]: a swing foot brought to rest within this of its ends
// A spring compressed or released within this share of its double support:
// a share, not a time, so that slowing the walk slows it too (a straight leg
// needs fast knees for a small vertical motion of the foot).
constexpr double kSettleShare = 0.3;
// A foot lifted over a brief touch passes this far above its spring's reach,
// its lift ramped up and down over at least kMinTouchRamp where the swing allows.
constexpr double kTouchClearance = 0.002;  // [m]
constexpr double kMinTouchRamp = 0.05;     // [s]

double Smoothstep(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }

// The quintic with value, rate and second rate p0, v0, a0 at t0 and p1, v1, a1 at t1.
struct Hermite {
  double t0 = 0, t1 = 1;
  Eigen::Vector3d p0, v0, a0, p1, v1, a1;
  Eigen::Vector3d operator()(double t) const {
    const double T = t1 - t0, u = std::clamp((t - t0) / T, 0.0, 1.0), u2 = u * u, u3 = u2 * u, u4 = u3 * u,
                 u5 = u4 * u;
    const double h0 = 1 - 10 * u3 + 15 * u4 - 6 * u5, h1 = u - 6 * u3 + 8 * u4 - 3 * u5,
                 h2 = 0.5 * u2 - 1.5 * u3 + 1.5 * u4 - 0.5 * u5, h3 = 10 * u3 - 15 * u4 + 6 * u5,
                 h4 = -4 * u3 + 7 * u4 - 3 * u5, h5 = 0.5 * u3 - u4 + 0.5 * u5;
    return h0 * p0 + T * h1 * v0 + T * T * h2 * a0 + h3 * p1 + T * h4 * v1 + T * T * h5 * a1;
  }
};

class Builder {
 public:
  Builder(const JointTrajectories& recorded, const Phases& phases, std::span<const double> t,
          const BipedModel& kernels, double spring_travel)
      : rec_(recorded), ph_(phases), t_(t), p_(kernels), travel_(spring_travel) {}

  // Every sample's body and foot targets, from the footprints.
  FlatFloorTargets Build() {
    const std::size_t n = t_.size();
    FindFootprints();
    lifts_ = FindLifts();
    FlatFloorTargets f;
    f.recorded = rec_;
    f.footprints = prints_;
    f.t.assign(t_.begin(), t_.end());
    f.body.resize(n);
    f.foot.resize(n);
    f.recorded_q.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      f.body[i] = Body(t_[i]);
      for (const Side s : kSides) f.foot[i][static_cast<int>(s)] = Target(s, static_cast<int>(i));
      double qd[kJointCount], qdd[kJointCount];
      rec_.Evaluate(t_[i], f.recorded_q[i].data(), qd, qdd);
    }
    return f;
  }

 private:
  Eigen::Vector3d RecordedF(Side s, double t) const {
    double q[kJointCount], qd[kJointCount], qdd[kJointCount];
    rec_.Evaluate(t, q, qd, qdd);
    const int leg = static_cast<int>(s);
    LegAngles th;
    std::copy(q + leg * model::kJointsPerLeg, q + (leg + 1) * model::kJointsPerLeg, th.begin());
    return EvaluateLegKinematics(p_, s, th).F;
  }

  // F with the spring compressed to its stop, and with the sole plate just
  // touching the floor (the spring at rest).
  Eigen::Vector3d OnFloor(const Footprint& f) const {
    return {f.xy.x(), f.xy.y(), p_.sole_depth[static_cast<int>(f.side)]};
  }
  Eigen::Vector3d Touching(const Footprint& f) const { return OnFloor(f) + Eigen::Vector3d(0, 0, travel_); }

  // A contact's landing or lift-off at te: the spring compressed from rest to
  // its stop (or released) in the first (last) part of the double support,
  // so that the feet are down before the support changes hands. Where no
  // complete window holds te (a recording that starts or ends inside one),
  // that share of the walk's shortest complete window, not of the cut one (a
  // recording cut late in a double support released the spring several times
  // faster than the whole walk does); of the contact where no window is complete.
  double SettleTime(const Footprint& f, double te) const {
    double shortest = std::numeric_limits<double>::infinity();
    for (const DoubleSupportWindow& w : ph_.windows) {
      if (w.t_begin <= te && te <= w.t_end) return kSettleShare * (w.t_end - w.t_begin);
      shortest = std::min(shortest, w.t_end - w.t_begin);
    }
    return kSettleShare * (ph_.windows.empty() ? f.t_end - f.t_begin : shortest);
  }

  // F while in contact: still, level, the spring compressed except while it settles.
  Eigen::Vector3d InContact(const Footprint& f, double t) const {
    double up = 0.0;
    if (f.settle_in > 0 && t < f.t_begin + f.settle_in) up = 1.0 - Smoothstep((t - f.t_begin) / f.settle_in);
    if (f.settle_out > 0 && t > f.t_end - f.settle_out)
      up = std::max(up, 1.0 - Smoothstep((f.t_end - t) / f.settle_out));
    return OnFloor(f) + Eigen::Vector3d(0, 0, travel_ * up);
  }

  // Each foot's contacts, placed where the recording's world frame (4.5) has
  // the foot when it first supports the robot (there it stands still).
  void FindFootprints() {
    const std::size_t n = t_.size();
    std::vector<Eigen::Vector2d> body(n);
    Eigen::Vector2d O_Fs1 = Eigen::Vector2d::Zero();
    std::array<std::vector<Eigen::Vector2d>, 2> F;
    for (std::size_t i = 0; i < n; ++i) {
      for (const Side s : kSides) F[static_cast<int>(s)].push_back(RecordedF(s, t_[i]).head<2>());
      const int s1 = static_cast<int>(ph_.samples[i].support);
      if (i == 0) O_Fs1 = F[s1][0];
      else if (ph_.samples[i].support != ph_.samples[i - 1].support) O_Fs1 = body[i - 1] + F[s1][i - 1];
      body[i] = O_Fs1 - F[s1][i];
    }
    for (const Side s : kSides) {
      const int j = static_cast<int>(s);
      for (std::size_t i = 0; i < n; ++i) {
        if (!OnFootprint(s, i)) continue;
        Footprint f;
        f.side = s;
        f.first = static_cast<int>(i);
        while (i + 1 < n && OnFootprint(s, i + 1)) ++i;
        f.last = static_cast<int>(i);
        f.t_begin = t_[f.first];
        f.t_end = t_[f.last];
        // A contact in which the foot never supports runs into the recording's
        // start or end: the foot is placed where the recording has it there.
        int at = f.first == 0 ? 0 : f.last + 1 == static_cast<int>(n) ? f.last : (f.first + f.last) / 2;
        for (int k = f.first; k <= f.last; ++k)
          if (ph_.samples[k].support == s) {
            at = k;
            break;
          }
        f.xy = body[at] + F[j][at];
        // None at the recording's ends: there the foot stays as it is. Done
        // before the foot takes the support, begun after it gave it up: the
        // kernels stand the supporting foot on the floor at h6.
        int took = f.last, gave = f.first;
        bool supports = false;
        for (int k = f.first; k <= f.last; ++k)
          if (ph_.samples[k].support == s) took = std::min(took, k), gave = std::max(gave, k), supports = true;
        // Settled a sample before it takes the support, released a sample
        // after it gave it up: at a change of support both feet are on the
        // floor, where the world frame (4.5) hands the standing foot over.
        // A contact that starts with the recording and never supports hands
        // nothing over: its release may have begun before the recording, so a
        // recording cut just before a lift-off starts with the spring partly
        // released rather than releasing it within a sample.
        const int settled = std::max(f.first, took - 1), released = std::min(f.last, gave + 1);
        f.settle_in = f.first == 0 ? 0.0 : std::min(SettleTime(f, f.t_begin), t_[settled] - f.t_begin);
        f.settle_out = f.last + 1 == static_cast<int>(n) ? 0.0
                       : f.first == 0 && !supports
                           ? SettleTime(f, f.t_end)
                           : std::min(SettleTime(f, f.t_end), f.t_end - t_[released]);
        prints_.push_back(f);
      }
    }
    std::sort(prints_.begin(), prints_.end(), [](const Footprint& a, const Footprint& b) { return a.first < b.first; });
    for (const Footprint& f : prints_) {
      lift_.push_back(MismatchAt(f, f.t_end, f.settle_out > 0 ? Touching(f) : OnFloor(f)));
      land_.push_back(MismatchAt(f, f.t_begin, f.settle_in > 0 ? Touching(f) : OnFloor(f)));
    }
    shortest_swing_ = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < prints_.size(); ++a)
      for (std::size_t b = a + 1; b < prints_.size(); ++b)
        if (prints_[b].side == prints_[a].side) {
          shortest_swing_ = std::min(shortest_swing_, prints_[b].t_begin - prints_[a].t_end);
          break;
        }
  }

  bool InContact(Side s, std::size_t i) const {
    return s == Side::kLeft ? ph_.samples[i].contact_left : ph_.samples[i].contact_right;
  }

  // A brief touch (runtime/phases.h) is no footprint here: the foot passes
  // above its spring's reach instead, lifted by TouchLift.
  bool OnFootprint(Side s, std::size_t i) const {
    if (!InContact(s, i)) return false;
    for (const BriefTouch& b : ph_.touches)
      if (b.side == s && b.first <= static_cast<int>(i) && static_cast<int>(i) <= b.last) return false;
    return true;
  }

  // Per touch: how far its foot is raised, and over which times.
  struct Lift {
    Side side;
    double height, t_begin, t_end, ramp;
  };
  std::vector<Lift> FindLifts() const {
    std::vector<Lift> lifts;
    for (const BriefTouch& b : ph_.touches) {
      const double clear = p_.sole_depth[static_cast<int>(b.side)] + travel_ + kTouchClearance;
      Lift l{b.side, 0.0, t_[b.first], t_[b.last], 0.0};
      for (int i = b.first; i <= b.last; ++i) l.height = std::max(l.height, clear - SwingTarget(b.side, i).z());
      // Ramps as long as the touch, within the swing (the nearest contacts of that foot).
      double before = t_.front(), after = t_.back();
      for (const Footprint& f : prints_)
        if (f.side == b.side) {
          if (f.t_end <= l.t_begin) before = std::max(before, f.t_end);
          if (f.t_begin >= l.t_end) after = std::min(after, f.t_begin);
        }
      l.ramp = std::min({std::max(l.t_end - l.t_begin, kMinTouchRamp), l.t_begin - before, after - l.t_end});
      lifts.push_back(l);
    }
    return lifts;
  }

  // The raise of foot s at t: each lift's height on its touch, smoothstep
  // ramps (C2) on either side.
  double TouchLift(Side s, double t) const {
    double up = 0.0;
    for (const Lift& l : lifts_) {
      if (l.side != s) continue;
      double w = 1.0;
      if (t < l.t_begin) w = l.ramp > 0 ? Smoothstep(std::clamp(1.0 - (l.t_begin - t) / l.ramp, 0.0, 1.0)) : 0.0;
      if (t > l.t_end) w = l.ramp > 0 ? Smoothstep(std::clamp(1.0 - (t - l.t_end) / l.ramp, 0.0, 1.0)) : 0.0;
      up = std::max(up, w * l.height);
    }
    return up;
  }

  // The footprint of foot s nearest in time to t (the one t lies in, else
  // the next, else the last).
  const Footprint* FootprintOf(Side s, double t) const {
    const Footprint* last = nullptr;
    for (const Footprint& f : prints_) {
      if (f.side != s) continue;
      if (t <= f.t_end) return last && t - last->t_end < f.t_begin - t ? last : &f;
      last = &f;
    }
    return last;
  }

  // The weight of each foot in the body's motion: 1 on the standing foot,
  // blended across a double-support window toward the leg that supports next.
  std::array<double, 2> Weights(double t) const {
    const auto& w = ph_.windows;
    Side standing = w.empty() ? ph_.samples.front().support
                              : (w.front().next == Side::kLeft ? Side::kRight : Side::kLeft);
    for (const DoubleSupportWindow& win : w) {
      if (t >= win.t_end) {
        standing = win.next;
        continue;
      }
      if (t > win.t_begin) {
        const double s = Smoothstep((t - win.t_begin) / (win.t_end - win.t_begin));
        std::array<double, 2> weight{};
        weight[static_cast<int>(win.next)] = s;
        weight[1 - static_cast<int>(win.next)] = 1.0 - s;
        return weight;
      }
      break;
    }
    std::array<double, 2> weight{};
    weight[static_cast<int>(standing)] = 1.0;
    return weight;
  }

  // R in O: each foot's footprint less its recorded F in R, weighted.
  Eigen::Vector3d Body(double t) const {
    const std::array<double, 2> w = Weights(t);
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (const Side s : kSides) {
      const double wj = w[static_cast<int>(s)];
      if (wj == 0.0) continue;
      const Footprint* f = FootprintOf(s, t);
      r += wj * (OnFloor(*f) - RecordedF(s, t));
    }
    return r;
  }

  // Where the recording has foot s in O at t: the body plus its F in R.
  Eigen::Vector3d Swing(Side s, double t) const { return Body(t) + RecordedF(s, t); }

  // How the recording's path of a foot misses its footprint at time te (the
  // contact's end or start): in place, rate and second rate (central
  // differences). The same for every swing sample, so found once a footprint.
  struct Mismatch {
    Eigen::Vector3d p, v, a;
  };
  Mismatch MismatchAt(const Footprint& f, double te, const Eigen::Vector3d& end) const {
    const double h = kDifferenceStep;
    const Eigen::Vector3d g0 = Swing(f.side, te - h), g1 = Swing(f.side, te), g2 = Swing(f.side, te + h);
    return {end - g1, (g2 - g0) / (2 * h), (g2 - 2 * g1 + g0) / (h * h)};
  }

  // The foot's place at sample i: on its footprint in contact; in the air its
  // recorded path, corrected to leave and reach its footprints at rest, and
  // lifted clear of the floor where the recording touched it.
  Eigen::Vector3d Target(Side s, int i) const {
    Eigen::Vector3d p = SwingTarget(s, i);
    if (!OnFootprint(s, i)) p.z() += TouchLift(s, t_[i]);
    return p;
  }

  Eigen::Vector3d SwingTarget(Side s, int i) const {
    const double t = t_[i];
    int before = -1, after = -1;
    for (std::size_t k = 0; k < prints_.size(); ++k) {
      const Footprint& f = prints_[k];
      if (f.side != s) continue;
      if (i >= f.first && i <= f.last) return InContact(f, t);
      if (f.last < i) before = static_cast<int>(k);
      if (f.first > i && after < 0) after = static_cast<int>(k);
    }
    // The place mismatch of each end is blended across the whole swing
    // (smoothstep: no rate at the ends); the rate mismatches are cancelled
    // within kRateBlend of each end, so the foot leaves and lands at rest.
    // Where the recording starts or ends with the foot in the air, that end
    // has no footprint to meet: the blend runs as if the swing lasted at least
    // the walk's shortest complete swing, beyond the recording's end, so that
    // a recording cut just before a landing does not jump the foot onto its
    // footprint (and all of the mismatch applies where no swing is complete).
    double ta = before >= 0 ? prints_[before].t_end : t_.front();
    double tb = after >= 0 ? prints_[after].t_begin : t_.back();
    if (before < 0) ta = std::min(ta, tb - shortest_swing_);
    if (after < 0) tb = std::max(tb, ta + shortest_swing_);
    const double blend = std::min(kRateBlend, 0.25 * (tb - ta));
    const double u = std::isinf(tb - ta) ? (before < 0 ? 1.0 : 0.0)
                                         : Smoothstep(std::clamp((t - ta) / (tb - ta), 0.0, 1.0));
    Eigen::Vector3d correction = Eigen::Vector3d::Zero();
    if (before >= 0) {
      const Mismatch& m = lift_[before];
      Hermite rate;  // the recorded rates, negated, at lift-off, to nothing a blend later
      rate.t0 = ta, rate.t1 = ta + blend;
      rate.p0 = rate.p1 = rate.v1 = rate.a1 = Eigen::Vector3d::Zero();
      rate.v0 = -m.v, rate.a0 = -m.a;
      correction += (1.0 - u) * m.p + rate(t);
    }
    if (after >= 0) {
      const Mismatch& m = land_[after];
      Hermite rate;  // nothing a blend before touch-down, to the recorded rates negated there
      rate.t0 = tb - blend, rate.t1 = tb;
      rate.p0 = rate.p1 = rate.v0 = rate.a0 = Eigen::Vector3d::Zero();
      rate.v1 = -m.v, rate.a1 = -m.a;
      correction += u * m.p + rate(t);
    }
    return Swing(s, t) + correction;
  }

  const JointTrajectories& rec_;
  const Phases& ph_;
  std::span<const double> t_;
  const BipedModel& p_;
  double travel_;
  std::vector<Footprint> prints_;
  std::vector<Mismatch> lift_, land_;  // per footprint: at its end and at its start
  double shortest_swing_ = 0;          // between two footprints of one foot [s]; infinite: none
  std::vector<Lift> lifts_;
};

// How far the body must come down for the leg to reach F_rel (in R) with
// the knee bent at least kFlatFloorMinKnee: bisection on the closed-form IK
// (the paper's layout) or on Newton's from a bent leg.
double LegLowering(const BipedModel& p, Side s, const Eigen::Vector3d& F_rel) {
  const double knee_sign = p.joint_sign[JointIndex(s, JointRole::kKnee)];
  const auto knee = [&](double down) {
    const LegTarget target{F_rel + Eigen::Vector3d(0, 0, down), 0.0};
    if (!p.paper_layout) {
      const LegIkResult r = SolveLegIk(p, s, target);
      return r.reachable ? knee_sign * r.th[3] : -1.0;
    }
    bool reachable = false;
    const LegAngles th = ClosedFormLegIk(p, s, target, &reachable);
    return reachable ? th[3] : -1.0;
  };
  if (knee(0.0) >= kFlatFloorMinKnee) return 0.0;
  double lo = 0.0, hi = p.leg_length[static_cast<int>(s)];
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (knee(mid) >= kFlatFloorMinKnee ? hi : lo) = mid;
  }
  return hi;
}

Eigen::Vector3d OffsetAt(std::span<const Eigen::Vector3d> offset, std::size_t i) {
  return offset.empty() ? Eigen::Vector3d::Zero() : offset[i];
}

}  // namespace

FlatFloorTargets FlatFloorTargetsOf(const JointTrajectories& recorded, const Phases& phases, std::span<const double> t,
                                    const BipedModel& kernels, double spring_travel) {
  return Builder(recorded, phases, t, kernels, spring_travel).Build();
}

double RequiredLowering(const FlatFloorTargets& f, const BipedModel& p,
                        std::span<const Eigen::Vector3d> offset) {
  double lowering = 0.0;
  std::size_t worst = 0;
  Side worst_side = Side::kLeft;
  for (std::size_t i = 0; i < f.t.size(); ++i) {
    const Eigen::Vector3d body = f.body[i] + OffsetAt(offset, i);
    for (const Side s : kSides) {
      const double need = LegLowering(p, s, f.foot[i][static_cast<int>(s)] - body);
      if (need > lowering) lowering = need, worst = i, worst_side = s;
    }
  }
  const double most = kMaxLowering * std::min(p.leg_length[0], p.leg_length[1]);
  if (lowering > most)
    throw OutOfReach({.what = "a foot on the flat floor is beyond its leg's reach",
                      .where = fmt::format("gait plan, {} foot, t = {} s (sample {})",
                                           worst_side == Side::kLeft ? "left" : "right", f.t[worst], worst),
                      .expected = fmt::format("footprints the legs reach with the body lowered by at most {:.3f} m "
                                              "({:.0f}% of thigh and shin)",
                                              most, 100 * kMaxLowering),
                      .got = fmt::format("the body lowered by {:.3f} m", lowering),
                      .hint = "the recording's steps are too long for this robot's legs: shorten them with "
                              "--stride-scale (auto tries down to 0.5), or use --floor recorded"});
  return lowering;
}

FlatFloorWalk RealizeFlatFloor(const FlatFloorTargets& f, const BipedModel& p,
                               std::span<const Eigen::Vector3d> offset, double lowering,
                               std::vector<JointOffsetJacobian>* dq_doffset) {
  const std::size_t n = f.t.size();
  FlatFloorWalk walk;
  walk.footprints = f.footprints;
  walk.body_lowering = lowering;
  if (dq_doffset != nullptr) dq_doffset->resize(n);
  std::array<std::vector<double>, kJointCount> q;
  for (auto& v : q) v.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = f.t[i];
    const double* qr = f.recorded_q[i].data();
    const Eigen::Vector3d R = f.body[i] + OffsetAt(offset, i) - Eigen::Vector3d(0, 0, lowering);
    for (const Side s : kSides) {
      const int leg = static_cast<int>(s);
      const LegTarget goal{f.foot[i][leg] - R, qr[leg * model::kJointsPerLeg]};
      // Without the closed form, Newton starts from the recorded pose, near the
      // goal, with the knee bent forward as far as the lowering bends it at
      // least (a straight or overstretched knee would lead it backward).
      LegAngles start;
      std::copy(qr + leg * model::kJointsPerLeg, qr + (leg + 1) * model::kJointsPerLeg, start.begin());
      const double knee_sign = p.joint_sign[JointIndex(s, JointRole::kKnee)];
      start[3] = knee_sign * std::max(knee_sign * start[3], kFlatFloorMinKnee);
      const LegIkResult r = SolveLegIk(p, s, goal, p.paper_layout ? nullptr : &start);
      if (!r.converged)
        throw InputError({.what = "a foot on the flat floor is beyond its leg's reach",
                          .where = fmt::format("gait plan, {} foot, t = {} s (sample {})",
                                               s == Side::kLeft ? "left" : "right", ti, i),
                          .expected = "the foot's place on the floor within the leg's reach",
                          .got = fmt::format("{:.4f} m from the target after {} IK steps", r.position_error,
                                             r.iterations),
                          .hint = "the recording's steps are too long for this robot's legs; take a robot with "
                                  "longer legs or a recording with shorter steps"});
      walk.max_ik_error = std::max(walk.max_ik_error, r.position_error);
      for (int k = 0; k < model::kJointsPerLeg; ++k) {
        q[leg * model::kJointsPerLeg + k][i] = r.th[k];
        walk.max_joint_change = std::max(walk.max_joint_change, std::abs(r.th[k] - qr[leg * model::kJointsPerLeg + k]));
      }
      if (dq_doffset != nullptr) {
        // The foot held (F and orientation) while R moves by d: J dth = (-d, 0).
        // Column by column: Eigen's fixed-size vector solves, not its generic matrix ones.
        const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(r.jacobian);
        for (int c = 0; c < 3; ++c)
          (*dq_doffset)[i].block<model::kJointsPerLeg, 1>(leg * model::kJointsPerLeg, c) =
              -lu.solve(Eigen::Matrix<double, 6, 1>::Unit(c));
      }
    }
  }
  walk.joints = f.recorded;
  for (const Side s : kSides) {
    const auto at = [s](JointRole r) { return JointIndex(s, r); };
    if (!p.paper_layout) {
      // Another layout keeps its feet level at the samples, where the IK put them.
      for (int k = 0; k < model::kJointsPerLeg; ++k)
        walk.joints.joint[at(static_cast<JointRole>(k))] = SmoothingSpline::Fit(f.t, q[at(static_cast<JointRole>(k))], 0.0);
      continue;
    }
    for (const JointRole r : {JointRole::kHipYaw, JointRole::kHipRoll, JointRole::kHipPitch, JointRole::kKnee})
      walk.joints.joint[at(r)] = SmoothingSpline::Fit(f.t, q[at(r)], 0.0);
    // The feet level at every time, not only at the samples.
    walk.joints.joint[at(JointRole::kAnklePitch)] =
        SmoothingSpline::Combination(walk.joints.joint[at(JointRole::kHipPitch)], -1.0,
                                     walk.joints.joint[at(JointRole::kKnee)], -1.0, q[at(JointRole::kAnklePitch)]);
    walk.joints.joint[at(JointRole::kAnkleRoll)] =
        SmoothingSpline::Combination(walk.joints.joint[at(JointRole::kHipRoll)], -1.0,
                                     walk.joints.joint[at(JointRole::kHipRoll)], 0.0, q[at(JointRole::kAnkleRoll)]);
  }
  return walk;
}

FlatFloorWalk PutOnFlatFloor(const JointTrajectories& recorded, const Phases& phases, std::span<const double> t,
                             const BipedModel& kernels, const BodyOffset& offset, double spring_travel) {
  const FlatFloorTargets f = FlatFloorTargetsOf(recorded, phases, t, kernels, spring_travel);
  std::vector<Eigen::Vector3d> d;
  if (offset)
    for (const double ti : t) d.push_back(offset(ti));
  return RealizeFlatFloor(f, kernels, d, RequiredLowering(f, kernels, d));
}

}  // namespace bipedgen::runtime
