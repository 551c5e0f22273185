// Motion phases (section 4.2): which leg supports, which feet touch the
// ground, and the double-support windows, from the F points' heights in R.
#pragma once

#include <span>
#include <vector>

#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/sway.h>

namespace bipedgen::runtime {

struct PhaseSample {
  model::Side support = model::Side::kLeft;  // s1: z_FL <= z_FR means L supports
  bool contact_left = false, contact_right = false;
  bool double_support() const noexcept { return contact_left && contact_right; }
};

struct DoubleSupportWindow {
  int first = 0, last = 0;      // sample indices, inclusive
  double t_begin = 0, t_end = 0;  // [s]
  model::Side next = model::Side::kLeft;  // the leg that is the only support afterwards
  double middle() const noexcept { return 0.5 * (t_begin + t_end); }
};

// A swing foot that comes within the spring's travel of the ground and leaves
// it again under the same standing leg: its spring carries load, but it hands
// nothing over, so it is not a step. Real recordings do this before heel strike.
struct BriefTouch {
  model::Side side = model::Side::kLeft;  // the touching foot
  int first = 0, last = 0;                // sample indices, inclusive
  double t_begin = 0, t_end = 0;          // [s]
};

struct Phases {
  std::vector<PhaseSample> samples;
  std::vector<DoubleSupportWindow> windows;  // complete hand-overs: single support on both sides
  std::vector<BriefTouch> touches;           // double supports that hand nothing over
  std::vector<SwayEvent> SwayEvents() const;
};

// The contact rule's dead band: a foot's height crossing the travel counts
// only if it goes this far past it before crossing back, so that
// sub-millimetre wiggles at the threshold neither make nor break a double
// support; the crossings that count keep their times.
inline constexpr double kContactHysteresis = 0.0005;  // [m]

// A foot is in contact while its F point is within `contact_travel` above the
// standing foot's (the spring's travel h_max - h_min: eq. 21 carries load over
// that range), with the dead band above. z_F: heights of F_L and F_R in R at
// the sample times. Double supports before the first and after the last
// single support (a recording that starts or ends inside one) are contacts but
// not windows. Throws InputError for heights that are not finite or not one
// per time, and when the support never changes (no step), the recording has
// no complete hand-over, or a foot never lifts: the sway is locked to steps.
Phases DetectPhases(std::span<const double> t, std::span<const double> z_FL, std::span<const double> z_FR,
                    double contact_travel);

}  // namespace bipedgen::runtime
