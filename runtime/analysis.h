// The paper's pipeline (sections 4 and 5) on the generated kernels: from a
// recorded gait to the robot's balanced motion, ZMP and ground forces, sample
// by sample. Pinocchio style: a GaitPlan (fixed once: trajectories, phases,
// sway timing) and a Workspace that holds every buffer, so Analyze allocates
// nothing.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/body_offset.h>
#include <bipedgen/runtime/flat_floor.h>
#include <bipedgen/runtime/gait_io.h>
#include <bipedgen/runtime/biped_model.h>
#include <bipedgen/runtime/motion.h>
#include <bipedgen/runtime/phases.h>
#include <bipedgen/runtime/sway.h>

namespace bipedgen::runtime {

enum class ZmpForm { kPointMasses /* eq. 5 */, kCgOnly /* eq. 6 */ };

// The floor the plan walks on: the recording's own world frame (section 4.5:
// the standing foot still, the other free, the floor stepping at each change
// of support), or a flat floor with the feet on their paths (flat_floor.h).
enum class Floor { kRecorded, kFlat };

struct PlanOptions {
  TimeScaleOptions time_scale;  // speed_limit 0: the robot file's drive limit
  int oversample = 1;           // analysis samples per recorded sample interval
  Floor floor = Floor::kRecorded;
  // Floor::kFlat: the body lowered so that the legs also reach with the body
  // anywhere within this of its path along x [m], the room a sagittal balance
  // (SetBodyOffset) moves it in; with room, the drive-limit time scale slows
  // the walk to kSampledSpeedShare of the limit.
  double offset_room = 0.0;
  // Retarget's scale of the hips' flexion, in (0, 1]. stride_auto (flat floor
  // only): the first of kStrideLadder whose footprints the legs reach, from
  // stride_scale down.
  double stride_scale = 1.0;
  bool stride_auto = false;
};

// The strides tried for PlanOptions::stride_auto, longest first: tenths down
// to half the recording's (shorter is a shuffle, not the recorded walk).
inline constexpr std::array<double, 6> kStrideLadder = {1.0, 0.9, 0.8, 0.7, 0.6, 0.5};

// A balance that changes the joints bounds their speeds at the samples to
// this share of the drive limit: between the samples the cubics run faster
// (5% over the limit on the default walk with bounds at the full limit).
inline constexpr double kSampledSpeedShare = 0.95;

// Where the retargeted ankle pitch (the level foot of eq. 1) stopped at its
// joint's limit, the foot tilting instead.
struct AnkleStop {
  int samples = 0;          // recorded samples of either ankle held at a limit
  double tilt = 0.0;        // the largest tilt it left [rad]
  int joint = -1;           // q index of that ankle
  double recorded_t = 0.0;  // and its time in the recording [s]
};

// What stays fixed while the sway is tuned.
struct GaitPlan {
  BipedModel biped;  // the robot's kernels, their parameters and the robot's values
  model::SpringModel spring;
  double drive_speed_limit = 0.0;                  // [rad/s]
  double hip_roll_lower = 0, hip_roll_upper = 0;   // th2 limits [rad] (both legs)
  double ankle_roll_lower = 0, ankle_roll_upper = 0;  // th6 limits
  std::array<double, kJointCount> joint_lower{}, joint_upper{};  // every joint's limits, q order [rad]
  std::array<double, kJointCount> joint_effort{};  // the URDF's effort limits, q order [N m]; 0: none given
  JointTrajectories joints;  // recorded joints in robot time (th2 = th6 = 0)
  std::vector<double> t;     // analysis sample times [s]
  AnkleStop ankle_stop;      // the retargeting's ankles at their limits
  Phases phases;             // from the recorded motion; the sway keeps z_FL - z_FR's sign (th2L = th2R)
  Sway sway;
  Floor floor = Floor::kRecorded;
  std::vector<Footprint> footprints;  // Floor::kFlat: the feet's places on the floor
  // Floor::kFlat: what the sagittal balance moves the body against, with the
  // lowering fixed at the recorded motion's, and the body's offset (none
  // unless SetBodyOffset gave one).
  FlatFloorTargets flat;
  double body_lowering = 0.0;  // [m]
  double offset_room = 0.0;    // PlanOptions::offset_room [m]
  double stride_scale = 1.0;   // the hips' flexion scale the plan was made with (Retarget)
  OffsetSpline body_offset;
};

// Throws InputError for a robot or recording the method cannot balance (no
// double support, no step, too short). Without kernels: the shipped ones
// (ShippedKernels, the paper's layout).
GaitPlan PlanGait(const model::RobotModel& robot, const GaitRecording& gait, const PlanOptions& options);
GaitPlan PlanGait(const model::RobotModel& robot, const GaitRecording& gait, const PlanOptions& options,
                  BipedModel biped);

// The plan's walk with the body moved over the feet by b(t) along x of O
// (flat floor only): the legs' joints by the IK, each foot on its path, the
// lowering kept. With dq_doffset, each sample's joint Jacobian with respect to
// the body's displacement. Throws InputError on the recorded floor, for an
// offset whose span is not the plan's, or for a foot out of reach.
void SetBodyOffset(GaitPlan& plan, const OffsetSpline& offset,
                   std::vector<JointOffsetJacobian>* dq_doffset = nullptr);

// An offset spline over the plan's span with knots at most spacing apart, zero.
OffsetSpline ZeroBodyOffset(const GaitPlan& plan, double spacing);

// th2L = th2R = th2 and th6j = -th2j (eq. 3) in the paper's angles, added to
// the plan's joints in the URDF's (q, qd, qdd each kJointCount long).
void AddSway(const GaitPlan& plan, const SwayValue& s, double* q, double* qd, double* qdd) noexcept;

struct Vec2 {
  double x = 0, y = 0;
};
struct Point3 {
  double x = 0, y = 0, z = 0;
};

// What the standing leg's Balance kernel gives at one sample, read as the
// paper's quantities: positions in R, reactions on the legs, positive up.
struct BalanceSample {
  std::array<Point3, 2> F, S;  // F and sole points of L, R
  Point3 cg, v_cg, a_cg;       // CG in R; absolute velocity and acceleration
  Vec2 zmp5, zmp6;             // ZMP (eq. 5) and (eq. 6), in R
  double Oz_R = 0;             // height of R above the ground [m]
  std::array<Point3, 2> reaction;       // on L, R [N]
  std::array<Point3, 2> contact_point;  // in R; for a foot off the ground: its sole point
  std::array<double, 2> reaction_moment_x{}, reaction_moment_y{};  // R_Z dx, R_Z dy (double support)
  std::array<bool, 2> contact_point_valid{};  // false where the load is below the kernels' threshold
  std::array<double, 2> mu{};                 // (eq. 22), 0 for a foot off the ground
  bool in_domain = true;  // zdd_CG - g_Z and the feet's separation within the kernels' bounds
};

// The per-sample step of Analyze and of the controller's Tick: runs the
// standing leg's Balance kernel into out (kernels::BalanceOut::kCount values)
// and reads it; reactions by (10-11) at the ZMP of (5) in single support, by
// the staged split (16-20) in double support.
void EvaluateBalance(const BipedModel& biped, const double* q, const double* qd, const double* qdd,
                     model::Side support, bool double_support, double* out, BalanceSample& s) noexcept;
// EvaluateBalance's reading of the kernel's outputs out (kernels::BalanceOut::kCount values).
void ReadBalance(const BipedModel& biped, const double* out, model::Side support, bool double_support,
                 BalanceSample& s) noexcept;

// Which foot stands still in O (s1: its F point does not move) and whether the
// other one carries load too. In single support the polygon is the standing
// sole; in double support the convex hull of both soles.
struct SupportState {
  model::Side standing = model::Side::kLeft;
  bool double_support = false;
  // Whether the side's sole is part of the support polygon.
  bool Carries(model::Side side) const noexcept { return double_support || side == standing; }
};

// One sample of a gait: the balance quantities and what needs the gait's
// history (the world frame O, the spring), the margin, the residual.
struct SampleResult : BalanceSample {
  double t = 0;
  model::Side support = model::Side::kLeft;  // s1, the leg that stands still in O
  bool double_support = false;
  SupportState support_state() const noexcept { return {support, double_support}; }
  std::array<bool, 2> contact{};
  std::array<double, kJointCount> q{}, qd{}, qdd{};
  std::array<std::array<Point3, 7>, 2> skeleton;  // per leg: joint origins J1..J6 (J6 = F), then S; in R
  Point3 O_R, O_cg, O_zmp5, O_zmp6;
  std::array<Point3, 2> O_F;
  // ZMP (the chosen form) against the support polygon: signed distance to its
  // edge (positive inside), and the lateral and sagittal parts.
  double margin = 0, margin_lateral = 0, margin_sagittal = 0;
  std::array<double, 2> spring{};  // (eq. 21) [N]
  double force_residual = 0;       // |(eq. 7)| of the reported reactions [N]
};

// The runtime runs the batch kernels (structure of arrays) on blocks of this
// many samples: Analyze the Balance kernels per support leg and the Skeleton
// kernel on consecutive samples, the planner the phases' Balance kernel, the
// torque margin the JointTorques kernels. A block's rows stay in cache, and
// their stride (count x 8 bytes) is not a power of two, whose rows would share
// cache sets (256: Analyze 1.43 times slower on long plans, docs/benchmarks.md).
inline constexpr int kSampleBlock = 250;

// A block's inputs and outputs, element e of block sample s at [e * count + s]
// (count: the samples in the block, at most kSampleBlock).
struct SampleBlock {
  std::size_t num_params;  // the kernels' parameters per sample
  std::vector<double> q, qd, qdd, params, reactions, contacts, out;
  std::vector<std::size_t> sample;  // the block's samples
  explicit SampleBlock(const BipedModel& biped);
  // Block sample s: its angles, its rates unless null, and the parameters.
  void Set(std::size_t s, std::size_t count, const double* q_s, const double* qd_s, const double* qdd_s,
           const double* params_s) noexcept;
  // The next samples from samples[i] on that stand on `support` (at most
  // kSampleBlock), into sample[] with their q, qd, qdd and the parameters; i
  // moves past the last one looked at. Their count (0: none left).
  std::size_t NextOfSupport(const std::vector<SampleResult>& samples, model::Side support, std::size_t& i,
                            const double* params_s) noexcept;
  double Out(std::size_t e, std::size_t s, std::size_t count) const noexcept { return out[e * count + s]; }
};

struct Workspace {
  std::vector<SampleResult> samples;
  SampleBlock block;
  explicit Workspace(const GaitPlan& plan) : samples(plan.t.size()), block(plan.biped) {}
};

// Runs every sample for the given sway. No allocation: every buffer is in ws.
void Analyze(const GaitPlan& plan, const SwayParameters& sway, ZmpForm form, Workspace& ws) noexcept;

// Support polygon: the standing foot, or in double support the convex hull of
// both soles (each a sole rectangle centred on its sole point); the signed
// distance of p to its edge and the lateral and sagittal parts (distances to
// its y and x extent).
struct PolygonMargin {
  double signed_distance = 0, lateral = 0, sagittal = 0;
};
PolygonMargin SupportMargin(const Vec2& p, const std::array<Point3, 2>& soles, const SupportState& support,
                            const SoleSize& sole) noexcept;

}  // namespace bipedgen::runtime
