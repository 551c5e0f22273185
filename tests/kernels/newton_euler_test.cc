// The NewtonEuler kernels as an independent check of the force distribution:
// the Balance kernel's double-support reactions at their contact points, and the
// single-support reaction at the ZMP, satisfy (eq. 7) and, where both contacts
// are valid, the moment balance about x (eq. 9).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "tests/kernels/kernel_harness.h"

namespace bipedgen::kernels_test {
namespace {

using model::Side;
namespace k = bipedgen::kernels;

constexpr double kForceTol = 1e-10;   // [N]
constexpr double kMomentTol = 1e-10;  // [N m]

TEST(NewtonEuler, DoubleAndSingleSupportReactionsBalance) {
  constexpr int kStates = 200;
  std::mt19937_64 rng(777);
  int kept = 0, moment_checked = 0, skipped = 0;
  double max_force_ds = 0.0, max_moment_x = 0.0, max_force_ss = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const KernelInputs state = RandomInputsEqualRolls(rng);  // see kernel_harness.h
    for (Side s1 : {Side::kLeft, Side::kRight}) {
      if (!InValidDomain(state, s1)) {
        ++skipped;
        continue;
      }
      ++kept;
      const std::string where = "state " + std::to_string(s) + ", s1 = " + (s1 == Side::kLeft ? "L" : "R");
      const std::vector<double> bal = Kernel(Family::kBalance, s1)(state);
      const CompiledKernel& ne = Kernel(Family::kNewtonEuler, s1);
      const double h6 = state.params[kParamH6];

      // Double support: R_j = (RX_j, RY_j, RZ_j) at (x_Fj + dx_j, y_Fj + dy_j, z_Fj - h6).
      KernelInputs in = state;
      const int F[2] = {k::BalanceOut::kF_L_x, k::BalanceOut::kF_R_x};
      const int RX[2] = {k::BalanceOut::kRX_L, k::BalanceOut::kRX_R}, RY[2] = {k::BalanceOut::kRY_L, k::BalanceOut::kRY_R},
                RZ[2] = {k::BalanceOut::kRZ_L, k::BalanceOut::kRZ_R};
      const int DX[2] = {k::BalanceOut::kdx_L, k::BalanceOut::kdx_R}, DY[2] = {k::BalanceOut::kdy_L, k::BalanceOut::kdy_R};
      for (int j = 0; j < 2; ++j) {
        in.reactions[3 * j + 0] = bal[RX[j]];
        in.reactions[3 * j + 1] = bal[RY[j]];
        in.reactions[3 * j + 2] = bal[RZ[j]];
        in.contacts[3 * j + 0] = bal[F[j]] + bal[DX[j]];
        in.contacts[3 * j + 1] = bal[F[j] + 1] + bal[DY[j]];
        in.contacts[3 * j + 2] = bal[F[j] + 2] - h6;
      }
      const std::vector<double> ds = ne(in);
      for (int c = 0; c < 3; ++c) {
        const double r = std::abs(ds[k::NewtonEulerOut::kforce_x + c]);
        max_force_ds = std::max(max_force_ds, r);
        EXPECT_LE(r, kForceTol) << "double support force_" << "xyz"[c] << " at " << where;
      }
      if (bal[k::BalanceOut::kcontact_ok_L] == 1.0 && bal[k::BalanceOut::kcontact_ok_R] == 1.0) {
        ++moment_checked;
        const double r = std::abs(ds[k::NewtonEulerOut::kmoment_x]);
        max_moment_x = std::max(max_moment_x, r);
        EXPECT_LE(r, kMomentTol) << "double support moment_x at " << where << " (RZ_L " << bal[RZ[0]] << ", RZ_R "
                                 << bal[RZ[1]] << ")";
      }

      // Single support (eq. 10-11): m a_CG - m g on s1 at the ZMP on the ground, nothing on the other leg.
      KernelInputs ss = state;
      ss.reactions.fill(0.0);
      ss.contacts.fill(0.0);
      const int i1 = static_cast<int>(s1);
      ss.reactions[3 * i1 + 0] = bal[k::BalanceOut::kRSS_x];
      ss.reactions[3 * i1 + 1] = bal[k::BalanceOut::kRSS_y];
      ss.reactions[3 * i1 + 2] = bal[k::BalanceOut::kRSS_z];
      ss.contacts[3 * i1 + 0] = bal[k::BalanceOut::kZMP5_x];
      ss.contacts[3 * i1 + 1] = bal[k::BalanceOut::kZMP5_y];
      ss.contacts[3 * i1 + 2] = -bal[k::BalanceOut::kOz_R];  // the ground: z_Fs1 - h6
      EXPECT_NEAR(-bal[k::BalanceOut::kOz_R], bal[F[i1] + 2] - h6, 1e-15) << where;
      const std::vector<double> sr = ne(ss);
      for (int c = 0; c < 3; ++c) {
        const double r = std::abs(sr[k::NewtonEulerOut::kforce_x + c]);
        max_force_ss = std::max(max_force_ss, r);
        EXPECT_LE(r, kForceTol) << "single support force_" << "xyz"[c] << " at " << where;
      }
    }
  }
  std::printf("[ kernels ] Newton-Euler: %d of %d support states kept (%d outside the valid domain); max |force| "
              "residual %.2e N double, %.2e N single support; max |moment_x| %.2e N m over %d states with both "
              "contacts valid\n",
              kept, 2 * kStates, skipped, max_force_ds, max_force_ss, max_moment_x, moment_checked);
  EXPECT_GE(kept, 2 * kStates * 9 / 10);
  EXPECT_GE(moment_checked, kept / 4);
}

}  // namespace
}  // namespace bipedgen::kernels_test
