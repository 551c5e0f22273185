// The emitted kernels' own sine and cosine (generated/kernel_math.h, from
// MathPrologue and BatchPrologue in derive/symbolic/) against long double
// sinl/cosl: under 1 ulp on every range the fast path takes, next to multiples
// of pi/2 included, and the C library's results exactly where it hands over
// (huge, infinite, NaN). The batch blocks' vector form equals the scalar one
// bit for bit, in the AVX2 clone and in the baseline.
#include <bipedgen/generated/kernel_math.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

constexpr int kBatch = 64;

// |got - exact| in units of the last place of the double nearest exact.
double UlpError(double got, long double exact) {
  const double nearest = static_cast<double>(exact);
  const double ulp = std::nextafter(std::fabs(nearest), INFINITY) - std::fabs(nearest);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - exact)) / ulp;
}

struct Worst {
  double sin = 0, cos = 0, sin_at = 0, cos_at = 0;
};

// Runs the batch over xs (padded to whole batches) and tracks the worst errors.
Worst Measure(const std::vector<double>& xs) {
  Worst w;
  for (std::size_t i = 0; i < xs.size(); i += kBatch) {
    double x[kBatch], s[kBatch], c[kBatch];
    for (int j = 0; j < kBatch; ++j) x[j] = i + j < xs.size() ? xs[i + j] : 0.0;
    bipedgen_kernel_sincos<kBatch>(x, s, c);
    for (int j = 0; j < kBatch; ++j) {
      const double es = UlpError(s[j], sinl(static_cast<long double>(x[j])));
      const double ec = UlpError(c[j], cosl(static_cast<long double>(x[j])));
      if (es > w.sin) w.sin = es, w.sin_at = x[j];
      if (ec > w.cos) w.cos = ec, w.cos_at = x[j];
    }
  }
  return w;
}

TEST(KernelSinCos, UnderOneUlpOnRandomArguments) {
  std::mt19937_64 rng(3);
  for (double range : {0.5, 0.8, 2.0, 7.0, 100.0, 1e4, 8.2e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    std::vector<double> xs(200000);
    for (double& x : xs) x = u(rng);
    const Worst w = Measure(xs);
    EXPECT_LT(w.sin, 1.0) << "range " << range << ": sin at " << w.sin_at;
    EXPECT_LT(w.cos, 1.0) << "range " << range << ": cos at " << w.cos_at;
  }
}

// Where x - k pi/2 cancels: the double nearest k pi/2 and its neighbours, for
// every k of the fast path (|k| < 2^19; four neighbours each side up to 20000).
TEST(KernelSinCos, UnderOneUlpNextToMultiplesOfHalfPi) {
  std::vector<double> xs;
  for (int k = -524287; k <= 524287; ++k) {
    const double x = static_cast<double>(k * (3.14159265358979323846264338327950288L / 2));
    double below = x, above = x;
    xs.push_back(x);
    for (int d = 0; d < (std::abs(k) <= 20000 ? 4 : 1); ++d) {
      below = std::nextafter(below, -INFINITY);
      above = std::nextafter(above, INFINITY);
      xs.push_back(below);
      xs.push_back(above);
    }
  }
  // There the reduced argument is tiny, so the polynomials add nothing: what
  // shows is the reduction's error (0.94 ulp with pi/2's last two parts summed
  // before subtracting them).
  const Worst w = Measure(xs);
  EXPECT_LT(w.sin, 0.75) << "sin at " << w.sin_at;
  EXPECT_LT(w.cos, 0.75) << "cos at " << w.cos_at;
}

TEST(KernelSinCos, SmallArgumentsAndZeros) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::vector<double> xs = {0.0, -0.0, tiny, -tiny, 1e-300, 1e-20, 1e-8, -1e-8, M_PI / 4, -M_PI / 4};
  const Worst w = Measure(xs);
  EXPECT_LT(w.sin, 1.0) << "sin at " << w.sin_at;
  EXPECT_LT(w.cos, 1.0) << "cos at " << w.cos_at;
  double x[2] = {0.0, -0.0}, s[2], c[2];
  bipedgen_kernel_sincos<2>(x, s, c);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_TRUE(std::signbit(s[1])) << "sin(-0) is -0";
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(c[1], 1.0);
}

