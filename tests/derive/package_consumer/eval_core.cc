// Reads states (q, qd, qdd: 36 numbers each) from standard input and prints
// the core outputs (F, S, CG, its rates, the ZMPs: the first 25) of
// BalanceLeft and BalanceRight for each, one line, shortest exact digits.
#include <cstdio>

#include "generated/biped_kernels.h"

namespace k = bipedgen::kernels;

int main() {
  constexpr int kCore = k::BalanceOut::kZMP5_y + 1;
  static_assert(kCore == 25);
  double x[3 * k::kNumJoints];
  for (;;) {
    for (double& v : x)
      if (std::scanf("%lf", &v) != 1) return 0;
    double out[2][k::BalanceOut::kCount];
    k::BalanceLeft(x, x + k::kNumJoints, x + 2 * k::kNumJoints, k::kDefaultParameters, out[0]);
    k::BalanceRight(x, x + k::kNumJoints, x + 2 * k::kNumJoints, k::kDefaultParameters, out[1]);
    for (const auto& o : out)
      for (int i = 0; i < kCore; ++i) std::printf("%.17g ", o[i]);
    std::printf("\n");
  }
}
