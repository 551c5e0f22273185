// A nonlinear program stated once, independent of any solver (ifopt's pattern):
//   minimise f(x)  subject to  g_lower <= g(x) <= g_upper,  x_lower <= x <= x_upper
// with the objective's gradient and the constraints' sparse Jacobian. Each
// solver adapter (ipopt_backend.h, nlopt_backend.h) is a thin free function
// over this interface; the problem knows none of them.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

namespace bipedgen::optimize {

// A missing bound. The adapters translate it into their solver's convention.
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The non-zero entries of the constraint Jacobian, (rows[k], cols[k]) for the
// k-th value JacobianValues writes. Fixed for the problem's life.
struct SparsityPattern {
  std::vector<int> rows, cols;
  int size() const noexcept { return static_cast<int>(rows.size()); }
};

// Evaluations are not const: a problem may cache work done at the last x
// (the sway problem analyses the gait once per point for all four queries).
// Spans have the sizes the counts give; the callers guarantee it.
class Nlp {
 public:
  virtual ~Nlp() = default;

  virtual int num_variables() const noexcept = 0;
  virtual int num_constraints() const noexcept = 0;
  virtual void VariableBounds(std::span<double> lower, std::span<double> upper) const = 0;
  virtual void ConstraintBounds(std::span<double> lower, std::span<double> upper) const = 0;
  virtual void InitialPoint(std::span<double> x) const = 0;

  virtual double Objective(std::span<const double> x) = 0;
  virtual void ObjectiveGradient(std::span<const double> x, std::span<double> gradient) = 0;
  virtual void Constraints(std::span<const double> x, std::span<double> g) = 0;
  // The values of the rows in rows (ascending), in that order; a working set
  // (working_set.h) asks for its rows only. The default computes every row
  // and picks; a problem may compute fewer.
  virtual void ConstraintsOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> g);
  virtual const SparsityPattern& JacobianStructure() const noexcept = 0;
  virtual void JacobianValues(std::span<const double> x, std::span<double> values) = 0;
  // The values of the entries whose row is in rows (ascending), in the order
  // of JacobianStructure; a working set (working_set.h) asks for its rows only.
  // The default computes every entry and picks; a problem may compute fewer.
  virtual void JacobianValuesOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> values);

  // For reports: "amplitude", "phase", "margin", ...
  virtual std::string VariableName(int i) const;  // "x<i>" unless overridden
};

// The largest violation of the variable and constraint bounds at x, in the
// constraints' own units (0 when x is feasible).
double MaxViolation(Nlp& nlp, std::span<const double> x);

}  // namespace bipedgen::optimize
