// The values of Constant nodes: exact rationals while they fit in int64,
// doubles otherwise, always normalised so that equal values have equal
// fields (expr.h, "Canonical forms"). Internal to derive/symbolic.
#pragma once

#include <cstdint>

namespace bipedgen::symbolic::internal {

__extension__ typedef __int128 Int128;  // exact products and sums of int64 rationals

// A constant's value: exact rational when possible, double otherwise. Always
// normalised (see Normalise/FromDouble) so equal values have equal fields.
struct Number {
  bool rational = true;
  std::int64_t num = 0;
  std::int64_t den = 1;
  double value = 0.0;
};

inline constexpr std::int64_t kMaxDecimalDenominator = 1000000;

// num/den reduced, exact while it fits in int64 (else the double it equals).
Number Normalise(Int128 num, Int128 den);
double RationalValue(std::int64_t num, std::int64_t den);
Number ExactRational(std::int64_t num, std::int64_t den);
// The canonical constant of v: a rational p/q (q <= kMaxDecimalDenominator)
// when v is the nearest double of one, else v itself (expr.h).
Number FromDouble(double v);
bool IsZeroNumber(const Number& n);
bool IsOneNumber(const Number& n);
bool IsNegative(const Number& n);
// Exact while the result fits in int64, then double.
Number AddNumbers(const Number& a, const Number& b);
Number MulNumbers(const Number& a, const Number& b);
Number NegNumber(const Number& a);
Number AbsNumber(const Number& a);
Number InvNumber(const Number& a);
Number PowNumber(Number a, int n);
// 1 if a < b.
bool LessNumbers(const Number& a, const Number& b);

}  // namespace bipedgen::symbolic::internal
