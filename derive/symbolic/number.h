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
// The canonical constant of v: a rational p/q (q <= kMaxDecimalDenominator)
// when v is the nearest double of one, else v itself (expr.h).
Number FromDouble(double v);
Number NegNumber(const Number& a);
Number AbsNumber(const Number& a);
Number InvNumber(const Number& a);
Number PowNumber(Number a, int n);

// Inline: constants are folded on every construction.
inline double RationalValue(std::int64_t num, std::int64_t den) {
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  if (num > -kExact && num < kExact && den < kExact) {
    return static_cast<double>(num) / static_cast<double>(den);  // correctly rounded
  }
  return static_cast<double>(static_cast<long double>(num) / static_cast<long double>(den));
}

inline Number ExactRational(std::int64_t num, std::int64_t den) {
  return Number{true, num, den, RationalValue(num, den)};
}

inline bool IsZeroNumber(const Number& n) { return n.rational && n.num == 0; }
inline bool IsOneNumber(const Number& n) { return n.rational && n.num == 1 && n.den == 1; }
inline bool IsNegative(const Number& n) { return n.rational ? n.num < 0 : n.value < 0; }

// Exact while the result fits in int64, then double.
inline Number AddNumbers(const Number& a, const Number& b) {
  if (IsZeroNumber(a)) return b;  // operands are normalised already
  if (IsZeroNumber(b)) return a;
  if (a.rational && b.rational) {
    return Normalise(Int128{a.num} * b.den + Int128{b.num} * a.den, Int128{a.den} * b.den);
  }
  return FromDouble(a.value + b.value);
}

inline Number MulNumbers(const Number& a, const Number& b) {
  if (IsOneNumber(a)) return b;
  if (IsOneNumber(b)) return a;
  if (a.rational && b.rational) {
    return Normalise(Int128{a.num} * b.num, Int128{a.den} * b.den);
  }
  return FromDouble(a.value * b.value);
}

// 1 if a < b.
inline bool LessNumbers(const Number& a, const Number& b) {
  if (a.rational && b.rational) return Int128{a.num} * b.den < Int128{b.num} * a.den;
  return a.value < b.value;
}

}  // namespace bipedgen::symbolic::internal
