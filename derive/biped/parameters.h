// How the robot's geometry enters the kernels: the paper's lengths and masses
// (model/paper_parameters.h) as parameters, with the URDF's values as
// defaults, so one set of kernels serves every robot of the same build.
// Offsets the paper does not name (a joint set forward, a centre of mass off
// the segment's middle) are read from the URDF and enter as constants.
#pragma once

#include <array>
#include <span>

#include "derive/biped/chain.h"
#include "model/paper_parameters.h"
#include "model/robot_model.h"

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
    std::array<std::array<Entry, 3>, kJoints> joint_origin;
    std::array<Axis3, kJoints> axis{};
    std::array<std::array<Entry, 3>, kJoints> com;
    std::array<Entry, 3> sole;
  };
  std::array<Leg, 2> legs;
  std::array<Entry, 3> body_com;
};

struct RobotParameters {
  model::ParameterVector defaults{};  // the URDF's values
  ParameterMap map;
};
// Throws InputError when the legs are not mirror images (PaperParameters).
RobotParameters ReadParameters(const model::RobotModel& robot);

template <typename T>
T Apply(const Entry& e, std::span<const T> params) {
  if (e.param < 0) return T(e.constant);
  return T(e.scale) * params[e.param];
}

template <typename T>
Vec3<T> Apply(const std::array<Entry, 3>& e, std::span<const T> params) {
  return {Apply(e[0], params), Apply(e[1], params), Apply(e[2], params)};
}

// Symbols give the derivation, numbers its numeric twin.
template <typename T>
BipedGeometry<T> MakeGeometry(const ParameterMap& map, std::span<const T> params) {
  BipedGeometry<T> g;
  g.body_mass = params[kM0];
  g.body_com = Apply(map.body_com, params);
  for (int side = 0; side < 2; ++side) {
    const ParameterMap::Leg& m = map.legs[side];
    LegGeometry<T>& leg = g.legs[side];
    for (int k = 0; k < kJoints; ++k) {
      leg.joint_origin[k] = Apply(m.joint_origin[k], params);
      leg.axis[k] = m.axis[k];
      leg.com[k] = Apply(m.com[k], params);
      leg.mass[k] = params[kM1 + k];
    }
    leg.sole = Apply(m.sole, params);
  }
  T legs_mass = params[kM1];
  for (int k = 1; k < kJoints; ++k) legs_mass = legs_mass + params[kM1 + k];
  g.total_mass = params[kM0] + T(2.0) * legs_mass;
  g.h6 = params[kH6];
  g.gZ = params[kGZ];
  return g;
}

}  // namespace bipedgen::biped
