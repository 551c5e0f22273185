// The recorded walk put on a flat floor with its feet on their paths. The
// recording's own world frame (section 4.5) keeps each standing foot still but
// lets the other slide while it counts as in contact, and steps the floor down
// at every change of support. Here instead:
//  - each contact of a foot (a run of samples where the phases have it in
//    contact) is a footprint: the foot still, level, its F point h6 above z = 0,
//    at the place the recording puts it when it first supports the robot;
//  - the body moves with the standing leg's recorded motion, blended from one
//    footprint to the next across each double support (quintic smoothstep: C2);
//  - a swing foot follows its recorded path relative to the body, corrected by
//    a quintic Hermite term that starts and ends it on its footprints with zero
//    velocity and acceleration;
//  - the body lowered once, for the whole walk, as far as the legs need to
//    reach every footprint with the knee bent (a level foot cannot roll onto
//    its toes as the human foot of the recording does);
//  - the joints come from the exact leg IK (runtime/leg_ik.h) at every sample,
//    interpolated by C2 splines with th5 = -th3 - th4 and th6 = -th2 exact at
//    every time, so the feet stay level between samples too.
// docs/motion.md, "A flat floor".
#pragma once

#include <Eigen/Core>

#include <array>
#include <functional>
#include <span>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/runtime/biped_model.h>
#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/motion.h>
#include <bipedgen/runtime/phases.h>

namespace bipedgen::runtime {

// The knees stay bent at least this much on the flat floor [rad]: a straight
// knee is the leg IK's singularity, where small foot motions need fast joints
// (and the drive limit a slower walk).
inline constexpr double kFlatFloorMinKnee = 0.3;

struct Footprint {
  model::Side side = model::Side::kLeft;
  int first = 0, last = 0;          // the contact's samples, inclusive
  double t_begin = 0, t_end = 0;    // their times [s]
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // F in O [m]; z = h6 with the spring at its stop
  double settle_in = 0, settle_out = 0;          // the spring compressed after landing, released before lift-off [s]
};

struct FlatFloorWalk {
  JointTrajectories joints;           // in robot time, as the recorded ones
  std::vector<Footprint> footprints;  // in time order of their starts
  double body_lowering = 0;           // how far the body is lowered for the legs to reach [m]
  double max_ik_error = 0;            // largest |F(IK) - target| over the samples [m]
  double max_joint_change = 0;        // largest |q - q_recorded| over joints and samples [rad]
};

// What stays fixed while the body is moved over the feet: the footprints and,
// per sample, where the body and both feet are.
struct FlatFloorTargets {
  JointTrajectories recorded;                       // the recorded joints the walk starts from
  std::vector<Footprint> footprints;                // in time order of their starts
  std::vector<double> t;                            // the samples [s]
  std::vector<Eigen::Vector3d> body;                // R in O, before the lowering and any offset [m]
  std::vector<std::array<Eigen::Vector3d, 2>> foot;  // F_L, F_R in O [m]
  std::vector<std::array<double, kJointCount>> recorded_q;  // the recorded angles (the feet's yaw) [rad]
};

// spring_travel: the foot spring's travel (eq. 21) [m]; a landing foot comes
// to rest with its spring just touching and compresses it to the stop early
// in the double support, a lifting foot releases it late in it. 0: the feet
// land and lift with the spring at its stop.
FlatFloorTargets FlatFloorTargetsOf(const JointTrajectories& recorded, const Phases& phases, std::span<const double> t,
                                    const BipedModel& kernels, double spring_travel = 0.0);

// A footprint the legs cannot reach: bad input like any other, told apart so
// that a planner can try shorter strides (PlanOptions::stride_scale).
class OutOfReach : public InputError {
 public:
  using InputError::InputError;
};

// How far the body must come down for every leg to reach its target with the
// knee bent, the body displaced by offset[i] at sample i (empty: none).
// Throws OutOfReach beyond a quarter of thigh and shin, naming the sample.
double RequiredLowering(const FlatFloorTargets& targets, const BipedModel& kernels,
                        std::span<const Eigen::Vector3d> offset);

// d q / d offset at one sample: how the joints (q order) move when the body
// moves while both feet hold their place and orientation (the legs' IK).
using JointOffsetJacobian = Eigen::Matrix<double, kJointCount, 3>;

// The legs' IK at every sample with the body displaced by offset[i] (empty:
// none) and lowered by lowering, splined (C2) as PutOnFlatFloor says; with
// dq_doffset, also each sample's JointOffsetJacobian. Throws InputError when
// a foot is out of reach.
FlatFloorWalk RealizeFlatFloor(const FlatFloorTargets& targets, const BipedModel& kernels,
                               std::span<const Eigen::Vector3d> offset, double lowering,
                               std::vector<JointOffsetJacobian>* dq_doffset = nullptr);

// A displacement of the body from its path at robot time t [m], for a balance
// that moves the body while the feet keep their paths (C2 in t, or the joints
// are not).
using BodyOffset = std::function<Eigen::Vector3d(double t)>;

// The three steps above. Throws InputError when a foot target is beyond its
// leg's reach, naming the sample and the foot.
FlatFloorWalk PutOnFlatFloor(const JointTrajectories& recorded, const Phases& phases, std::span<const double> t,
                             const BipedModel& kernels, const BodyOffset& offset = nullptr,
                             double spring_travel = 0.0);

}  // namespace bipedgen::runtime
