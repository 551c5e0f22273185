// The benchmark's yardstick (bench/eigen_reference.h: 4x4 transforms and
// chain-rule Jacobians, no symbolic step) agrees to 1e-12 on the benchmark's
// input distribution with the core outputs of the generated BalanceLeft (its
// first 25, the layout of the benchmark's CoreLeft, which bench_kernels_tests
// hold to Balance's), and the float kernels (bipedgen-derive --scalar float,
// compiled with -std=c++17 -fno-exceptions -fno-rtti) stay close to the double
// ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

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

// float: every step rounds to float (the literals are floats), so the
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

// Every float kernel against its double kernel on the same random states
// (the float inputs, widened), through the two folders' tables of kernels:
// the float emission must be the same computation in another type. The bound
// is per kernel family, from the worst seen over 2000 states (in the comment)
// with a margin of 4 to 6. Each float batch is also
// its per-sample kernel bit for bit, as in double (kernel_batch_tests).
TEST(FloatKernels, EveryKernelCloseToDoubleAndItsBatchBitIdentical) {
  namespace kf = bipedgen::kernels_float;
  const auto& doubles = k::kBatchKernels;
  const auto& floats = kf::kBatchKernels;
  ASSERT_EQ(std::size(doubles), std::size(floats));
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> q(-0.4, 0.4), qd(-0.5, 0.5), qdd(-2.5, 2.5), force(-10, 10), point(-0.05, 0.05);
  const auto known = [](const std::string& arg) {
    return arg == "q" || arg == "qd" || arg == "qdd" || arg == "params" || arg == "reactions" || arg == "contacts" ||
           arg == "double_support" || arg == "direction";
  };
  // Small accelerations, so zdd_CG - g_Z stays in the kernels' domain; the robot's parameters.
  // A state in the kernels' valid domain (the manifests' divisions rely on
  // it: feet 2 cm apart in y, zdd_CG - g_Z >= 0.2 |g_Z|), read from the double
  // BalanceLeft; outside it the float error is unbounded by design.
  float state[3][12];
  const auto new_state = [&] {
    for (;;) {
      double d[3][12];
      for (int i = 0; i < 12; ++i) {
        state[0][i] = static_cast<float>(q(rng)), state[1][i] = static_cast<float>(qd(rng));
        state[2][i] = static_cast<float>(qdd(rng));
        for (int j = 0; j < 3; ++j) d[j][i] = state[j][i];
      }
      double b[k::BalanceOut::kCount];
      k::BalanceLeft(d[0], d[1], d[2], k::kDefaultParameters, b);
      const double g = k::kDefaultParameters[k::kNumParameters - 1];  // g_Z
      if (std::abs(b[k::BalanceOut::kF_L_y] - b[k::BalanceOut::kF_R_y]) >= k::kMinFootSeparation &&
          b[k::BalanceOut::kaCG_z] - g >= k::kMinVerticalLoadFraction * std::abs(g))
        return;
    }
  };
  const auto draw = [&](const std::string& arg, std::size_t i) {
    double v = k::kDefaultParameters[i % k::kNumParameters];
    if (arg == "q") return state[0][i];
    if (arg == "qd") return state[1][i];
    if (arg == "qdd") return state[2][i];
    if (arg == "reactions") v = force(rng);
    else if (arg == "contacts") v = point(rng);
    else if (arg == "double_support") v = force(rng) < 0.0 ? 1.0 : 0.0;
    else if (arg == "direction") v = 0.1 * force(rng);
    return static_cast<float>(v);
  };
  for (std::size_t r = 0; r < std::size(doubles); ++r) {
    const auto& kd = doubles[r];
    const auto& kfl = floats[r];
    ASSERT_STREQ(kd.name, kfl.name);
    ASSERT_EQ(kd.arguments, kfl.arguments);
    ASSERT_EQ(kd.outputs, kfl.outputs);
    const std::string name = kd.name;
    double worst = 0;
    int worst_output = -1;
    constexpr int kStates = 2000;
    std::vector<std::vector<float>> af(static_cast<std::size_t>(kd.arguments));
    std::vector<std::vector<double>> ad(af.size());
    std::vector<float> of(static_cast<std::size_t>(kd.outputs));
    std::vector<double> od(of.size());
    for (int n = 0; n < kStates; ++n) {
      new_state();
      for (int a = 0; a < kd.arguments; ++a) {
        ASSERT_EQ(kd.argument_sizes[a], kfl.argument_sizes[a]);
        const std::string arg = kd.argument_names[a];
        auto& f = af[static_cast<std::size_t>(a)];
        f.resize(static_cast<std::size_t>(kd.argument_sizes[a]));
        ASSERT_TRUE(known(arg)) << name << ": no distribution for argument " << arg;
        for (std::size_t i = 0; i < f.size(); ++i) f[i] = draw(arg, i);
        ad[static_cast<std::size_t>(a)].assign(f.begin(), f.end());
      }
      const float* pf[k::kMaxBatchArguments];
      const double* pd[k::kMaxBatchArguments];
      for (int a = 0; a < kd.arguments; ++a) {
        pf[a] = af[static_cast<std::size_t>(a)].data();
        pd[a] = ad[static_cast<std::size_t>(a)].data();
      }
      kfl.single(pf, of.data());
      kd.single(pd, od.data());
      for (std::size_t i = 0; i < od.size(); ++i) {
        ASSERT_TRUE(std::isfinite(od[i]) && std::isfinite(of[i])) << name << " output " << i;
        const double err = std::abs(of[i] - od[i]) / std::max(1.0, std::abs(od[i]));
        if (err > worst) worst = err, worst_output = static_cast<int>(i);
      }
    }
    // Worst seen (gcc 12, -O3, this seed): 1.2e-4 to 1.7e-4 for Balance, whose
    // double-support contact points divide by a foot's load; 2.5e-6 at most for
    // the others.
    const bool splits_the_load = name.rfind("Balance", 0) == 0 || name.rfind("TorqueSensitivity", 0) == 0;
    const double bound = splits_the_load ? 5e-4 : 1e-5;
    std::printf("%-20s float vs double, worst relative error %.3g (output %d)\n", kd.name, worst, worst_output);
    EXPECT_LE(worst, bound) << name << " output " << worst_output;

    // The batch over 7 samples (a block of 4 and 3 by the scalar path) against the per-sample kernel.
    constexpr int kN = 7;
    std::vector<std::vector<float>> soa(af.size());
    std::vector<std::vector<float>> samples(kN * af.size());
    for (int s = 0; s < kN; ++s) {
      new_state();
      for (std::size_t a = 0; a < af.size(); ++a) {
        auto& f = samples[static_cast<std::size_t>(s) * af.size() + a];
        f.resize(af[a].size());
        for (std::size_t i = 0; i < f.size(); ++i) f[i] = draw(kd.argument_names[a], i);
        soa[a].resize(f.size() * kN);
        for (std::size_t i = 0; i < f.size(); ++i) soa[a][i * kN + static_cast<std::size_t>(s)] = f[i];
      }
    }
    const float* ps[k::kMaxBatchArguments];
    for (std::size_t a = 0; a < af.size(); ++a) ps[a] = soa[a].data();
    std::vector<float> batch(of.size() * kN);
    kfl.batch(kN, ps, batch.data());
    const float* pf[k::kMaxBatchArguments];
    for (int s = 0; s < kN; ++s) {
      for (std::size_t a = 0; a < af.size(); ++a) pf[a] = samples[static_cast<std::size_t>(s) * af.size() + a].data();
      kfl.single(pf, of.data());
      for (std::size_t i = 0; i < of.size(); ++i) {
        const float b = batch[i * kN + static_cast<std::size_t>(s)];
        ASSERT_EQ(std::memcmp(&b, &of[i], sizeof b), 0) << name << " sample " << s << " output " << i << ": batch " << b
                                                        << ", per sample " << of[i];
      }
    }
  }
}

}  // namespace
}  // namespace bipedgen
