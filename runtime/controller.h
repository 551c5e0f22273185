// The balance quantities for a controller, one call per control tick: from the
// measured (q, qd, qdd) of both legs and the support state to the CG, both
// ZMP forms (eq. 5 and 6), the margin to the support polygon, the reactions
// and the contact points. Pinocchio style: a ControllerModel fixed at start-up
// (the only place that can throw) and a ControllerWorkspace that holds every
// buffer, so Tick allocates nothing, never throws and never takes a lock.
// docs/controller.md shows the loop; examples/controller/ is a project that
// uses it through an installed package.
#pragma once

#include <array>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/analysis.h>

namespace bipedgen::runtime {

// What stays fixed while the controller runs.
struct ControllerModel {
  BipedModel biped;                      // the robot's kernels, parameters and values
  ZmpForm form = ZmpForm::kPointMasses;  // the ZMP the margin is taken of
};

// From a loaded robot (model::LoadRobot) with the shipped kernels, which
// throw InputError when the robot has not the paper's layout (ShippedKernels).
ControllerModel MakeControllerModel(const model::RobotModel& robot, ZmpForm form = ZmpForm::kPointMasses);
// From any robot's kernels and values, such as app::LoadRobotKernels gives.
ControllerModel MakeControllerModel(BipedModel biped, ZmpForm form = ZmpForm::kPointMasses);

// Without a robot file: the shipped robot (model::ShippedRobot, the robot
// generated/ was derived from), its values read from it as from its files.
// Allocates (set-up, not a tick).
ControllerModel DefaultControllerModel(ZmpForm form = ZmpForm::kPointMasses);

// The measured joint state: thL1..thL6, thR1..thR6 (motion.h's layout).
struct JointState {
  std::array<double, kJointCount> q{};    // [rad]
  std::array<double, kJointCount> qd{};   // [rad/s]
  std::array<double, kJointCount> qdd{};  // [rad/s^2]
};

// One tick: the balance quantities (BalanceSample: points, CG, both ZMP forms,
// reactions, contact points, mu, in_domain) and what a tick adds. Positions in
// R (the body frame, which only translates), reactions on the legs, positive
// up, in N. Arrays are indexed by model::Side.
struct TickResult : BalanceSample {
  SupportState support;
  double ground_z = 0.0;  // z in R of the ground, the standing sole's plane [m] (-Oz_R)
  // The chosen form's ZMP against the support polygon: signed distance to its
  // edge (positive inside) and its lateral and sagittal parts [m].
  PolygonMargin margin;
  // Every output is a finite number. False only for a non-finite input or one
  // far outside any motion the robot can make; the result is then not usable.
  bool finite = false;
};

// Every buffer a tick needs, allocated once.
struct ControllerWorkspace {
  std::array<double, kernels::BalanceOut::kCount> kernel_out{};  // the Balance kernel's outputs
  TickResult result;
};

// One control tick: the standing leg's Balance kernel (generated/), then the
// margin and the reactions. Returns ws.result. Unchecked and noexcept: the
// inputs are values the caller measured; a NaN gives finite = false, never a
// throw or a trap. No allocation, no I/O, no locks; about 1 us
// (docs/benchmarks.md, "Kernels in controllers").
const TickResult& Tick(const ControllerModel& model, const JointState& joints, const SupportState& support,
                       ControllerWorkspace& ws) noexcept;

}  // namespace bipedgen::runtime
