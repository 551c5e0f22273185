// Kernels shared by the build-time generator (kernel_gen.cc) and the tests
// that compile and run its output (kernel_test.cc).
#pragma once

#include <bipedgen/derive/symbolic/kernel.h>

namespace bipedgen::symbolic::testing {

// sin/cos pairs, powers, audited divisions (per factor and per product),
// select/less/abs/sqrt, negation, subtraction, constant and pass-through
// outputs. `shuffled` builds the same expressions in a different order (decoy
// nodes first, symbols and operands reversed) so node ids differ.
KernelSpec MakeTrigKernel(bool shuffled);

// A planar two-link chain: positions, velocities and accelerations by
// TimeDerivative, and a ZMP-like quotient with an audited denominator.
KernelSpec MakeMechKernel(bool shuffled);

// Same as MakeMechKernel with another name, emitted as a header-only template.
KernelSpec MakeMechTemplateKernel(bool shuffled);

}  // namespace bipedgen::symbolic::testing
