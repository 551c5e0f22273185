// The kernels bipedgen emits into generated/, as specifications for the
// engine's emitter: inputs, outputs and the audit of every division.
#pragma once

#include <string>
#include <vector>

#include <bipedgen/derive/biped/derivation.h>
#include <bipedgen/derive/symbolic/kernel.h>

namespace bipedgen::biped {

// The valid domain the bounded denominators rely on (stated in each manifest;
// the runtime checks every sample against it and flags those outside), with
// the feet's lateral bound the robot's (RobotParameters::min_foot_separation).
inline constexpr double kMinVerticalLoadFraction = 0.2;  // (zdd_CG - g_Z) / |g_Z|

// The product's kernels, in emission order (generated/): balance (what the
// runtime evaluates per sample), Newton-Euler residuals, joint torques, ZMP
// sensitivities for the optimizer, each for both support legs (suffix Left /
// Right: s1); the skeleton, for drawing; and the legs' kinematics with their
// Jacobians, for the leg IK; the joint torques of the planned force
// distribution with their directional derivative, for the optimizer's torque
// rows (both support legs).
std::vector<symbolic::KernelSpec> BuildKernelSpecs(const BipedDerivation& d);
// The benchmark's kernels (docs/benchmarks.md), emitted only on request
// (bipedgen derive --bench-kernels, into bench's build tree): core and full,
// for both support legs. Balance repeats Full's outputs first, in its order.
std::vector<symbolic::KernelSpec> BuildBenchKernelSpecs(const BipedDerivation& d);

// Only the core and full kernels of one support leg.
symbolic::KernelSpec CoreKernelSpec(const BipedDerivation& d, model::Side s1);
symbolic::KernelSpec FullKernelSpec(const BipedDerivation& d, model::Side s1);
// The joint torques of given reactions and contact points (one support leg).
symbolic::KernelSpec JointTorqueKernelSpec(const BipedDerivation& d, model::Side s1);
// The joint torques of the force distribution Balance gives, from the state
// alone, with their derivative along a direction of the state.
symbolic::KernelSpec TorqueSensitivityKernelSpec(const BipedDerivation& d, model::Side s1);

}  // namespace bipedgen::biped
