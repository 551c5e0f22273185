// A cubic smoothing spline (Reinsch 1967) for one recorded joint angle over time.
// The joint kernels need q, qd and qdd; a C2 spline gives all three without
// numerical differentiation, and smoothing keeps the noise of the recording out
// of qdd (docs/motion.md).
#pragma once

#include <span>
#include <vector>

namespace bipedgen::runtime {

// f minimises  sum_i (y_i - f(t_i))^2 + lambda * integral f''(t)^2 dt  over all
// C2 functions; the minimiser is a natural cubic spline with knots at the t_i
// (f'' = 0 at both ends). lambda has units [time^3]; lambda = 0 interpolates, and
// lambda -> infinity tends to the least-squares straight line.
class SmoothingSpline {
 public:
  struct Value {
    double q = 0.0;    // f(t)
    double qd = 0.0;   // f'(t)
    double qdd = 0.0;  // f''(t)
  };
  // The largest |f'| over [t_first, t_last] and where it is reached.
  struct Peak {
    double speed = 0.0;  // max |f'|, >= 0
    double t = 0.0;
  };

  // An empty spline (needed for arrays of splines): Evaluate gives zeros. Only
  // Fit and FitToResidual make a usable one.
  SmoothingSpline() = default;

  // Fits with a given lambda (lambda = 0: the interpolating natural cubic spline).
  // Throws InputError for: t and y of different sizes, fewer than 4 points, t not
  // strictly increasing, a non-finite t or y, lambda < 0 or non-finite.
  static SmoothingSpline Fit(std::span<const double> t, std::span<const double> y, double lambda);

  // Fits with the lambda whose RMS residual sqrt(mean((y_i - f(t_i))^2)) equals
  // target_rms (same units as y), found by bisection on log(lambda): deterministic,
  // at most 60 fits after bracketing, the RMS within 1e-10 relative of the target
  // unless the bracket closes first. target_rms = 0 interpolates (lambda = 0). If
  // even the straight line (the largest lambda tried) is within the target, that
  // lambda is returned. Throws InputError as Fit, and for target_rms < 0 or
  // non-finite.
  static SmoothingSpline FitToResidual(std::span<const double> t, std::span<const double> y,
                                       double target_rms);

  // f, f', f'' at t. Outside [t_first, t_last] f continues as the straight line
  // of its end (natural ends: f'' = 0 there). O(log n), no allocation.
  Value Evaluate(double t) const noexcept;

  // The largest |f'| over the knot span, exact: on each interval f' is a
  // quadratic, so its extremes are at the ends or where f'' = 0. Outside the span
  // |f'| is the end slope, so this bounds |f'| everywhere. O(n).
  Peak MaxAbsSpeed() const noexcept;

  // The same curve on a new time axis: g(t') = f(t_first + (t' - new_t_first) /
  // factor), so g' = f' / factor and g'' = f'' / factor^2. g is exactly the
  // smoothing spline of the same data on the scaled knots with lambda * factor^3
  // (the penalty integral scales by factor^-3), so no refit is needed and the
  // residuals are unchanged. Precondition: factor > 0 and finite.
  SmoothingSpline TimeScaled(double new_t_first, double factor) const;

  // ca a + cb b on the same knots (a cubic spline again, C2), with its
  // residuals against y. For joints tied by an identity (th5 = -th3 - th4,
  // eq. 1), so the identity holds exactly at every time, not only at the knots.
  // lambda() is 0 for a combination. Precondition: a and b share their knots.
  static SmoothingSpline Combination(const SmoothingSpline& a, double ca, const SmoothingSpline& b, double cb,
                                     std::span<const double> y);

  double lambda() const noexcept { return lambda_; }
  double max_abs_residual() const noexcept { return max_abs_residual_; }  // max |y_i - f(t_i)|
  double rms_residual() const noexcept { return rms_residual_; }
  double t_first() const noexcept { return t_.empty() ? 0.0 : t_.front(); }
  double t_last() const noexcept { return t_.empty() ? 0.0 : t_.back(); }
  int size() const noexcept { return static_cast<int>(t_.size()); }  // number of knots

 private:
  // Value, slope and curvature on interval i (t_[i] <= t <= t_[i + 1]).
  Value EvaluateOnInterval(int i, double t) const noexcept;

  std::vector<double> t_;      // knot times, strictly increasing
  std::vector<double> f_;      // f(t_i)
  std::vector<double> gamma_;  // f''(t_i); gamma_ is 0 at both ends
  double lambda_ = 0.0;
  double max_abs_residual_ = 0.0;
  double rms_residual_ = 0.0;
};

// The interpolating natural cubic spline's (Fit with lambda = 0) first and
// second derivatives at its knots, for data y at knots t (at least 2):
// linear in y, so it also propagates a change of the data. work holds 2 n
// doubles. No allocation.
void NaturalSplineRates(std::span<const double> t, std::span<const double> y, std::span<double> yd,
                        std::span<double> ydd, std::span<double> work) noexcept;

// NaturalSplineRates for many data on one grid of knots: the grid's part of
// Thomas' algorithm (steps, pivots, the eliminated super-diagonal) done once,
// so each data costs multiplications only. The same rates to rounding (it
// multiplies by reciprocals where NaturalSplineRates divides).
class NaturalSplineGrid {
 public:
  NaturalSplineGrid() = default;
  explicit NaturalSplineGrid(std::span<const double> t);  // at least 2 knots
  std::size_t size() const noexcept { return h_.size() + 1; }
  // yd and ydd for y, each of size(). No allocation.
  void Rates(std::span<const double> y, std::span<double> yd, std::span<double> ydd) const noexcept;

 private:
  std::vector<double> h_, inv_h_;         // per interval
  std::vector<double> c_, inv_pivot_;     // per knot
};

}  // namespace bipedgen::runtime
