// The benchmark's yardstick (bench/eigen_reference.h: 4x4 transforms and
// chain-rule Jacobians, no symbolic step) agrees to 1e-12 on the benchmark's
// input distribution with the core outputs of the generated BalanceLeft (its
// first 25, the layout of the benchmark's CoreLeft, which bench_kernels_tests
// hold to Balance's), and the float build of the kernels (the emitted bodies
// with float for double, compiled with -std=c++17 -fno-exceptions -fno-rtti)
// stays close to the double one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bench/eigen_reference.h"
#include "float/biped_kernels.h"
#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen {
namespace {

namespace k = bipedgen::kernels;

// The core outputs (F, S, CG and its rates, the ZMPs) lead Balance's, as in
// the benchmark's CoreLeft and EigenCoreLeft.
constexpr int kCore = k::BalanceOut::kZMP5_y + 1;
static_assert(kCore == 25 && k::BalanceOut::kF_L_x == 0 && k::BalanceOut::kaCG_z == 20);

struct Inputs {
  double q[12], qd[12], qdd[12];
};
Inputs Random(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> q(-0.4, 0.4), qd(-2, 2), qdd(-10, 10);
  Inputs in;
  for (int i = 0; i < 12; ++i) in.q[i] = q(rng), in.qd[i] = qd(rng), in.qdd[i] = qdd(rng);
  return in;
}

TEST(EigenReference, AgreesWithBalanceLeftsCoreTo1e12) {
  std::mt19937_64 rng(11);
  double worst = 0;
  int worst_output = -1;
  for (int n = 0; n < 20000; ++n) {
    const Inputs in = Random(rng);
    double gen[k::BalanceOut::kCount], ref[kCore];
    k::BalanceLeft(in.q, in.qd, in.qdd, k::kDefaultParameters, gen);
    bench::EigenCoreLeft(in.q, in.qd, in.qdd, k::kDefaultParameters, ref);
    for (int i = 0; i < kCore; ++i) {
      const double err = std::abs(gen[i] - ref[i]) / std::max(1.0, std::abs(ref[i]));
      ASSERT_LE(err, 1e-12) << k::kBalanceLeftOutputNames[i] << ": generated " << gen[i] << ", Eigen " << ref[i];
      if (err > worst) worst = err, worst_output = i;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst |generated - Eigen| / max(1, |Eigen|) = %.3g (%s)\n", worst,
              worst_output < 0 ? "-" : k::kBalanceLeftOutputNames[worst_output]);
}

TEST(EigenReference, OtherParametersToo) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> scale(0.9, 1.1);
  for (int n = 0; n < 2000; ++n) {
    const Inputs in = Random(rng);
    double p[k::kNumParameters];
    for (int i = 0; i < k::kNumParameters; ++i) p[i] = k::kDefaultParameters[i] * scale(rng);
    double gen[k::BalanceOut::kCount], ref[kCore];
    k::BalanceLeft(in.q, in.qd, in.qdd, p, gen);
    bench::EigenCoreLeft(in.q, in.qd, in.qdd, p, ref);
    for (int i = 0; i < kCore; ++i)
      ASSERT_LE(std::abs(gen[i] - ref[i]), 1e-12 * std::max(1.0, std::abs(ref[i]))) << k::kBalanceLeftOutputNames[i];
  }
}

// float: every step rounds to float (literals carry an f suffix), so the
// error grows with the operation count; a controller reading 16-bit encoders
// would not see it. The bound is 10^4 float epsilons on the outputs' scale.
TEST(FloatKernels, CoreAndBalanceCloseToDouble) {
  std::mt19937_64 rng(13);
  float pf[k::kNumParameters];
  for (int i = 0; i < k::kNumParameters; ++i) pf[i] = static_cast<float>(k::kDefaultParameters[i]);
  double worst_core = 0, worst_balance = 0;
  for (int n = 0; n < 2000; ++n) {
    const Inputs in = Random(rng);
    // Small accelerations, so zdd_CG - g_Z stays in the kernels' domain.
    float qf[12], qdf[12], qddf[12];
    double q[12], qd[12], qdd[12];
    for (int i = 0; i < 12; ++i) {
      qf[i] = static_cast<float>(in.q[i]), qdf[i] = static_cast<float>(in.qd[i] / 4);
      qddf[i] = static_cast<float>(in.qdd[i] / 4);
      q[i] = qf[i], qd[i] = qdf[i], qdd[i] = qddf[i];
    }
    // The core outputs of BalanceLeft (the benchmark's CoreLeft) and all of BalanceRight.
    double cd[k::BalanceOut::kCount], bd[k::BalanceOut::kCount];
    float cf[k::BalanceOut::kCount], bf[k::BalanceOut::kCount];
    k::BalanceLeft(q, qd, qdd, k::kDefaultParameters, cd);
    kernels_float::BalanceLeft(qf, qdf, qddf, pf, cf);
    k::BalanceRight(q, qd, qdd, k::kDefaultParameters, bd);
    kernels_float::BalanceRight(qf, qdf, qddf, pf, bf);
    for (int i = 0; i < kCore; ++i)
      worst_core = std::max(worst_core, std::abs(cf[i] - cd[i]) / std::max(1.0, std::abs(cd[i])));
    for (int i = 0; i < k::BalanceOut::kCount; ++i)
      worst_balance = std::max(worst_balance, std::abs(bf[i] - bd[i]) / std::max(1.0, std::abs(bd[i])));
  }
  std::printf("float vs double, worst relative error: core %.3g, balance %.3g\n", worst_core, worst_balance);
  EXPECT_LE(worst_core, 1e4 * 1.2e-7);
  EXPECT_LE(worst_balance, 1e4 * 1.2e-7);
}

}  // namespace
}  // namespace bipedgen
