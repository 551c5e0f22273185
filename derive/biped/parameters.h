// How the robot's geometry enters the kernels. A robot with the paper's layout
// and mirror-image legs (model::PaperParameters accepts it): the paper's
// lengths and masses as parameters, with the URDF's values as defaults, so one
// set of kernels serves every robot of the same build; offsets the paper does
// not name enter as constants. Any other robot (docs/derivation.md, general
// robots): every length, axis and mass of each leg is a constant and only g_Z
// stays a parameter.
#pragma once

#include <array>
#include <span>
#include <vector>

#include <bipedgen/derive/biped/chain.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/rigid_inertia.h>
#include <bipedgen/model/robot_model.h>

namespace bipedgen::biped {

using model::kD0, model::kL1, model::kL2, model::kL3, model::kL4, model::kL5, model::kH6, model::kM0, model::kM1,
    model::kGZ, model::kNumParams, model::ParameterTable, model::ParameterInfo;

// The whole robot over a scalar: the body point mass at R (plus any URDF
// offset) and both legs, left first.
template <typename T>
struct BipedGeometry {
  T body_mass{};
  Vec3<T> body_com;
  std::array<LegGeometry<T>, 2> legs;
  T total_mass{};
  T h6{};  // height of F above the sole: O z_F = h6 on the ground
  std::array<T, 2> leg_h6;  // the same per leg (h6 for both in the paper's case)
  T gZ{};
};

// One geometric entry: a parameter times a scale, or a constant.
struct Entry {
  int param = -1;  // -1: constant
  double scale = 0.0;
  double constant = 0.0;
};
struct ParameterMap {
  struct Leg {
    std::array<int, kJoints> role = {0, 1, 2, 3, 4, 5};  // along the chain
    std::array<std::array<Entry, 3>, kJoints> joint_origin;
    std::array<JointAxis, kJoints> axis{};
    std::array<std::array<Entry, 3>, kJoints> com;
    std::array<Entry, kJoints> mass;
    std::array<Matrix3, kJoints> inertia{};  // rigid segments' tensors (constants); zero: point masses
    std::array<Entry, 3> sole;
  };
  std::array<Leg, 2> legs;
  std::array<Entry, 3> body_com;
  Entry body_mass;
  // The paper's case: both legs take m1..m6 and h6, m = m0 + 2 (m1 + ... + m6).
  bool shared_legs = true;
};

struct RobotParameters {
  model::ParameterVector defaults{};  // the URDF's values (only g_Z for a general robot, the rest 0)
  // The parameters the kernels take, in their order: all of them in the
  // paper's case, g_Z alone otherwise.
  std::vector<int> kernel_params;
  bool paper_layout = true;  // the paper's parameters (not a general robot)
  model::InertiaModel inertia = model::InertiaModel::kPoint;
  bool rigid_segments = false;  // some segment has a tensor in the map (kRigid)
  std::vector<std::string> inertia_warnings;  // segments kept as point masses under kRigid (model::RigidInertias)
  ParameterMap map;
  // The valid domain's lateral bound on the feet, |y_FL - y_FR| >= it [m]:
  // MinFootSeparation of the robot.
  double min_foot_separation = 0.0;
};

// The paper robot's bound on the feet's lateral separation, and every robot's largest.
inline constexpr double kMinFootSeparation = 0.02;  // |y_Fs1 - y_Fs2| [m]

// The feet's lateral separation the kernels' double support needs at least
// (eq. 16 divides by it): kMinFootSeparation, or a third of the robot's
// stance (|y_FL - y_FR| at the zero pose) if that is less, so that a small
// robot's double support stays in the domain.
double MinFootSeparation(const model::RobotModel& robot);
// The paper's map when model::PaperParameters accepts the robot, else the
// general one: the robot's numbers as constants. With kRigid and a segment
// that has a plausible tensor, the general map with the tensors (the paper's
// parameters are masses and lengths only); a robot without any tensor, like
// the paper's, keeps the point-mass map, so its kernels stay the same.
RobotParameters ReadParameters(const model::RobotModel& robot,
                               model::InertiaModel inertia = model::InertiaModel::kPoint);

template <typename T>
T Apply(const Entry& e, std::span<const T> params) {
  if (e.param < 0) return T(e.constant);
  if (e.scale == 1.0) return params[e.param];
  return T(e.scale) * params[e.param];
}

template <typename T>
Vec3<T> Apply(const std::array<Entry, 3>& e, std::span<const T> params) {
  return {Apply(e[0], params), Apply(e[1], params), Apply(e[2], params)};
}

// Symbols give the derivation, numbers its numeric twin.
// Only the expressions the kernels use are built (the engine's pool is
// shared, and the paper's kernels must stay byte-identical).
template <typename T>
BipedGeometry<T> MakeGeometry(const ParameterMap& map, std::span<const T> params) {
  BipedGeometry<T> g;
  g.body_mass = Apply(map.body_mass, params);
  g.body_com = Apply(map.body_com, params);
  for (int side = 0; side < 2; ++side) {
    const ParameterMap::Leg& m = map.legs[side];
    LegGeometry<T>& leg = g.legs[side];
    leg.role = m.role;
    for (int k = 0; k < kJoints; ++k) {
      leg.joint_origin[k] = Apply(m.joint_origin[k], params);
      leg.axis[k] = m.axis[k];
      leg.com[k] = Apply(m.com[k], params);
      leg.mass[k] = Apply(m.mass[k], params);
      leg.inertia[k] = m.inertia[k];
    }
    leg.sole = Apply(m.sole, params);
  }
  if (map.shared_legs) {
    T legs_mass = params[kM1];
    for (int k = 1; k < kJoints; ++k) legs_mass = legs_mass + params[kM1 + k];
    g.total_mass = params[kM0] + T(2.0) * legs_mass;
    g.h6 = params[kH6];
    g.leg_h6 = {g.h6, g.h6};
  } else {
    T total = g.body_mass;
    for (const LegGeometry<T>& leg : g.legs)
      for (const T& m : leg.mass) total = total + m;
    g.total_mass = total;
    for (int side = 0; side < 2; ++side) g.leg_h6[side] = T(-map.legs[side].sole[2].constant);
    g.h6 = g.leg_h6[0];
  }
  g.gZ = params[kGZ];
  return g;
}

}  // namespace bipedgen::biped
