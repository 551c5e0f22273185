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
#pragma once

#include <array>

#include <bipedgen/simulate/engine.h>

namespace bipedgen::simulate {

struct FootAdmittanceGains {
  double spring_gain = 0.0;  // share of the spring's excess compression [1]
  double compliance = 0.0;   // [m/N]
  double lag = 0.05;         // [s]
  bool active() const noexcept { return spring_gain > 0.0 || compliance > 0.0; }
};

// Per leg, L then R.
struct FootLoads {
  std::array<double, 2> planned_extension{};  // the plan's spring extension: 0 at the stop, the travel unloaded [m]
  std::array<double, 2> planned_load{};       // the plan's vertical reaction [N]
  std::array<double, 2> measured_load{};      // the floor's vertical force on the sole [N]
};

class FootAdmittance {
 public:
  explicit FootAdmittance(FootAdmittanceGains gains) : gains_(gains) {}

  // Moves q_ref (kJointCount, q order) of each leg by the leg Jacobian of the
  // engine's current state, so that its F rises by the leg's raise.
  void Adjust(const Engine& e, const FootLoads& loads, double dt, double* q_ref);

 private:
  FootAdmittanceGains gains_;
  std::array<double, 2> raise_{};  // [m], per leg
};

}  // namespace bipedgen::simulate
