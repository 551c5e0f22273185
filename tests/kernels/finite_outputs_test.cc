// Every output of every kernel is finite over the recorded gait with sway,
// over random states including the boundaries the staged double support was
// built for (no motion, feet at one height, a foot's load at zero), and the
// contact flags behave at the load threshold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/motion.h>
#include "tests/kernels/kernel_harness.h"

namespace bipedgen::kernels_test {
namespace {

using model::Side;
namespace k = bipedgen::kernels;

constexpr Side kSides[] = {Side::kLeft, Side::kRight};
const char* SideName(Side s) { return s == Side::kLeft ? "L" : "R"; }

// Runs every kernel of support s1; returns how many outputs were not finite
// and reports the first few.
int CheckFinite(const KernelInputs& in, Side s1, const std::string& where) {
  int bad = 0;
  for (const CompiledKernel& kernel : CompiledKernels()) {
    if (kernel.s1 != s1) continue;
    const std::vector<double> out = kernel(in);
    for (int o = 0; o < kernel.outputs; ++o)
      if (!std::isfinite(out[o]) && ++bad <= 5)
        ADD_FAILURE() << kernel.name << " output " << kernel.output_names[o] << " = " << out[o] << " at " << where;
  }
  return bad;
}

// Contact flags of the Balance kernel are 0 or 1, agree with the load, and
// where a flag is 0 its contact offsets are exactly 0 (the benchmark's Full
// kernel's too: bench_kernels_test.cc).
void CheckContactFlags(const KernelInputs& in, Side s1, const std::string& where) {
  const std::vector<double> bal = Kernel(Family::kBalance, s1)(in);
  const int flag[2] = {k::BalanceOut::kcontact_ok_L, k::BalanceOut::kcontact_ok_R};
  const int rz[2] = {k::BalanceOut::kRZ_L, k::BalanceOut::kRZ_R};
  const int dx[2] = {k::BalanceOut::kdx_L, k::BalanceOut::kdx_R};
  const int dy[2] = {k::BalanceOut::kdy_L, k::BalanceOut::kdy_R};
  for (int j = 0; j < 2; ++j) {
    const double f = bal[flag[j]];
    EXPECT_TRUE(f == 0.0 || f == 1.0) << "contact_ok_" << "LR"[j] << " = " << f << " at " << where;
    EXPECT_EQ(f == 1.0, bal[rz[j]] > k::kContactLoadThreshold)
        << "contact_ok_" << "LR"[j] << " = " << f << " with RZ = " << bal[rz[j]] << " at " << where;
    if (f == 0.0) {
      EXPECT_EQ(bal[dx[j]], 0.0) << "Balance dx_" << "LR"[j] << " at " << where;
      EXPECT_EQ(bal[dy[j]], 0.0) << "Balance dy_" << "LR"[j] << " at " << where;
    }
  }
}

// (a) The default gait in robot time at each recorded sample, with the sway
// of eq. (3) at three amplitudes, through every kernel of both supports.
TEST(FiniteOutputs, WholeGaitWithSway) {
  const Derived& d = DefaultDerived();
  const runtime::RecordedJoints joints = runtime::Retarget(runtime::ReadGait(SourcePath("data/gait/subject01_walk1_ik.mot")));
  runtime::TimeScaleOptions options;
  options.speed_limit = d.robot.drive_speed_limit;
  const runtime::JointTrajectories traj = runtime::BuildJointTrajectories(joints, options);
  ASSERT_GE(joints.time.size(), 4u);
  // Robot time of a recorded sample: factor * (t - t0); the last one ends the trajectories.
  EXPECT_NEAR(traj.scale.factor * (joints.time.back() - joints.time.front()), traj.t_end, 1e-9);

  const double period = 2.2, w = 2.0 * std::numbers::pi / period;
  int states = 0, bad = 0, in_domain = 0;
  std::mt19937_64 extras(1);  // reactions, contacts and dsway of NewtonEuler and ZmpSensitivity
  for (double amplitude : {0.0, 0.1, 0.3}) {
    for (std::size_t i = 0; i < joints.time.size(); ++i) {
      const double t = traj.scale.factor * (joints.time[i] - joints.time.front());
      KernelInputs in = RandomInputs(extras);
      traj.Evaluate(t, in.q.data(), in.qd.data(), in.qdd.data());
      for (int leg = 0; leg < 2; ++leg)  // the recording carries no sway: th2 = th6 = 0
        for (int joint : {1, 5}) EXPECT_EQ(in.q[leg * 6 + joint], 0.0);
      SetSway(in, amplitude * std::sin(w * t), amplitude * w * std::cos(w * t), -amplitude * w * w * std::sin(w * t));
      const std::string where = "gait sample " + std::to_string(i) + " (t = " + std::to_string(t) +
                                " s), sway amplitude " + std::to_string(amplitude);
      for (Side s1 : kSides) {
        ++states;
        bad += CheckFinite(in, s1, where + ", s1 = " + SideName(s1));
        CheckContactFlags(in, s1, where);
        in_domain += InValidDomain(in, s1) ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(bad, 0);
  std::printf("[ kernels ] gait: %zu samples x 3 sway amplitudes x 2 supports = %d states through every kernel of their support, "
              "%d non-finite outputs; %d states in the valid domain\n",
              joints.time.size(), states, bad, in_domain);
}

enum class Variant { kIndependentRolls, kRandom, kAtRest, kFeetLevel, kFeetLevelAtRest };
const char* VariantName(Variant v) {
  switch (v) {
    case Variant::kIndependentRolls: return "independent rolls";
    case Variant::kRandom: return "random";
    case Variant::kAtRest: return "qd = qdd = 0";
    case Variant::kFeetLevel: return "feet level";
    case Variant::kFeetLevelAtRest: return "feet level, qd = qdd = 0";
  }
  return "?";
}

KernelInputs Make(Variant v, std::mt19937_64& rng) {
  KernelInputs in = v == Variant::kIndependentRolls ? RandomInputs(rng) : RandomInputsEqualRolls(rng);
  if (v == Variant::kAtRest || v == Variant::kFeetLevelAtRest) {
    in.qd.fill(0.0);
    in.qdd.fill(0.0);
  }
  if (v == Variant::kFeetLevel || v == Variant::kFeetLevelAtRest)
    for (int j = 0; j < 6; ++j) {  // the right leg copies the left: same rolls, same pitches, same yaw
      in.q[6 + j] = in.q[j];
      in.qd[6 + j] = in.qd[j];
      in.qdd[6 + j] = in.qdd[j];
    }
  return in;
}

// (b) Random states and their boundaries. States outside the kernels' valid
// domain (kernels.h) are skipped and counted. "independent rolls" draws every
// joint in +-0.4 rad as the interpreter comparison does; its hip rolls cross
// the legs in ~14 % of the states (|y_FL - y_FR| < kMinFootSeparation), so
// the other variants use equal rolls on both legs (the sway of eq. 3).
TEST(FiniteOutputs, RandomStatesAndBoundaries) {
  const Derived& d = DefaultDerived();
  const double m = d.robot.TotalMass();
  constexpr int kPerVariant = 1000;
  for (Variant v : {Variant::kIndependentRolls, Variant::kRandom, Variant::kAtRest, Variant::kFeetLevel,
                    Variant::kFeetLevelAtRest}) {
    std::mt19937_64 rng(97 + static_cast<int>(v));
    int kept[2] = {0, 0}, low_load[2] = {0, 0}, close_feet[2] = {0, 0}, bad = 0;
    for (int s = 0; s < kPerVariant; ++s) {
      const KernelInputs in = Make(v, rng);
      for (Side s1 : kSides) {
        const int i1 = static_cast<int>(s1);
        const DomainCheck domain = CheckDomain(in, s1);
        low_load[i1] += domain.load_ok ? 0 : 1;
        close_feet[i1] += domain.separation_ok ? 0 : 1;
        if (!domain.ok()) continue;
        ++kept[i1];
        const std::string where = std::string(VariantName(v)) + " state " + std::to_string(s) + ", s1 = " + SideName(s1);
        bad += CheckFinite(in, s1, where);
        CheckContactFlags(in, s1, where);
        const std::vector<double> bal = Kernel(Family::kBalance, s1)(in);
        // (7z) holds for the staged vertical reactions at every state.
        EXPECT_NEAR(bal[k::BalanceOut::kRZ_L] + bal[k::BalanceOut::kRZ_R],
                    m * (bal[k::BalanceOut::kaCG_z] - in.params[kParamGZ]), 1e-12)
            << where;
        if (v == Variant::kFeetLevel || v == Variant::kFeetLevelAtRest) {
          EXPECT_NEAR(bal[k::BalanceOut::kF_L_z], bal[k::BalanceOut::kF_R_z], 1e-15) << where;
        }
        if (v == Variant::kAtRest || v == Variant::kFeetLevelAtRest) {
          // No motion: no acceleration, the ZMP under the CG, no friction needed.
          for (int c : {k::BalanceOut::kaCG_x, k::BalanceOut::kaCG_y, k::BalanceOut::kaCG_z, k::BalanceOut::kvCG_x,
                        k::BalanceOut::kvCG_y, k::BalanceOut::kvCG_z, k::BalanceOut::kmu_L, k::BalanceOut::kmu_R})
            EXPECT_EQ(bal[c], 0.0) << k::kBalanceLeftOutputNames[c] << " at " << where;
          EXPECT_NEAR(bal[k::BalanceOut::kZMP5_x], bal[k::BalanceOut::kCG_x], 1e-15) << where;
          EXPECT_NEAR(bal[k::BalanceOut::kZMP5_y], bal[k::BalanceOut::kCG_y], 1e-15) << where;
          EXPECT_EQ(bal[k::BalanceOut::kZMP6_x], bal[k::BalanceOut::kCG_x]) << where;
          EXPECT_EQ(bal[k::BalanceOut::kZMP6_y], bal[k::BalanceOut::kCG_y]) << where;
        }
      }
    }
    EXPECT_EQ(bad, 0) << VariantName(v);
    for (Side s1 : kSides) {
      const int i1 = static_cast<int>(s1), n = kept[i1];
      std::printf("[ kernels ] %-26s s1 = %s: kept %4d of %d states (%.1f %%); outside: %d load, %d feet closer "
                  "than %.2f m\n",
                  VariantName(v), SideName(s1), n, kPerVariant, 100.0 * n / kPerVariant, low_load[i1], close_feet[i1],
                  k::kMinFootSeparation);
      if (v == Variant::kIndependentRolls) {
        // Crossed legs only: the vertical load never leaves the domain at these rates.
        EXPECT_EQ(low_load[i1], 0);
        EXPECT_GE(n, kPerVariant * 8 / 10) << VariantName(v) << ", s1 = " << SideName(s1);
      } else {
        EXPECT_GE(n, kPerVariant * 9 / 10) << VariantName(v) << ", s1 = " << SideName(s1);
      }
    }
  }
}

// A foot's load crossing zero (where (20a, 20b) would divide by zero) and the
// contact threshold: found by bisection in the sway angle; every output of
// Balance is finite on both sides, the flags switch where they should (the
// benchmark's Full at the same crossings: bench_kernels_test.cc).
TEST(FiniteOutputs, FootLoadCrossingZeroAndThreshold) {
  const Derived& d = DefaultDerived();
  const double weight = d.robot.TotalMass() * std::abs(k::kDefaultParameters[kParamGZ]);
  std::mt19937_64 rng(4242);
  int zero_found = 0, threshold_found = 0, tried = 0, outside = 0;
  double max_zero_load = 0.0, max_bracket = 0.0;
  for (int s = 0; s < 60; ++s) {
    const KernelInputs base = RandomInputsEqualRolls(rng);
    for (Side s1 : kSides)
      for (int j = 0; j < 2; ++j)
        for (double level : {0.0, k::kContactLoadThreshold}) {
          ++tried;
          const LoadCrossing b = FindLoadCrossing(base, s1, j, level);
          if (!b.found) continue;
          KernelInputs at[2] = {base, base};
          SetSway(at[0], b.lo, base.qd[1], base.qdd[1]);
          SetSway(at[1], b.hi, base.qd[1], base.qdd[1]);
          if (!InValidDomain(at[0], s1) || !InValidDomain(at[1], s1)) {
            ++outside;
            continue;
          }
          (level == 0.0 ? zero_found : threshold_found) += 1;
          EXPECT_LE(std::abs(b.hi - b.lo), 1e-15 * std::max(1.0, std::abs(b.lo)));
          max_bracket = std::max(max_bracket, std::abs(b.hi - b.lo));
          double flags[2];
          for (int e = 0; e < 2; ++e) {
            const std::string where = "state " + std::to_string(s) + ", s1 = " + SideName(s1) + ", RZ_" + "LR"[j] +
                                      " crossing " + std::to_string(level) + " N at th2 = " +
                                      std::to_string(e ? b.hi : b.lo);
            {
              const CompiledKernel& kernel = Kernel(Family::kBalance, s1);
              const std::vector<double> out = kernel(at[e]);
              for (int o = 0; o < kernel.outputs; ++o)
                EXPECT_TRUE(std::isfinite(out[o])) << kernel.name << " " << kernel.output_names[o] << " = " << out[o]
                                                   << " at " << where;
            }
            CheckContactFlags(at[e], s1, where);
            const std::vector<double> bal = Kernel(Family::kBalance, s1)(at[e]);
            const double rz = bal[j == 0 ? k::BalanceOut::kRZ_L : k::BalanceOut::kRZ_R];
            flags[e] = bal[j == 0 ? k::BalanceOut::kcontact_ok_L : k::BalanceOut::kcontact_ok_R];
            if (level == 0.0) {
              max_zero_load = std::max(max_zero_load, std::abs(rz) / weight);
              EXPECT_EQ(flags[e], 0.0) << where << ": RZ = " << rz;
            } else if (flags[e] == 1.0) {
              // Just above the threshold the offset is large but exact: R_Z dx is the moment form.
              const int dx = j == 0 ? k::BalanceOut::kdx_L : k::BalanceOut::kdx_R;
              const int mx = j == 0 ? k::BalanceOut::kRZdx_L : k::BalanceOut::kRZdx_R;
              EXPECT_NEAR(rz * bal[dx], bal[mx], 1e-12 * std::max(1.0, std::abs(bal[mx]))) << where;
            }
          }
          if (level != 0.0) {
            EXPECT_NE(flags[0], flags[1]) << "the flag must switch across the threshold";
          }
        }
  }
  std::printf("[ kernels ] load crossings by bisection in th2: %d at 0 N, %d at the %.3g N threshold (of %d tried, "
              "%d outside the valid domain); widest bracket %.2e rad, largest |RZ| at a zero crossing %.2e of the "
              "weight\n",
              zero_found, threshold_found, k::kContactLoadThreshold, tried, outside, max_bracket, max_zero_load);
  EXPECT_GE(zero_found, 20);
  EXPECT_GE(threshold_found, 20);
  EXPECT_LE(max_zero_load, 1e-14);
}

}  // namespace
}  // namespace bipedgen::kernels_test
