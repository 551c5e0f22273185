// A robot as the runtime, the optimizer, the simulator and the controller see
// it: its kernels by pointer, their parameters and valid domain, and the
// robot's values read beside them (sole, masses, joint signs). The kernels are
// the shipped ones (generated/, the paper's layout) or another robot's package,
// emitted by `bipedgen derive` and loaded at run time (app/robot_kernels.h).
// Every package has generated/'s signatures and output layouts; only the
// parameters differ (the paper's 15 lengths, masses and g_Z, or g_Z alone with
// the robot's values as constants).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::runtime {

// The sole rectangle both feet share, x by y [m]: the support polygon, the
// optimizer's rows and the controller take one.
struct SoleSize {
  double length = 0.0, width = 0.0;
};

struct BipedModel {
  using Balance = void (*)(const double* q, const double* qd, const double* qdd, const double* params,
                           double* out) noexcept;
  using BalanceBatch = void (*)(int n, const double* q, const double* qd, const double* qdd, const double* params,
                                double* out) noexcept;
  using JointTorquesBatch = void (*)(int n, const double* q, const double* qd, const double* qdd,
                                     const double* params, const double* reactions, const double* contacts,
                                     double* out) noexcept;
  using TorqueSensitivityBatch = void (*)(int n, const double* q, const double* qd, const double* qdd,
                                          const double* params, const double* double_support,
                                          const double* direction, double* out) noexcept;
  using Kinematics = void (*)(const double* q, const double* params, double* out) noexcept;
  using KinematicsBatch = void (*)(int n, const double* q, const double* params, double* out) noexcept;

  // Indexed by the standing leg's model::SideIndex (left 0, right 1).
  std::array<Balance, 2> balance{};
  std::array<BalanceBatch, 2> balance_batch{};
  std::array<BalanceBatch, 2> zmp_sensitivity_batch{};
  std::array<JointTorquesBatch, 2> joint_torques_batch{};
  std::array<TorqueSensitivityBatch, 2> torque_sensitivity_batch{};
  KinematicsBatch skeleton_batch = nullptr;
  Kinematics leg_kinematics = nullptr;

  // The parameter values the kernels take, in their order.
  std::vector<double> params;
  // params are the paper's (model::ParameterVector: d0, l1..l5, h6, masses,
  // g_Z), which the closed-form leg IK reads.
  bool paper_layout = false;
  // The valid domain their bounded divisions rely on (each kernel's manifest).
  double min_foot_separation = 0.0;         // |y_FL - y_FR| [m]
  double min_vertical_load_fraction = 0.0;  // (zdd_CG - g_Z) / |g_Z|
  // What the runtime reads beside the kernels' outputs, from the same robot
  // (SetRobotValues), per leg (left, right).
  SoleSize sole;                       // both feet's (CommonSole)
  double total_mass = 0.0;             // [kg]
  std::array<double, 2> sole_depth{};  // the sole's plane below F, h6 [m]
  std::array<double, 2> foot_mass{};   // the foot's mass, m6 [kg]
  std::array<double, 2> leg_length{};  // thigh and shin: hip pitch to knee to ankle pitch at the zero pose [m]
  double gravity = 0.0;                // g_Z [m/s^2]
  // Each joint's angle in the URDF per the paper's angle, in q order
  // (thL1..thR6): +1, or -1 where the joint's axis points against its role's.
  // The retargeting and the sway are the paper's; these turn them into the URDF's.
  std::array<double, 2 * model::kJointsPerLeg> joint_sign{};

  std::string origin;  // "shipped", or the loaded package's folder
  // Keeps a loaded library mapped while any copy of the set lives.
  std::shared_ptr<const void> library;

  int num_params() const noexcept { return static_cast<int>(params.size()); }
};

// The shipped kernels with the robot's values. Throws InputError for a robot
// without the paper's layout or with legs that are not mirror images
// (model::PaperParameters), or whose soles differ (CommonSole).
BipedModel ShippedKernels(const model::RobotModel& robot);

// The robot's values above (sole .. joint_sign), for any kernel set. Throws
// InputError as CommonSole does.
void SetRobotValues(const model::RobotModel& robot, BipedModel& set);

// The sole both feet share. Throws InputError for feet whose soles differ in size.
SoleSize CommonSole(const model::RobotModel& robot);

}  // namespace bipedgen::runtime
