// Probabilistic test that an expression is identically zero, with a rounding
// error bound per sample point.
//
// Method: substitute the assumptions, then evaluate the expression in long
// double at `samples` pseudo-random points (deterministic for a seed). At each
// point a first-order running error bound E is propagated alongside the value
// (Wilkinson/Higham running error analysis), so that
//     |computed f - exact f| <= u * E + O(u^2),   u = LDBL_EPSILON / 2,
// with, per node (v = value, E_i = bounds of the children):
//   symbol 0;  dyadic or double constant 0;  other rational |v|
//   a_1 + ... + a_k        sum E_i + sum of |partial sums| (k - 1 roundings)
//   a_1 * ... * a_k        sum_i E_i * prod_{j != i} |a_j| + (k - 1) |v|
//   b^n                    |n| |b|^(n-1) E_b + |n| |v|
//   sin a / cos a          |cos a| E_a + |v|   /   |sin a| E_a + |v|
//   sqrt a                 E_a / (2 sqrt a) + |v|
//   abs a                  E_a;   less 0;   select: E of the chosen branch
// The expression is declared zero iff at every point |f| <= 16 u E (the factor
// 16 covers the neglected second-order terms and a few ulps of error in the
// library's sin/cos/sqrt). A function that is not zero would have to be within
// that bound at every random point; a near miss such as 1e-9 * x is rejected by
// ten orders of magnitude. The comparisons of less/select are assumed not to
// flip under rounding.
//
// Structural fast path: a sum is first tried with numeric coefficients
// distributed over nested sums (c*(a + b) -> c*a + c*b) and like terms
// collected in exact rational arithmetic (at most 4096 expanded terms); if all
// cancel it is exactly zero and no sample is drawn (samples_used = 0).
// Otherwise, or for anything else, the sampling decides.
//
// Sampling: each symbol (in name order) uniform in its range; the default range
// is [-2, 2] with values |x| < 1e-3 redrawn (away from poles of 1/x). A point
// where the value or bound is not finite is redrawn, up to 4 * samples + 16
// draws in total.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>

#include <bipedgen/derive/symbolic/expr.h>
#include <bipedgen/derive/symbolic/substitute.h>

namespace bipedgen::symbolic {

struct SymbolRange {
  double lo;
  double hi;
};

struct ZeroTestOptions {
  SubstitutionMap assumptions;                   // applied before testing, e.g. {z_s1 -> z_s2}
  std::unordered_map<Expr, SymbolRange> ranges;  // sampling range per symbol (else the default)
  int samples = 32;
  std::uint64_t seed = 1;
};

struct ZeroTestResult {
  bool identically_zero = false;
  long double max_abs = 0;  // max |f| over the samples
  long double scale = 0;    // max running error bound E over the samples
  int samples_used = 0;     // finite sample points evaluated
  std::string reason;       // why, in words (first failing point, or the bound met)
};

// Errors: a range with lo > hi or non-finite ends, or samples < 1, throw
// std::invalid_argument.
ZeroTestResult TestZero(Expr f, const ZeroTestOptions& options = {});

}  // namespace bipedgen::symbolic
