// The kernels' own sines and cosines (generated/kernel_math.h, which every
// generated source includes) for kernel_bench's row beside the C library's.
#include <bipedgen/generated/kernel_math.h>

namespace bipedgen::bench {

void KernelSincos12(const double* q, const double*, const double*, const double*, double* out) {
  bipedgen_kernel_sincos<12>(q, out, out + 12);
}

}  // namespace bipedgen::bench
