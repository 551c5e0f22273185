// The first part of the emitted kernel_math.h, in either scalar type: its
// macros and the input angles' sines and cosines (kernel_printer.h).
#include <bipedgen/derive/symbolic/kernel_printer.h>

#include <string>
#include <string_view>

namespace bipedgen::symbolic::internal {

namespace {

// The first part of the kernels' header (kernel_math.h, KernelMathHeader in
// kernel.cc): how a source calls sin, cos, sqrt and fabs. The sines and
// cosines of the kernel's inputs (the joint angles) are computed together at
// the top by
// bipedgen_kernel_sincos: one branch-free loop over all of them, which the
// compiler vectorises, and one range reduction for both functions of an
// angle, where the C library's sincos calls ran one after the other (a third
// of a kernel's time, docs/benchmarks.md). fdlibm's method and coefficients,
// under 1 ulp; arguments beyond 2^19 pi/2, infinities and NaN go to the C
// library, as do sin and cos of intermediate values. BIPEDGEN_KERNEL_LIBM
// selects the C library's throughout. gcc's and clang's built-ins spare the
// compiler the parse of <cmath>. The macros are the same in either scalar
// type but for BIPEDGEN_MATH(fn)'s built-in (its "f" between head and tail;
// std::fn overloads on float); kDoubleSincos is the batch.
constexpr std::string_view kMacrosHead = "#if defined(__GNUC__)\n#define BIPEDGEN_MATH(fn) __builtin_##fn";
constexpr std::string_view kMacrosTail = R"(
#define BIPEDGEN_MEMCPY __builtin_memcpy
#define BIPEDGEN_NOINLINE __attribute__((noinline))
#define BIPEDGEN_RESTRICT __restrict__
#else
#include <cmath>
#include <cstring>
#define BIPEDGEN_MATH(fn) std::fn
#define BIPEDGEN_MEMCPY std::memcpy
#define BIPEDGEN_NOINLINE
#define BIPEDGEN_RESTRICT
#endif
namespace {
)";

constexpr std::string_view kDoubleSincos = R"(
// The batch's own reduction needs IEEE double arithmetic as written: under
// -ffast-math (or x87's extended precision) it would be folded away.
#if defined(BIPEDGEN_KERNEL_LIBM) || defined(__FAST_MATH__) || (defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ != 0)
#define BIPEDGEN_SINCOS_LIBM 1
template <int N>
inline void bipedgen_kernel_sincos(const double* x, double* s, double* c) noexcept {
  for (int i = 0; i < N; ++i) {
    s[i] = BIPEDGEN_MATH(sin)(x[i]);
    c[i] = BIPEDGEN_MATH(cos)(x[i]);
  }
}
#else
// After fdlibm (e_rem_pio2.c, k_sin.c, k_cos.c):
// Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
// Developed at SunSoft, a Sun Microsystems, Inc. business.
// Permission to use, copy, modify, and distribute this software is freely
// granted, provided that this notice is preserved.
inline unsigned long long bipedgen_bits(double x) noexcept {
  unsigned long long b;
  BIPEDGEN_MEMCPY(&b, &x, sizeof b);
  return b;
}
inline double bipedgen_double(unsigned long long b) noexcept {
  double x;
  BIPEDGEN_MEMCPY(&x, &b, sizeof x);
  return x;
}

// sin and cos of y0 + y1, |y0| <= pi/4 (fdlibm's __kernel_sin, __kernel_cos).
inline double bipedgen_sin_kernel(double x, double y) noexcept {
  const double z = x * x, v = z * x;
  const double r = 8.33333333332248946124e-03 +
                   z * (-1.98412698298579493134e-04 +
                        z * (2.75573137070700676789e-06 +
                             z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)));
  return x - ((z * (0.5 * y - v * r) - y) - v * -1.66666666666666324348e-01);
}
inline double bipedgen_cos_kernel(double x, double y) noexcept {
  const double z = x * x;
  const double r = z * (4.16666666666666019037e-02 +
                        z * (-1.38888888888741095749e-03 +
                             z * (2.48015872894767294178e-05 +
                                  z * (-2.75573143513906633035e-07 +
                                       z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const double hz = 0.5 * z, w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + (z * r - x * y));
}

// s[i] = sin(x[i]), c[i] = cos(x[i]) in one loop without branches, so that
// the compiler vectorises it. k = x 2/pi rounded to nearest by adding 1.5 2^52
// (k's low bits, the quadrant, are then the sum's); x - k pi/2 = y0 + y1 with
// pi/2 as three 33-bit parts and a tail (exact products for |k| < 2^20, x - k
// p1 exact) and the rounding errors of the next two subtractions carried
// (TwoSum): accurate also next to a multiple of pi/2. Beyond the fast path the
// loop's results are overwritten by the C library's. Not inlined: inside a
// kernel's body, gcc's basic-block vectoriser spends a third of the compile on
// the kernel's loads from the batch's arrays.
template <int N>
BIPEDGEN_NOINLINE void bipedgen_kernel_sincos(const double* BIPEDGEN_RESTRICT x, double* BIPEDGEN_RESTRICT s,
                                              double* BIPEDGEN_RESTRICT c) noexcept {
  const double kMedium = 8.23549666335736e+05;  // 2^19 pi/2
  const double kRound = 6.755399441055744e+15;  // 1.5 2^52
  unsigned long long below = ~0ULL;             // its sign bit: every |x| < kMedium (a bool flag stops gcc's vectoriser)
  for (int i = 0; i < N; ++i) {
    const double xi = x[i];
    below &= bipedgen_bits(BIPEDGEN_MATH(fabs)(xi) - kMedium);
    const double shifted = xi * 6.36619772367581382433e-01 + kRound;
    const unsigned long long k = bipedgen_bits(shifted);
    const double fk = shifted - kRound;
    const double r = xi - fk * 1.57079632673412561417e+00;
    const double a2 = fk * 6.07710050630396597660e-11;
    const double d2 = r - a2;
    const double b2 = d2 - r;
    const double e2 = (r - (d2 - b2)) - (a2 + b2);  // r - a2 = d2 + e2 exactly (TwoSum)
    const double a3 = fk * 2.02226624871116645580e-21;
    const double d3 = d2 - a3;
    const double b3 = d3 - d2;
    const double e3 = (d2 - (d3 - b3)) - (a3 + b3);  // d2 - a3 = d3 + e3 exactly
    const double low = (e2 + e3) - fk * 8.47842766036889956997e-32;
    const double y0 = d3 + low;
    const double y1 = low - (y0 - d3);
    // By the quadrant k mod 4: (s, c), (c, -s), (-s, -c), (-c, s).
    const unsigned long long sk = bipedgen_bits(bipedgen_sin_kernel(y0, y1));
    const unsigned long long ck = bipedgen_bits(bipedgen_cos_kernel(y0, y1));
    const unsigned long long odd = 0ULL - (k & 1);
    const double si = bipedgen_double(((sk & ~odd) | (ck & odd)) ^ ((k & 2) << 62));
    s[i] = xi == 0.0 ? xi : si;  // sin(-0) = -0 (the reduction gives +0)
    c[i] = bipedgen_double(((ck & ~odd) | (sk & odd)) ^ (((k + 1) & 2) << 62));
  }
  if (!(below >> 63)) {
    for (int i = 0; i < N; ++i) {
      if (!(BIPEDGEN_MATH(fabs)(x[i]) < kMedium)) {  // true for inf and NaN
        s[i] = BIPEDGEN_MATH(sin)(x[i]);
        c[i] = BIPEDGEN_MATH(cos)(x[i]);
      }
    }
  }
}
#endif

}  // namespace
)";

// The float kernels' angles: their sines and cosines are the C library's sinf
// and cosf (BIPEDGEN_MATH(fn) the float function): fdlibm's reduction above
// is written for IEEE double.
constexpr std::string_view kFloatSincos = R"(
// float kernels: the C library's sinf and cosf (fdlibm's reduction, the
// double kernels' own, is written for double).
#define BIPEDGEN_SINCOS_LIBM 1
template <int N>
inline void bipedgen_kernel_sincos(const float* x, float* s, float* c) noexcept {
  for (int i = 0; i < N; ++i) {
    s[i] = BIPEDGEN_MATH(sin)(x[i]);
    c[i] = BIPEDGEN_MATH(cos)(x[i]);
  }
}

}  // namespace
)";

}  // namespace

std::string MathPrologue(ScalarType scalar) {
  const bool f = scalar == ScalarType::kFloat;
  std::string s(kMacrosHead);
  s += f ? "##f" : "";
  s += kMacrosTail;
  s += f ? kFloatSincos : kDoubleSincos;
  return s;
}

}  // namespace bipedgen::symbolic::internal
