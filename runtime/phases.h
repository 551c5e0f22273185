// Motion phases (section 4.2): which leg supports, which feet touch the
// ground, and the double-support windows, from the F points' heights in R.
#pragma once

#include <span>
#include <vector>

#include "model/robot_model.h"
#include "runtime/sway.h"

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

struct Phases {
  std::vector<PhaseSample> samples;
  std::vector<DoubleSupportWindow> windows;  // complete ones: single support on both sides
  std::vector<SwayEvent> SwayEvents() const;
};

// A foot is in contact while its F point is within `contact_travel` above the
// standing foot's (the spring's travel h_max - h_min: eq. 21 carries load over
// that range). z_F: heights of F_L and F_R in R at the sample times.
// Throws InputError for heights that are not finite or not one per time, and
// when the support never changes (no step), the recording
// has no complete double-support window, a foot never lifts, or a double
// support does not hand the support to the other leg (a foot touches down and
// lifts again under the same standing leg): the sway is locked to steps.
Phases DetectPhases(std::span<const double> t, std::span<const double> z_FL, std::span<const double> z_FR,
                    double contact_travel);

}  // namespace bipedgen::runtime
