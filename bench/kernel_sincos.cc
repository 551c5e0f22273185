// The kernels' own sines and cosines (the batch every generated source
// carries, derive/symbolic/kernel.cc) for kernel_bench's row beside the C
// library's. The namespace of the Skeleton kernel this brings along is
// renamed so that it does not collide with the library's.
#define kernels kernels_sincos_copy
#include "generated/skeleton.cc"
#undef kernels

namespace bipedgen::bench {

void KernelSincos12(const double* q, const double*, const double*, const double*, double* out) {
  bipedgen_kernel_sincos<12>(q, out, out + 12);
}

}  // namespace bipedgen::bench