// Beyond 2^19 pi/2, and for infinities and NaN, the C library's values.
TEST(KernelSinCos, HandsOverToTheCLibraryOutsideTheMediumRange) {
  const double inf = std::numeric_limits<double>::infinity();
  double x[8] = {8.3e5, -8.3e5, 1e10, -1e300, inf, -inf, std::nan(""), 8.2e5};
  double s[8], c[8];
  bipedgen_kernel_sincos<8>(x, s, c);
  for (int i = 0; i < 7; ++i) {
    if (std::isnan(std::sin(x[i]))) {
      EXPECT_TRUE(std::isnan(s[i]) && std::isnan(c[i])) << x[i];
      continue;
    }
    EXPECT_EQ(s[i], std::sin(x[i])) << x[i];
    EXPECT_EQ(c[i], std::cos(x[i])) << x[i];
  }
  EXPECT_LT(UlpError(s[7], sinl(8.2e5L)), 1.0);  // still the fast path
}

#if defined(BIPEDGEN_BATCH_SIMD)
// The vector sine and cosine over x (a multiple of 16 values: 4 angles of 4
// lanes a call), in the clone the CPU takes, or with baseline the default one.
BIPEDGEN_BATCH_CLONES void VectorSinCos(long long n, const double* x, double* s, double* c) {
  for (long long b = 0; b + 16 <= n; b += 16) {
    bipedgen_v vx[4], vs[4], vc[4];
    for (int i = 0; i < 4; ++i) BIPEDGEN_LOAD(vx[i], x + b + 4 * i);
    bipedgen_kernel_vsincos<4>(vx, vs, vc);
    std::memcpy(s + b, vs, sizeof vs);
    std::memcpy(c + b, vc, sizeof vc);
  }
}
__attribute__((noinline)) void BaselineVectorSinCos(long long n, const double* x, double* s, double* c) {
  for (long long b = 0; b + 16 <= n; b += 16) {
    bipedgen_v vx[4], vs[4], vc[4];
    for (int i = 0; i < 4; ++i) BIPEDGEN_LOAD(vx[i], x + b + 4 * i);
    bipedgen_kernel_vsincos<4>(vx, vs, vc);
    std::memcpy(s + b, vs, sizeof vs);
    std::memcpy(c + b, vc, sizeof vc);
  }
}

// Every argument class: zeros, subnormals, tiny, next to multiples of pi/4
// (the quadrant boundaries are the odd ones), random in ranges up to the fast
// path's end and beyond it, the end itself, huge, infinite and NaN.
std::vector<double> EdgeArguments() {
  std::vector<double> xs = {0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, -2.2250738585072009e-308,
                            1e-300, 1e-20, -1e-8, 1e5, -1e5, 1e22, -1e22, 1e300,
                            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                            std::nan(""), -std::nan("")};
  for (double end : {8.23549666335736e+05, -8.23549666335736e+05}) {  // 2^19 pi/2, the fast path's end
    double below = end, above = end;
    xs.push_back(end);
    for (int d = 0; d < 3; ++d) {
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, 2 * end);
      xs.push_back(below);
      xs.push_back(above);
    }
  }
  for (int k = -4000; k <= 4000; ++k) {
    const double x = static_cast<double>(k * (3.14159265358979323846264338327950288L / 4));
    xs.push_back(x);
    xs.push_back(std::nextafter(x, -INFINITY));
    xs.push_back(std::nextafter(x, INFINITY));
  }
  std::mt19937_64 rng(21);
  for (double range : {1e-6, 0.8, 4.0, 1e3, 8.2e5, 1e7, 1e22}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 20000; ++i) xs.push_back(u(rng));
  }
  while (xs.size() % 16 != 0) xs.push_back(0.5);
  return xs;
}

TEST(KernelSinCos, VectorFormEqualsTheScalarBitForBit) {
  const std::vector<double> xs = EdgeArguments();
  const std::size_t n = xs.size();
  std::vector<double> s(n), c(n), vs(n), vc(n), bs(n), bc(n);
  for (std::size_t i = 0; i < n; i += 16) bipedgen_kernel_sincos<16>(xs.data() + i, s.data() + i, c.data() + i);
  VectorSinCos(static_cast<long long>(n), xs.data(), vs.data(), vc.data());
  BaselineVectorSinCos(static_cast<long long>(n), xs.data(), bs.data(), bc.data());
  int bad = 0;
  for (std::size_t i = 0; i < n && bad < 10; ++i) {
    const bool same = std::memcmp(&s[i], &vs[i], 8) == 0 && std::memcmp(&c[i], &vc[i], 8) == 0 &&
                      std::memcmp(&s[i], &bs[i], 8) == 0 && std::memcmp(&c[i], &bc[i], 8) == 0;
    if (!same) ++bad;
    EXPECT_TRUE(same) << "x = " << xs[i] << ": scalar " << s[i] << ", " << c[i] << "; vector " << vs[i] << ", "
                      << vc[i] << "; baseline " << bs[i] << ", " << bc[i];
  }
}
#endif

}  // namespace
