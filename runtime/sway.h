// The lateral sway (section 4.3): th2L = th2R = th2, th6j = -th2j (eq. 3), a
// sinusoid phase-locked to the detected gait. Its phase phi(t) is a C2
// spline through phi(t_k) = k pi at the middle t_k of each double-support
// window, so the sway stays smooth (continuous qd and qdd) across steps of
// different length:
//   th2(t) = -sigma_0 A(t) cos(phi(t) - delta)
// sigma_0 = +1 when the leg that supports next after t_0 is the left one; a
// positive amplitude inclines the robot toward the leg that supports next
// (th2 < 0 moves the feet to -y in R, so the body over the left foot).
// delta = 0 is the paper's choice (largest inclination in the middle of
// double support); delta = pi/2 moves it half a step later, to the middle of
// single support, toward the standing leg.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include <bipedgen/model/robot_model.h>

namespace bipedgen::runtime {

// The middle of a double-support window and the leg that supports next.
struct SwayEvent {
  double time = 0.0;  // robot time [s]
  model::Side toward = model::Side::kLeft;
};

// One amplitude for the whole gait, or one per event: A(t) then blends the
// two neighbouring events' amplitudes with the quintic smoothstep (C2, zero
// first and second derivatives at the events), so each sample depends on two
// amplitudes only and the optimizer's Jacobian stays sparse.
struct SwayParameters {
  std::vector<double> amplitude{0.0};  // [rad]
  double phase = 0.0;                  // delta [rad]
};

struct SwayValue {
  double q = 0.0, qd = 0.0, qdd = 0.0;  // th2 and its rates; th6 = -th2
};

class Sway {
 public:
  Sway() = default;
  // Throws InputError for fewer than two events, times not increasing, or
  // events that do not alternate between the legs.
  static Sway Build(std::span<const SwayEvent> events);

  SwayValue Evaluate(double t, const SwayParameters& p) const noexcept;
  // d(th2, th2d, th2dd)/d(parameter): parameters 0 .. n_amplitudes-1 are the
  // amplitudes, n_amplitudes is the phase delta.
  SwayValue Derivative(double t, const SwayParameters& p, int parameter) const noexcept;
  // The amplitudes th2(t) depends on (all others have zero derivative): with
  // one per event, events k and k+1 around t; with one, just 0.
  std::pair<int, int> AmplitudesAt(double t, std::size_t n_amplitudes) const noexcept;

  int num_events() const noexcept { return static_cast<int>(times_.size()); }
  std::span<const double> event_times() const noexcept { return times_; }
  double sigma0() const noexcept { return sigma0_; }
  // The number of amplitudes SwayParameters may carry: 1 or num_events().
  bool ValidAmplitudeCount(std::size_t n) const noexcept { return n == 1 || n == times_.size(); }

 private:
  // A natural cubic spline through (times_, y): values, first and second derivatives.
  struct Cubic {
    std::vector<double> y, m;  // values and second derivatives at the knots
  };
  Cubic Fit(std::span<const double> y) const;
  void Eval(const Cubic& c, double t, double& v, double& vd, double& vdd) const noexcept;

  struct Amplitude {
    double a = 0, ad = 0, add = 0;
  };
  Amplitude AmplitudeAt(double t, const SwayParameters& p) const noexcept;

  std::vector<double> times_;
  double sigma0_ = 1.0;
  // The weight of amplitude k at t and its two time derivatives.
  void Weight(int k, double t, double& w, double& wd, double& wdd) const noexcept;

  Cubic phase_;  // phi(t_k) = k pi
};

}  // namespace bipedgen::runtime
