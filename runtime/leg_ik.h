// Inverse kinematics of one leg: the joint angles that put its F point at a
// point of R with the foot flat (level, turned by a yaw about z). The paper's
// chain (docs/model.md: every offset below the hip vertical) has a closed form;
// Newton steps on the derived LegKinematics kernel (F, the foot's orientation
// and their Jacobian) then make it exact to rounding, and serve a start from
// any nearby solution.
#pragma once

#include <Eigen/Core>

#include <array>

#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/runtime/biped_model.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::runtime {

using LegAngles = std::array<double, model::kJointsPerLeg>;  // th1..th6 of one leg [rad]

struct LegTarget {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();  // in R [m]
  double yaw = 0.0;                             // the foot turned about z [rad]; level
};

struct LegIkResult {
  LegAngles th{};
  bool reachable = true;         // false: F beyond the leg's reach (th is the nearest stretched pose)
  bool converged = false;        // the residual below the tolerance
  double position_error = 0.0;   // |F(th) - target| [m]
  double orientation_error = 0.0;  // angle between the foot and the target orientation [rad]
  int iterations = 0;            // Newton steps taken
  Eigen::Matrix<double, 6, 6> jacobian = Eigen::Matrix<double, 6, 6>::Zero();  // at th, as EvaluateLegKinematics
};

// The knee bent forward (th4 >= 0), the solution a walking leg takes. For
// kernels with the paper's parameters only (BipedModel::paper_layout).
LegAngles ClosedFormLegIk(const BipedModel& kernels, model::Side side, const LegTarget& target,
                          bool* reachable = nullptr) noexcept;

// Newton from start to a residual below 1e-12 m and rad, at most 20 steps;
// without a start, from the closed form. Kernels without the paper's layout
// have none: Newton starts from a bent leg (the knee forward) unless given a
// start, takes at most 60 steps of at most 0.3 rad, and reachable means converged.
LegIkResult SolveLegIk(const BipedModel& kernels, model::Side side, const LegTarget& target,
                       const LegAngles* start = nullptr) noexcept;

// F in R, the foot's orientation in R, and the 6 x 6 geometric Jacobian (rows:
// dF, then the foot's angular velocity) of one leg at th, from the kernel.
struct LegKinematicsValue {
  Eigen::Vector3d F;
  Eigen::Matrix3d foot;
  Eigen::Matrix<double, 6, 6> jacobian;
};
LegKinematicsValue EvaluateLegKinematics(const BipedModel& kernels, model::Side side,
                                         const LegAngles& th) noexcept;

}  // namespace bipedgen::runtime
