// The sagittal balance's variable: the body's forward offset over the feet,
// b(t) along x of O, as a uniform cubic B-spline (C2, so the legs' IK gives C2
// joints). Each coefficient moves b only over four knot intervals, so a
// sample's ZMP depends on four of them: the optimizer's Jacobian stays sparse.
#pragma once

#include <array>
#include <span>
#include <vector>

namespace bipedgen::runtime {

class OffsetSpline {
 public:
  struct Value {
    double b = 0, bd = 0, bdd = 0;  // [m], [m/s], [m/s^2]
  };
  // The four coefficients that act at one time, and their basis functions'
  // values and first and second time derivatives there.
  struct Basis {
    int first = 0;
    std::array<double, 4> w{}, wd{}, wdd{};
  };

  // None: b = 0 everywhere.
  OffsetSpline() = default;
  // Knots on [t_begin, t_end] at most spacing apart (the span divided into
  // whole intervals), every coefficient 0. Throws InputError for a spacing
  // that is not positive and finite or an empty span.
  OffsetSpline(double t_begin, double t_end, double spacing);

  bool empty() const noexcept { return c_.empty(); }
  int size() const noexcept { return static_cast<int>(c_.size()); }
  double t_begin() const noexcept { return t0_; }
  double spacing() const noexcept { return h_; }  // the knots' actual spacing [s]
  std::span<const double> coefficients() const noexcept { return c_; }
  // Throws InputError unless there are size() finite values.
  void SetCoefficients(std::span<const double> c);
  // The coefficient whose basis function peaks nearest t.
  int NearestCoefficient(double t) const noexcept;

  // Outside the span the end intervals' cubics are clamped to the span's ends.
  Basis BasisAt(double t) const noexcept;
  Value Evaluate(double t) const noexcept;

 private:
  double t0_ = 0, h_ = 0;
  int intervals_ = 0;
  std::vector<double> c_;
};

}  // namespace bipedgen::runtime
