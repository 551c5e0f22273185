// Compiled with -ffast-math (tests/kernels/CMakeLists.txt): there the emitted
// sources take the C library's sines and cosines, because reassociation would
// fold the batch's rounding to an integer and its error terms away; so does
// the batch blocks' vector form.
#include <bipedgen/generated/kernel_math.h>

#include <gtest/gtest.h>

#include <cmath>

#if !defined(__FAST_MATH__)
#error "kernel_sincos_fast_math_test.cc must be compiled with -ffast-math"
#endif

namespace {

TEST(KernelSinCosFastMath, AreTheCLibrarys) {
  double x[8] = {0.3, -2.0, 7.5, 1e3, -3e5, 1.5707963267948966, 0.0, 8.3e5};
  double s[8], c[8];
  bipedgen_kernel_sincos<8>(x, s, c);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(s[i], std::sin(x[i])) << x[i];
    EXPECT_EQ(c[i], std::cos(x[i])) << x[i];
  }
}

#if defined(BIPEDGEN_BATCH_SIMD)
TEST(KernelSinCosFastMath, VectorFormIsTheCLibrarys) {
  const bipedgen_v x[2] = {{0.3, -2.0, 7.5, 1e3}, {-3e5, 1.5707963267948966, 0.0, 8.3e5}};
  bipedgen_v s[2], c[2];
  bipedgen_kernel_vsincos<2>(x, s, c);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(s[i][j], std::sin(x[i][j])) << x[i][j];
      EXPECT_EQ(c[i][j], std::cos(x[i][j])) << x[i][j];
    }
  }
}
#endif

}  // namespace
