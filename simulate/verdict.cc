#include <bipedgen/simulate/verdict.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <bipedgen/simulate/engine.h>

namespace bipedgen::simulate {
namespace {

using model::Side;

const char* SideName(Side s) { return s == Side::kLeft ? "left" : "right"; }

// The edge a tilted sole rests on: the lowest two corners of its lower face.
// A corner (sx lx/2, sy wy/2) of a sole turned by roll then pitch is at height
// -sin(pitch) sx lx/2 + cos(pitch) sin(roll) sy wy/2 above its centre.
std::string Edge(const model::FootModel& foot, Side side, double roll, double pitch) {
  struct Corner {
    int sx, sy;
    double z;
  };
  std::array<Corner, 4> c;
  int k = 0;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      c[k++] = {sx, sy, -std::sin(pitch) * sx * foot.length_x / 2 + std::cos(pitch) * std::sin(roll) * sy * foot.width_y / 2};
  std::sort(c.begin(), c.end(), [](const Corner& a, const Corner& b) { return a.z < b.z; });
  if (c[0].sx == c[1].sx) return fmt::format("{} {}", SideName(side), c[0].sx > 0 ? "toe" : "heel");
  const bool outer = (c[0].sy > 0) == (side == Side::kLeft);  // +y is the left foot's outer side
  return fmt::format("{} {} edge", SideName(side), outer ? "outer" : "inner");
}

}  // namespace

const char* KindName(SimEvent::Kind k) {
  switch (k) {
    case SimEvent::Kind::kTip: return "tipping";
    case SimEvent::Kind::kSlip: return "slipping";
    case SimEvent::Kind::kEarlyStrike: return "early strike";
  }
  return "?";
}

VerdictTracker::VerdictTracker(const model::RobotModel& robot, const SimulationOptions& options)
    : robot_(robot), options_(options) {}

bool VerdictTracker::TrunkFell(const Engine& e) const noexcept {
  const double zz = e.data()->xmat[9 * e.trunk_body() + 8];
  return zz < std::cos(options_.fall_tilt);
}

void VerdictTracker::Fall(const Engine& e, double t) {
  fell_ = true;
  fall_time_ = t;
  // The trunk's z axis in world axes: where its top has gone.
  const mjtNum* xm = e.data()->xmat + 9 * e.trunk_body();
  const double x = xm[2], y = xm[5];
  direction_ = std::abs(x) >= std::abs(y) ? (x > 0 ? "forward" : "backward") : (y > 0 ? "left" : "right");
}

void VerdictTracker::Observe(const runtime::SampleResult& plan, const SimSample& s) {
  // Quiet: the trunk and every loaded sole within half the tip angle of level
  // (half, so that a tilt hovering at the threshold does not reset the chain).
  bool quiet = s.trunk_tilt < 0.5 * options_.tip_angle;
  const double travel = robot_.spring.h_max - robot_.spring.h_min;
  for (int j = 0; j < 2; ++j) {
    const Side side = static_cast<Side>(j);
    // The angle between the sole's normal and vertical, from its roll and pitch.
    const double tilt = std::acos(std::clamp(std::cos(s.foot_tilt_x[j]) * std::cos(s.foot_tilt_y[j]), -1.0, 1.0));
    const double x = s.sole[j].x, y = s.sole[j].y;
    if (s.contact[j] && tilt >= 0.5 * options_.tip_angle) quiet = false;
    if (!s.contact[j]) {
      loaded_[j] = tipping_[j] = slipped_[j] = false;
    } else {
      max_loaded_tilt_ = std::max(max_loaded_tilt_, tilt);
      if (!loaded_[j]) anchor_[j] = {x, y};
      loaded_[j] = true;
      if (tilt > options_.tip_angle && !tipping_[j]) {
        tipping_[j] = true;
        const std::string edge = Edge(robot_.leg(side).foot, side, s.foot_tilt_x[j], s.foot_tilt_y[j]);
        events_.push_back(
            {SimEvent::Kind::kTip, s.t, side, fmt::format("tilted {:.1f} deg, over the {}", tilt / kRadPerDeg, edge), edge});
      } else if (tilt < 0.5 * options_.tip_angle) {
        tipping_[j] = false;
      }
      const double slide = std::hypot(x - anchor_[j][0], y - anchor_[j][1]);
      if (slide > options_.slip_distance && !slipped_[j]) {
        slipped_[j] = true;
        events_.push_back({SimEvent::Kind::kSlip, s.t, side, fmt::format("slid {:.1f} mm while loaded", slide * 1e3), ""});
      }
    }
    // The plan keeps this foot in the air, beyond its spring's reach of the floor.
    const double beyond = plan.F[j].z - plan.F[model::SideIndex(plan.support)].z - travel;
    if (plan.contact[j]) {
      struck_[j] = false;
    } else if (s.contact[j] && beyond > options_.strike_height && !struck_[j]) {
      struck_[j] = true;
      events_.push_back({SimEvent::Kind::kEarlyStrike, s.t, side,
                         fmt::format("loaded while the plan has it {:.1f} mm beyond its spring's reach", beyond * 1e3), ""});
    }
  }
  if (quiet) last_quiet_ = s.t;
}

Verdict VerdictTracker::Result() const {
  Verdict v;
  v.stands = !fell_;
  if (!fell_) return v;
  v.fall_time = fall_time_;
  v.direction = direction_;
  for (const SimEvent& ev : events_) {
    if (ev.t > fall_time_) break;
    if (ev.t <= last_quiet_) continue;
    if (!v.has_cause) v.has_cause = true, v.cause = ev;
    if (ev.kind == SimEvent::Kind::kTip && v.edge.empty()) v.edge = ev.edge;
  }
  return v;
}

}  // namespace bipedgen::simulate
