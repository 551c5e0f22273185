// The generated kernels without the runtime: what firmware would link. C++17,
// -fno-exceptions -fno-rtti, no heap. Evaluates the core and full kernels on a
// standing pose with a little sway and prints the ZMP and the reactions.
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
  double core[k::CoreOut::kCount], full[k::FullOut::kCount];
  k::CoreLeft(q, qd, qdd, k::kDefaultParameters, core);
  k::FullLeft(q, qd, qdd, k::kDefaultParameters, full);
  bool finite = true;
  for (double v : core) finite = finite && std::isfinite(v);
  for (double v : full) finite = finite && std::isfinite(v);
  std::printf("ZMP (eq. 5) in R: x %.6f y %.6f m; (eq. 6): x %.6f y %.6f m\n", core[k::CoreOut::kZMP5_x],
              core[k::CoreOut::kZMP5_y], core[k::CoreOut::kZMP6_x], core[k::CoreOut::kZMP6_y]);
  std::printf("double-support split: R_Z L %.4f R %.4f N\n", full[k::FullOut::kRZ_L], full[k::FullOut::kRZ_R]);
  const double same = std::abs(core[k::CoreOut::kZMP5_y] - full[k::FullOut::kZMP5_y]);
  if (!finite || same != 0.0) {
    std::printf("FAILED: %s\n", finite ? "core and full disagree" : "non-finite output");
    return 1;
  }
  return 0;
}
