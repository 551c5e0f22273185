// The generated kernels without the runtime: what firmware would link. C++17,
// -fno-exceptions -fno-rtti, no heap. Evaluates the balance kernel on a
// standing pose with a little sway, per sample and as a batch of one, and
// prints the ZMP and the reactions.
#include <cmath>
#include <cstdio>

#include <bipedgen/generated/biped_kernels.h>

namespace k = bipedgen::kernels;

int main() {
  double q[k::kNumJoints] = {}, qd[k::kNumJoints] = {}, qdd[k::kNumJoints] = {};
  for (int leg = 0; leg < 2; ++leg) {
    const int o = 6 * leg;
    q[o + 1] = 0.05, q[o + 5] = -0.05;                   // sway: th2 = -th6
    qd[o + 1] = 0.2, qd[o + 5] = -0.2;
    q[o + 2] = -0.3, q[o + 3] = 0.6, q[o + 4] = -0.3;   // knees bent, feet parallel to the body
  }
  double bal[k::BalanceOut::kCount], batch[k::BalanceOut::kCount];
  k::BalanceLeft(q, qd, qdd, k::kDefaultParameters, bal);
  // One sample in the batch's layout (element e of sample s at [e * n + s]) is the sample itself.
  k::BalanceLeftBatch(1, q, qd, qdd, k::kDefaultParameters, batch);
  bool finite = true, same = true;
  for (int i = 0; i < k::BalanceOut::kCount; ++i) {
    finite = finite && std::isfinite(bal[i]);
    same = same && bal[i] == batch[i];
  }
  std::printf("ZMP (eq. 5) in R: x %.6f y %.6f m; (eq. 6): x %.6f y %.6f m\n", bal[k::BalanceOut::kZMP5_x],
              bal[k::BalanceOut::kZMP5_y], bal[k::BalanceOut::kZMP6_x], bal[k::BalanceOut::kZMP6_y]);
  std::printf("double-support split: R_Z L %.4f R %.4f N\n", bal[k::BalanceOut::kRZ_L], bal[k::BalanceOut::kRZ_R]);
  if (!finite || !same) {
    std::printf("FAILED: %s\n", finite ? "per-sample and batch disagree" : "non-finite output");
    return 1;
  }
  return 0;
}
