// Feet that give way under load, as a walking robot's controller makes them:
// position servos alone would drive a landing sole onto its spring's stop on
// the plan's schedule, wherever the servos' sag and the floor's give have put
// it, and in double support hold both feet where the plan has them, whatever
// load each takes. The load then arrives as an impact and the two legs fight
// (docs/simulate.md). This raises each foot, relative to the trunk, by
//   gain x (how much further its spring is compressed than planned, while the
//           plan has it off its stop: eq. 21's planned load)
//   + compliance x (its measured vertical load - the plan's reaction, while
//                   the plan shares the load between both feet)
// followed with a first-order lag, realised by the leg's Jacobian with the
// foot's orientation kept.
//
// And, in double support, a centre-of-pressure controller (force
// distribution): the measured CoP of both soles, low-pass filtered, against
// the plan's ZMP. Its error along the line between the soles moves the load
// from one foot to the other: the feet's height difference is integrated from
// it (split_rate), the overloaded side raised and the other lowered by half
// each. Across that line no load split can move the CoP, and each loaded sole
// is turned instead (its ankle's admittance), so that it presses its CoP
// toward the plan's: the soles' tilt relative to the trunk is integrated from
// that part of the error (tilt_rate), weighted by each sole's share of the
// load. Both are held while a sole is unloaded and return to zero with the
// release time while the plan stands on one foot.
#pragma once

#include <array>
#include <vector>

#include "runtime/analysis.h"
#include "simulate/engine.h"

namespace bipedgen::simulate {

struct FootAdmittanceGains {
  double spring_gain = 0.0;  // share of the spring's excess compression [1]
  double compliance = 0.0;   // [m/N]
  double lag = 0.05;         // [s]
  // The double support's CoP control; both 0: off.
  double split_rate = 0.0;   // [m/s per m]: height difference rate per CoP error along the soles' line
  double tilt_rate = 0.0;    // [rad/s per m]: sole tilt rate per CoP error across it
  double cop_filter = 0.005; // [s]: low-pass time constant of the measured CoP error
  double release = 0.1;      // [s]: the offsets' return to zero in single support
  double max_split = 0.005;  // [m]: bound of the height difference
  double max_tilt = 0.05;    // [rad]: bound of each sole's tilt
  // The double support's force distribution; both 0: off.
  double force_rate = 0.0;   // [m/s per N]: height difference rate per N of the feet's load difference error
  double torque_rate = 0.0;  // [rad/s per N m]: sole tilt rate per N m of its moment error about its wanted CoP
  double leak = 0.5;         // [s]: while both soles are loaded, the distribution's offsets return to zero this slowly
  double cop_inset = 0.6;    // a sole's wanted CoP stays within this share of its half length and half width
  // The trunk's attitude: both feet turned, relative to the trunk and about its
  // origin, by gain x the trunk's roll and pitch + rate x their integral.
  double attitude_gain = 0.0;  // [1]
  double attitude_rate = 0.0;  // [1/s]
  bool attitude() const noexcept { return attitude_gain > 0.0 || attitude_rate > 0.0; }
  bool cop_control() const noexcept { return split_rate > 0.0 || tilt_rate > 0.0 || distribution(); }
  bool distribution() const noexcept { return force_rate > 0.0 || torque_rate > 0.0; }
  bool active() const noexcept { return spring_gain > 0.0 || compliance > 0.0 || cop_control() || attitude(); }
};

// Per leg, L then R; and the soles' centre of pressure against the plan's ZMP.
struct FootLoads {
  std::array<double, 2> planned_extension{};  // the plan's spring extension: 0 at the stop, the travel unloaded [m]
  std::array<double, 2> planned_load{};       // the plan's vertical reaction [N]
  std::array<double, 2> measured_load{};      // the floor's vertical force on the sole [N]
  std::array<runtime::Vec2, 2> measured_cop{};  // each sole's own centre of pressure, where it carries load [m]
  bool double_support = false;  // the plan stands on both feet
  bool cop_valid = false;       // the soles carry load
  runtime::Vec2 cop;            // the measured centre of pressure of both soles, in O [m]
  runtime::Vec2 zmp;            // the plan's ZMP, in O [m]
  double min_load = 0.0;        // a sole below this vertical force is unloaded [N]
};

class FootAdmittance {
 public:
  // nv: the engine's degrees of freedom (the Jacobians' width); the soles'
  // length (x) and width (y) [m].
  FootAdmittance(FootAdmittanceGains gains, int nv, double sole_length, double sole_width)
      : gains_(gains), jacp_(3 * nv), jacr_(3 * nv), half_{sole_length / 2, sole_width / 2} {}

  // Moves q_ref (kJointCount, q order) of each leg by the leg Jacobian of the
  // engine's current state, so that its F rises by the leg's raise and the
  // sole turns by its tilt. No allocation.
  void Adjust(const Engine& e, const FootLoads& loads, double dt, double* q_ref);

  // The CoP controller's state: the feet's height difference (R minus L) [m]
  // and each sole's tilt about x and y [rad].
  double split() const noexcept { return split_; }
  const std::array<std::array<double, 2>, 2>& tilt() const noexcept { return tilt_; }

 private:
  void ControlCop(const Engine& e, const FootLoads& loads, double dt);
  void Distribute(const Engine& e, const FootLoads& loads, double dt);

  FootAdmittanceGains gains_;
  std::array<double, 2> raise_{};  // [m], per leg
  std::vector<mjtNum> jacp_, jacr_;
  runtime::Vec2 error_{};          // the filtered CoP - ZMP [m]
  bool error_valid_ = false;
  double split_ = 0.0;
  std::array<std::array<double, 2>, 2> tilt_{};
  runtime::Vec2 half_;  // the soles' half length and half width [m]
  std::array<double, 2> attitude_integral_{};  // of the trunk's roll and pitch [rad s]
};

}  // namespace bipedgen::simulate
