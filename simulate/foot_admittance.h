// The replay's controller on top of the position servos, as a walking robot's
// makes them. Position servos alone would drive a landing sole onto its
// spring's stop on the plan's schedule, wherever the servos' sag and the
// floor's give have put it, and in double support hold both feet where the
// plan has them, whatever load each takes; and nothing would hold the centre
// of pressure (CoP) to the plan's ZMP but the joints' tracking
// (docs/simulate.md). Three terms move the feet relative to the trunk, through
// each leg's Jacobian:
//
// The feet's give: each foot raised by
//   gain x (how much further its spring is compressed than planned, while the
//           plan has it off its stop: eq. 21's planned load)
//   + compliance x (its measured vertical load - the plan's reaction, while
//                   the plan shares the load between both feet)
// followed with a first-order lag, with the foot's orientation kept.
//
// The double support's CoP feedback through the trunk: while the plan stands
// on both feet and a sole carries load, the trunk is moved horizontally over
// both feet at cop_shift_rate x (measured CoP - planned ZMP), returning to its
// planned place with the time constant cop_shift_leak (also through the single
// support that follows). The CoP of the floor's force is where the whole
// robot's momentum puts it, about the CG's position less (CG height / g) x its
// acceleration: moving the trunk back when the CoP is behind the ZMP
// accelerates the CG backward and moves the CoP forward at once. The leak
// makes it act on the acceleration, not leave the trunk displaced.
#pragma once

#include <array>
#include <vector>

#include <bipedgen/runtime/analysis.h>
#include <bipedgen/simulate/engine.h>

namespace bipedgen::simulate {

struct FootAdmittanceGains {
  double spring_gain = 0.0;     // share of the spring's excess compression [1]
  double compliance = 0.0;      // [m/N]
  double lag = 0.05;            // [s]
  double cop_shift_rate = 0.0;  // [1/s]: the trunk's speed over the feet per metre of CoP error
  double cop_shift_leak = 0.3;  // [s]
  double max_cop_shift = 0.01;  // [m]: bound of the trunk's shift
  double cop_highpass = 0.0;    // [s]: the error fed back less its mean over about this long (0: all of it)
  bool active() const noexcept { return spring_gain > 0.0 || compliance > 0.0 || cop_shift_rate > 0.0; }
};

// Per leg, L then R; and the soles' centre of pressure against the plan's ZMP.
struct FootLoads {
  std::array<double, 2> planned_extension{};  // the plan's spring extension: 0 at the stop, the travel unloaded [m]
  std::array<double, 2> planned_load{};       // the plan's vertical reaction [N]
  std::array<double, 2> measured_load{};      // the floor's vertical force on the sole [N]
  bool double_support = false;  // the plan stands on both feet
  bool cop_valid = false;       // the soles carry load
  runtime::Vec2 cop;            // the measured centre of pressure of both soles, in O [m]
  runtime::Vec2 zmp;            // the plan's ZMP, in O [m]
};

class FootAdmittance {
 public:
  // nv: the engine's degrees of freedom (the Jacobians' width).
  FootAdmittance(FootAdmittanceGains gains, int nv) : gains_(gains), jacp_(3 * nv), jacr_(3 * nv) {}

  // Moves q_ref (kJointCount, q order) of each leg by the leg Jacobian of the
  // engine's current state, so that its F rises by the leg's raise and moves
  // by minus the trunk's shift, its orientation kept. No allocation.
  void Adjust(const Engine& e, const FootLoads& loads, double dt, double* q_ref);

  // The trunk's shift over the feet (x, y in O) [m].
  runtime::Vec2 cop_shift() const noexcept { return shift_; }

 private:
  FootAdmittanceGains gains_;
  std::array<double, 2> raise_{};  // [m], per leg
  runtime::Vec2 shift_{};
  runtime::Vec2 mean_error_{};  // the CoP error's low-pass (from 0), for the high-pass
  std::vector<mjtNum> jacp_, jacr_;
};

}  // namespace bipedgen::simulate
