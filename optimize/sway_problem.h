// The sway problem, stated once for any solver: choose the sway's
// amplitude(s) A and phase delta (runtime/sway.h) so the ZMP stays inside the
// support polygon along the whole gait.
//
// Variables, in order: the amplitudes (one, or one per double-support event),
// the phase delta unless it is fixed, and for the epigraph objective the
// margin m [m].
// Constraints, per analysis sample, in order:
//   - the support polygon, each row h(x) >= m (max-margin) or >= the required
//     margin (min-amplitude), h the ZMP's distance inside one edge:
//       lateral (default, the paper's criterion): y - y_min and y_max - y,
//         y_min/y_max the polygon's lateral extent (S_y -+ W/2 over the support feet);
//       full: also x - x_min and x_max - x, and in double support the two
//         edges of the hull parallel to S_L - S_R (the hull of two equal
//         axis-aligned soles has exactly these six edges);
//   - th2 within the hip roll limits and th6 = -th2 within the ankle roll limits;
//   - |th2d| <= the drive speed limit.
// The sagittal balance (offset_spacing > 0, on a flat-floor plan, the full
// polygon) adds the body's forward offset over the feet, b(t) =
// sum_k c_k B_k(t) (runtime/body_offset.h), realised by the legs' IK: the
// coefficients c_k are variables after the phase, and every sample also has
// rows for the pitch joints' (hip, knee, ankle of both legs) position limits
// and speeds, and for each joint with an effort in the URDF its planned torque
// (runtime/torque_sensitivity.h) within +-effort. |c_k| <= the plan's
// offset_room, within which the legs reach (so |b| does too: B-spline weights
// are positive and sum to 1).
// Objectives: max-margin minimises -m (+ offset_weight sum c_k^2); min-amplitude
// minimises sum A_k^2 (+ sum (c_k / (l3 + l4))^2, the legs' pitch change);
// both add offset_smoothing times the integral of the offset's acceleration
// squared (OffsetCost).
// Values and derivatives come from runtime::AnalyzeSensitivity (exact, from
// the generated kernels); the Jacobian is sparse: a sample's rows depend on at
// most two amplitudes, the phase and m, and on the offset coefficients within
// kOffsetWindow samples of it (see JacobianValues).
#pragma once

#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <bipedgen/optimize/nlp.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/sensitivity.h>
#include <bipedgen/runtime/smoothing_spline.h>
#include <bipedgen/runtime/torque_sensitivity.h>

namespace bipedgen::optimize {

enum class SwayObjective { kMaxMargin, kMinAmplitude };
enum class SupportPolygon { kLateral, kFull };

struct SwayProblemOptions {
  SwayObjective objective = SwayObjective::kMaxMargin;
  SupportPolygon polygon = SupportPolygon::kLateral;
  runtime::ZmpForm form = runtime::ZmpForm::kPointMasses;
  bool per_step = false;          // one amplitude per double-support event
  double required_margin = 0.005;  // [m], the rows' lower bound for min-amplitude
  // The start: one amplitude (copied to every event with per_step) or one per
  // event [rad], and delta [rad]. delta = pi/2 is the half-step phase.
  std::vector<double> start_amplitude{0.1};
  double start_phase = std::numbers::pi / 2;
  bool fix_phase = false;  // delta stays at start_phase and is no variable (the paper's: 0)
  // The phase's bounds [rad]: one turn, so that with A >= 0 every sway is
  // reachable once.
  double phase_lower = -std::numbers::pi, phase_upper = std::numbers::pi;
  // SolveSway, not the problem: for max-margin with a free phase and no body
  // offset, also solve from the multi-start's fixed starts over the phase's
  // period and keep the best (MultiStarts, sway_optimizer.h).
  bool multi_start = true;
  // The sagittal balance: knots of b(t) at most this far apart [s]; 0: none.
  // (On the default walk 0.1 s let the optimum race the ZMP from heel to toe
  // within a step, which MuJoCo's servoed robot followed 14 mm RMS off; at
  // 0.3 s, the command's default, under 5 mm: docs/optimize.md.)
  double offset_spacing = 0.0;
  double offset_weight = 0.001;  // max-margin's weight on sum c_k^2 [1/m]
  double offset_smoothing = 1e-6;  // the weight on the integral of bdd^2 [s^3/m]
  std::vector<double> start_offset;  // c_k to start from [m]; empty: 0
};

// The natural spline that carries a sample's joint change to the rates of its
// neighbours damps it by 2 - sqrt(3) per sample: beyond this many samples it
// is below 1e-22 of its size and is left out of the Jacobian.
inline constexpr int kOffsetWindow = 40;

// What a constraint row stands for.
enum class RowKind {
  kLateralLow,    // y - y_min
  kLateralHigh,   // y_max - y
  kSagittalLow,   // x - x_min (full polygon)
  kSagittalHigh,  // x_max - x (full polygon)
  kDiagonalPlus,   // double support, full polygon: the hull's edges parallel to S_L - S_R,
  kDiagonalMinus,  // outward normals +-(-d_y, d_x), d = S_L - S_R
  kRollLimit,  // th2
  kSpeedLimit,  // th2d
  kJointLimit,  // a pitch joint's angle (sagittal balance)
  kJointSpeed,  // a pitch joint's speed (sagittal balance)
  kJointTorque,  // a joint's planned torque (sagittal balance, joints with an effort)
};
struct RowInfo {
  int sample = 0;
  RowKind kind = RowKind::kLateralLow;
  int joint = -1;  // kJointLimit, kJointSpeed, kJointTorque: the joint's q index
};

// The amplitudes' upper bound [rad] (the lower is 0): the largest |th2| the
// roll joints' limits allow, th2 on the hip roll and th6 = -th2 on the ankle
// roll. A start amplitude above it is outside the problem's bounds, which
// NLopt refuses (invalid arguments) and Ipopt moves inside.
double MaxSwayAmplitude(const runtime::GaitPlan& plan) noexcept;

class SwayProblem final : public Nlp {
 public:
  // The plan must outlive the problem. Throws InputError for a start amplitude
  // count that is neither 1 nor one per event, a start phase outside the phase
  // bounds, a negative start amplitude, or a negative required margin.
  SwayProblem(const runtime::GaitPlan& plan, SwayProblemOptions options);

