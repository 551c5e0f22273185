// A hand-written Eigen implementation of the benchmark's core kernel
// (../shared/BENCHMARK.md), as one would write it without a symbolic step:
// a 4x4 homogeneous transform per segment, each point's 3x6 Jacobian by the
// chain rule (a_k x (p - o_k) for revolute joint k), its time derivative by
// the chain rule again, v = J qd, a = J qdd + dJ/dt qd. The yardstick the
// generated CoreLeft is timed against (bench/kernel_bench.cc) and checked
// against at 1e-12 (tests/controller/eigen_reference_test.cc).
#pragma once

namespace bipedgen::bench {

// Same arguments, outputs and layout as kernels::CoreLeft (bench_kernels/core_left.h, emitted by the bench build):
// q, qd, qdd [12] (thL1..thL6, thR1..thR6), params [15], out [25]. No allocation.
void EigenCoreLeft(const double* q, const double* qd, const double* qdd, const double* params,
                   double* out) noexcept;

}  // namespace bipedgen::bench
