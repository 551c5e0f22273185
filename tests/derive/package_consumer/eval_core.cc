// Reads states (q, qd, qdd: 36 numbers each) from standard input and prints
// CoreLeft's and CoreRight's outputs for each, one line, shortest exact digits.
#include <cstdio>

#include "generated/biped_kernels.h"

namespace k = bipedgen::kernels;

int main() {
  double x[3 * k::kNumJoints];
  for (;;) {
    for (double& v : x)
      if (std::scanf("%lf", &v) != 1) return 0;
    double out[2][k::CoreOut::kCount];
    k::CoreLeft(x, x + k::kNumJoints, x + 2 * k::kNumJoints, k::kDefaultParameters, out[0]);
    k::CoreRight(x, x + k::kNumJoints, x + 2 * k::kNumJoints, k::kDefaultParameters, out[1]);
    for (const auto& o : out)
      for (double v : o) std::printf("%.17g ", v);
    std::printf("\n");
  }
}