  int num_variables() const noexcept override { return n_vars_; }
  int num_constraints() const noexcept override { return static_cast<int>(rows_.size()); }
  void VariableBounds(std::span<double> lower, std::span<double> upper) const override;
  void ConstraintBounds(std::span<double> lower, std::span<double> upper) const override;
  void InitialPoint(std::span<double> x) const override;
  double Objective(std::span<const double> x) override;
  void ObjectiveGradient(std::span<const double> x, std::span<double> gradient) override;
  void Constraints(std::span<const double> x, std::span<double> g) override;
  void ConstraintsOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> g) override;
  const SparsityPattern& JacobianStructure() const noexcept override { return jacobian_; }
  void JacobianValues(std::span<const double> x, std::span<double> values) override;
  // The pattern is row by row: the rows' entries in turn, only theirs computed.
  void JacobianValuesOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> values) override;
  std::string VariableName(int i) const override;

  const SwayProblemOptions& options() const noexcept { return options_; }
  int num_amplitudes() const noexcept { return n_amp_; }
  int phase_index() const noexcept { return phase_var_; }    // -1 when fixed
  int margin_index() const noexcept { return margin_var_; }  // -1 unless max-margin
  int offset_index() const noexcept { return offset_var_; }  // the first c_k; -1 without the sagittal balance
  int num_offsets() const noexcept { return n_off_; }
  const std::vector<RowInfo>& rows() const noexcept { return rows_; }

  // The sway a point stands for.
  runtime::SwayParameters SwayAt(std::span<const double> x) const;
  // The body offset a point stands for (empty without the sagittal balance).
  runtime::OffsetSpline OffsetAt(std::span<const double> x) const;
  // Per sample: the smallest of its polygon rows' h(x), the ZMP's margin as
  // the constraints see it [m] (lateral: the lateral margin; full: the 2-D
  // margin where the ZMP is inside, a lower bound on it outside).
  void SampleMargins(std::span<const double> x, std::span<double> margin);
  // The smallest of SampleMargins over the gait, the same number; remembered
  // for every point the problem analysed (a solver's iterates are among
  // them), so a solve's history costs no analysis.
  double SmallestMargin(std::span<const double> x);
  // Rows to start a working set with (working_set.h): for each row kind (and
  // joint), the rows whose slack (distance to the nearer bound) is a local
  // minimum over time at x. The active rows at an optimum are among such
  // minima. With the body offset, every polygon row: the offset moves the ZMP
  // wherever a row is left out (on the default walk a first round without
  // them ended 0.2 m outside the feet, and the rounds after it at no sway).
  std::vector<int> CandidateRows(std::span<const double> x);

 private:
  void Update(std::span<const double> x);
  // Row r's value at the point Update was last given (its torques evaluated).
  double RowConstraint(int r, double margin) const;
  // Row r's Jacobian entries at the point Update and UpdateOffsetJacobian were
  // last given (its torques' derivatives evaluated).
  void RowJacobian(int r, double* values) const;
  // The torques of the torque rows' samples among rows at the analysed point,
  // and with derivatives also their derivatives along the samples' variables.
  void UpdateTorques(std::span<const int> rows, bool derivatives);
  double SmallestRowValue() const;  // the smallest polygon row's h at the analysed point
  // The offset coefficients' effect on every sample (OffsetEffect).
  void UpdateOffsetJacobian(std::span<const double> x);
  // h of a polygon row and its derivative along the sample's j-th parameter.
  double RowValue(const runtime::SwaySample& s, RowKind kind) const;
  double RowDerivative(const runtime::SwaySample& s, RowKind kind, int j) const;
  // A polygon row's derivative for a change dp of the ZMP and dS of the soles.
  double PolygonDerivative(const runtime::SwaySample& s, RowKind kind, const runtime::Vec2& dp,
                           const std::array<runtime::Vec2, 2>& dS) const;
  bool DependsOnOffset(RowKind kind) const noexcept;
  // The body offset's part of the objective; adds its gradient unless empty.
  double OffsetCost(std::span<const double> x, std::span<double> gradient) const;
  int VariableOf(int param) const noexcept;  // sensitivity parameter -> variable, -1 if fixed

  const runtime::GaitPlan* plan_;
  SwayProblemOptions options_;
  int n_amp_ = 1, n_vars_ = 0, phase_var_ = -1, margin_var_ = -1;
  double th2_lower_ = 0, th2_upper_ = 0;
  std::vector<RowInfo> rows_;
  std::vector<int> row_begin_;  // per row: its first Jacobian entry
  SparsityPattern jacobian_;
  runtime::SensitivityWorkspace ws_;
  runtime::SwayParameters sway_;
  std::vector<double> x0_, cached_x_;
  // SmallestMargin's memory: the points analysed and their smallest margin.
  std::vector<std::pair<std::vector<double>, double>> smallest_;

  // The sagittal balance.
  int offset_var_ = -1, n_off_ = 0;
  double offset_scale_ = 1.0;  // l3 + l4 [m]
  std::unique_ptr<runtime::GaitPlan> moved_;  // the plan with the body offset; plan_ is the start's
  runtime::OffsetSpline offset_;
  std::vector<runtime::JointOffsetJacobian> dq_db_;
  std::vector<runtime::OffsetSpline::Basis> basis_;  // per sample
  std::vector<std::array<double, 12>> pitch_state_;  // per sample: the pitch joints' q, then qd
  std::vector<int> support_lo_, support_hi_;          // per coefficient: the samples its basis reaches
  std::vector<int> coef_lo_, coef_hi_;                // per sample: the coefficients within kOffsetWindow
  std::vector<runtime::NaturalSplineGrid> offset_grids_;  // per coefficient: the samples it reaches, for the joint rates
  std::vector<int> effect_begin_;                     // per sample: its first OffsetEffect
  // What c_(coef_lo + e) does to a sample: the ZMP and soles (StateGradient's
  // rows) and the whole state (the pitch rows read their joints' q and qd,
  // the torque rows all of it).
  struct OffsetEffect {
    std::array<double, 6> d_polygon{};
    runtime::TorqueSensitivity::State d_state{};  // every joint's q, qd, qdd
  };
  std::vector<OffsetEffect> effect_;
  std::vector<double> effect_x_;  // the point effect_ is for

  // The torque rows: per sample, at the analysed point, the torques (when
  // torque_ready_) and their derivatives along the row's variables in its
  // Jacobian order (when torque_jacobian_ready_), q order each.
  std::vector<int> torque_joints_;  // the joints with an effort
  runtime::TorqueSensitivity torque_kernels_;
  std::vector<std::array<double, runtime::kJointCount>> torque_;
  std::vector<std::vector<std::array<double, runtime::kJointCount>>> torque_jacobian_;
  std::vector<char> torque_ready_, torque_jacobian_ready_;
  struct TorqueQuery {
    int sample = 0, column = -1, query = 0;  // column -1: the value only
  };
  std::vector<TorqueQuery> torque_queued_;
  std::vector<int> all_rows_;  // 0 .. num_constraints() - 1
};

}  // namespace bipedgen::optimize
