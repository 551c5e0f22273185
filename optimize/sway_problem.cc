#include <bipedgen/optimize/sway_problem.h>

#include <fmt/format.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <map>

#include <bipedgen/model/input_error.h>
#include <bipedgen/model/paper_parameters.h>
#include <bipedgen/runtime/smoothing_spline.h>

namespace bipedgen::optimize {
namespace {

using runtime::SwaySample;
using runtime::Vec2;

bool IsPolygonRow(RowKind k) noexcept {
  return k != RowKind::kRollLimit && k != RowKind::kSpeedLimit && k != RowKind::kJointLimit &&
         k != RowKind::kJointSpeed && k != RowKind::kJointTorque;
}
bool IsJointRow(RowKind k) noexcept { return k == RowKind::kJointLimit || k == RowKind::kJointSpeed; }

// The joints the body offset moves most, whose limits and speeds get rows: hip
// pitch, knee and ankle pitch of both legs (q indices).
constexpr std::array<int, 6> kPitchJoints = {2, 3, 4, 8, 9, 10};

// A torque row starts a working set (CandidateRows) when its slack is a local
// minimum within this share of the effort; the rounds add any other it violates.
constexpr double kTorqueCandidateShare = 0.1;

int PitchSlot(int joint) noexcept {
  return static_cast<int>(std::find(kPitchJoints.begin(), kPitchJoints.end(), joint) - kPitchJoints.begin());
}

double Dot(const Vec2& a, const Vec2& b) noexcept { return a.x * b.x + a.y * b.y; }

// The support foot with the smallest (lowest = true) or largest coordinate
// along x (axis 0) or y (axis 1). Single support: the standing foot.
int ExtremeFoot(const SwaySample& s, int axis, bool lowest) noexcept {
  if (!(s.left && s.right)) return s.left ? 0 : 1;
  const double a = axis == 0 ? s.sole[0].x : s.sole[0].y, b = axis == 0 ? s.sole[1].x : s.sole[1].y;
  return (lowest ? a <= b : a >= b) ? 0 : 1;
}


}  // namespace

double MaxSwayAmplitude(const runtime::GaitPlan& plan) noexcept {
  const double lo = std::max(plan.hip_roll_lower, -plan.ankle_roll_upper);
  const double hi = std::min(plan.hip_roll_upper, -plan.ankle_roll_lower);
  return std::max(std::abs(lo), std::abs(hi));
}

SwayProblem::SwayProblem(const runtime::GaitPlan& plan, SwayProblemOptions options)
    : plan_(&plan), options_(std::move(options)), ws_(plan, options_.offset_spacing > 0.0), torque_kernels_(plan.biped) {
  const SwayProblemOptions& o = options_;
  const int events = plan.sway.num_events();
  n_amp_ = o.per_step ? events : 1;
  const std::size_t n_start = o.start_amplitude.size();
  if (n_start != 1 && !(o.per_step && n_start == static_cast<std::size_t>(events)))
    throw InputError({.what = "wrong number of start amplitudes",
                      .where = "sway problem",
                      .expected = o.per_step ? fmt::format("1 or {} (one per double-support event)", events) : "1",
                      .got = fmt::format("{}", n_start),
                      .hint = "give one start amplitude; it is copied to every event"});
  for (double a : o.start_amplitude)
    if (!(a >= 0.0) || !std::isfinite(a))
      throw InputError({.what = "invalid start amplitude",
                        .where = "sway problem",
                        .expected = "a finite amplitude >= 0 rad (the phase covers the sign)",
                        .got = fmt::format("{}", a),
                        .hint = "use 0.1"});
  if (!(o.phase_lower <= o.start_phase && o.start_phase <= o.phase_upper))
    throw InputError({.what = "start phase outside the phase bounds",
                      .where = "sway problem",
                      .expected = fmt::format("within [{:.4f}, {:.4f}] rad", o.phase_lower, o.phase_upper),
                      .got = fmt::format("{:.4f} rad", o.start_phase),
                      .hint = "give the phase modulo 2 pi, in [-pi, pi]"});
  if (!(o.required_margin >= 0.0) || !std::isfinite(o.required_margin))
    throw InputError({.what = "invalid required margin",
                      .where = "sway problem",
                      .expected = "a finite margin >= 0 m",
                      .got = fmt::format("{}", o.required_margin),
                      .hint = "use 0.005 (5 mm)"});

  n_vars_ = n_amp_;
  if (!o.fix_phase) phase_var_ = n_vars_++;
  if (o.offset_spacing > 0.0) {
    if (plan.floor != runtime::Floor::kFlat || o.polygon != SupportPolygon::kFull)
      throw InputError({.what = "the sagittal balance needs the flat floor and the full polygon",
                        .where = "sway problem",
                        .expected = "a plan on the flat floor, the full support polygon",
                        .got = fmt::format("the {} floor, the {} polygon",
                                           plan.floor == runtime::Floor::kFlat ? "flat" : "recorded",
                                           o.polygon == SupportPolygon::kFull ? "full" : "lateral"),
                        .hint = "use --balance 2d with --floor flat, or --balance lateral"});
    if (!(plan.offset_room > 0.0))
      throw InputError({.what = "the plan leaves the body no room to move",
                        .where = "sway problem",
                        .expected = "a plan made with offset_room > 0 (the legs lowered to reach)",
                        .got = fmt::format("offset_room {} m", plan.offset_room),
                        .hint = "plan the gait with PlanOptions::offset_room, as optimize --balance 2d does"});
    if (!(o.offset_weight >= 0.0) || !std::isfinite(o.offset_weight))
      throw InputError({.what = "invalid body offset weight",
                        .where = "sway problem",
                        .expected = "a finite weight >= 0",
                        .got = fmt::format("{}", o.offset_weight),
                        .hint = "use 0.01"});
    offset_ = runtime::ZeroBodyOffset(plan, o.offset_spacing);
    n_off_ = offset_.size();
    if (!o.start_offset.empty() && static_cast<int>(o.start_offset.size()) != n_off_)
      throw InputError({.what = "wrong number of start offsets",
                        .where = "sway problem",
                        .expected = fmt::format("{} (one per knot coefficient)", n_off_),
                        .got = fmt::format("{}", o.start_offset.size()),
                        .hint = "start from no offset"});
    offset_var_ = n_vars_;
    n_vars_ += n_off_;
    offset_scale_ = plan.biped.leg_length[0];
    moved_ = std::make_unique<runtime::GaitPlan>(plan);
    const int n = static_cast<int>(plan.t.size());
    basis_.resize(n);
    for (int i = 0; i < n; ++i) basis_[i] = offset_.BasisAt(plan.t[i]);
    support_lo_.assign(n_off_, n);
    support_hi_.assign(n_off_, -1);
    for (int i = 0; i < n; ++i)
      for (int e = 0; e < 4; ++e) {
        const int m = basis_[i].first + e;
        support_lo_[m] = std::min(support_lo_[m], i), support_hi_[m] = std::max(support_hi_[m], i);
      }
    coef_lo_.assign(n, n_off_);
    coef_hi_.assign(n, -1);
    for (int m = 0; m < n_off_; ++m) {
      if (support_hi_[m] < 0) continue;  // a basis function no sample sees
      for (int i = std::max(0, support_lo_[m] - kOffsetWindow); i <= std::min(n - 1, support_hi_[m] + kOffsetWindow);
           ++i)
        coef_lo_[i] = std::min(coef_lo_[i], m), coef_hi_[i] = std::max(coef_hi_[i], m);
    }
    offset_grids_.resize(n_off_);
    for (int m = 0; m < n_off_; ++m) {
      if (support_hi_[m] < 0) continue;
      const int a = std::max(0, support_lo_[m] - kOffsetWindow), b = std::min(n - 1, support_hi_[m] + kOffsetWindow);
      offset_grids_[m] = runtime::NaturalSplineGrid(std::span<const double>(plan.t.data() + a, b - a + 1));
    }
    effect_begin_.resize(n + 1);
    effect_begin_[0] = 0;
    for (int i = 0; i < n; ++i) effect_begin_[i + 1] = effect_begin_[i] + std::max(0, coef_hi_[i] - coef_lo_[i] + 1);
    effect_.resize(effect_begin_[n]);
    pitch_state_.resize(n);
    for (int j = 0; j < runtime::kJointCount; ++j)
      if (plan.joint_effort[j] > 0.0) torque_joints_.push_back(j);
    torque_.resize(n);
    torque_jacobian_.resize(n);
    torque_ready_.assign(n, 0);
    torque_jacobian_ready_.assign(n, 0);
  }
  if (o.objective == SwayObjective::kMaxMargin) margin_var_ = n_vars_++;
  th2_lower_ = std::max(plan.hip_roll_lower, -plan.ankle_roll_upper);
  th2_upper_ = std::min(plan.hip_roll_upper, -plan.ankle_roll_lower);

  // Which parameters a sample depends on is a matter of its time only, so the
  // structure found at the start holds everywhere.
  std::vector<double> x0(n_vars_, 0.0);
  for (int k = 0; k < n_amp_; ++k) x0[k] = o.start_amplitude[n_start == 1 ? 0 : k];
  if (phase_var_ >= 0) x0[phase_var_] = o.start_phase;
  for (int k = 0; k < n_off_; ++k) x0[offset_var_ + k] = o.start_offset.empty() ? 0.0 : o.start_offset[k];
  Update(x0);
  for (std::size_t i = 0; i < ws_.samples.size(); ++i) {
    const SwaySample& s = ws_.samples[i];
    std::vector<RowKind> kinds = {RowKind::kLateralLow, RowKind::kLateralHigh};
    if (o.polygon == SupportPolygon::kFull) {
      kinds.push_back(RowKind::kSagittalLow);
      kinds.push_back(RowKind::kSagittalHigh);
      if (s.left && s.right) {
        kinds.push_back(RowKind::kDiagonalPlus);
        kinds.push_back(RowKind::kDiagonalMinus);
      }
    }
    kinds.push_back(RowKind::kRollLimit);
    kinds.push_back(RowKind::kSpeedLimit);
    std::vector<RowInfo> sample_rows;
    for (RowKind kind : kinds) sample_rows.push_back({static_cast<int>(i), kind});
    if (n_off_ > 0) {
      for (RowKind kind : {RowKind::kJointLimit, RowKind::kJointSpeed})
        for (int jj = 0; jj < static_cast<int>(kPitchJoints.size()); ++jj)
          sample_rows.push_back({static_cast<int>(i), kind, kPitchJoints[jj]});
      for (const int j : torque_joints_) sample_rows.push_back({static_cast<int>(i), RowKind::kJointTorque, j});
    }
    for (const RowInfo& info : sample_rows) {
      const RowKind kind = info.kind;
      const int row = static_cast<int>(rows_.size());
      rows_.push_back(info);
      row_begin_.push_back(jacobian_.size());
      if (!IsJointRow(kind))
        for (int j = 0; j < s.n_nonzero; ++j)
          if (const int col = VariableOf(s.param[j]); col >= 0) {
            jacobian_.rows.push_back(row);
            jacobian_.cols.push_back(col);
          }
      if (DependsOnOffset(kind))
        for (int m = coef_lo_[i]; m <= coef_hi_[i]; ++m) {
          jacobian_.rows.push_back(row);
          jacobian_.cols.push_back(offset_var_ + m);
        }
      if (margin_var_ >= 0 && IsPolygonRow(kind)) {
        jacobian_.rows.push_back(row);
        jacobian_.cols.push_back(margin_var_);
      }
    }
  }
  row_begin_.push_back(jacobian_.size());
  all_rows_.resize(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) all_rows_[r] = static_cast<int>(r);

  // The epigraph starts feasible: m at the smallest margin of the start.
  if (margin_var_ >= 0) {
    std::vector<double> margins(ws_.samples.size());
    SampleMargins(x0, margins);
    x0[margin_var_] = *std::min_element(margins.begin(), margins.end());
  }
  x0_ = x0;
}

bool SwayProblem::DependsOnOffset(RowKind kind) const noexcept {
  return n_off_ > 0 && (IsPolygonRow(kind) || IsJointRow(kind) || kind == RowKind::kJointTorque);
}

int SwayProblem::VariableOf(int param) const noexcept {
  if (param < n_amp_) return param;
  return param == n_amp_ ? phase_var_ : -1;
}

void SwayProblem::VariableBounds(std::span<double> lower, std::span<double> upper) const {
  // A >= 0: the phase's full turn covers the sign. The roll rows bound |A|
  // more tightly; this only keeps the solver in a sensible range.
  const double a_max = MaxSwayAmplitude(*plan_);
  for (int k = 0; k < n_amp_; ++k) lower[k] = 0.0, upper[k] = a_max;
  if (phase_var_ >= 0) lower[phase_var_] = options_.phase_lower, upper[phase_var_] = options_.phase_upper;
  for (int k = 0; k < n_off_; ++k) lower[offset_var_ + k] = -plan_->offset_room, upper[offset_var_ + k] = plan_->offset_room;
  if (margin_var_ >= 0) lower[margin_var_] = -kInfinity, upper[margin_var_] = kInfinity;
}

void SwayProblem::ConstraintBounds(std::span<double> lower, std::span<double> upper) const {
  const double polygon_lower = margin_var_ >= 0 ? 0.0 : options_.required_margin;
  // No drive limit in the robot file: no speed row bound.
  const double v = plan_->drive_speed_limit > 0.0 ? plan_->drive_speed_limit : kInfinity;
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    switch (rows_[r].kind) {
      case RowKind::kRollLimit:
        lower[r] = th2_lower_, upper[r] = th2_upper_;
        break;
      case RowKind::kSpeedLimit:
        lower[r] = -v, upper[r] = v;
        break;
      case RowKind::kJointSpeed:
        lower[r] = -runtime::kSampledSpeedShare * v, upper[r] = runtime::kSampledSpeedShare * v;
        break;
      case RowKind::kJointLimit: {
        const int j = rows_[r].joint;
        lower[r] = plan_->joint_lower[j], upper[r] = plan_->joint_upper[j];
        if (j % model::kJointsPerLeg == static_cast<int>(model::JointRole::kKnee))
          lower[r] = std::max(lower[r], runtime::kFlatFloorMinKnee);
        break;
      }
      case RowKind::kJointTorque:
        lower[r] = -plan_->joint_effort[rows_[r].joint], upper[r] = plan_->joint_effort[rows_[r].joint];
        break;
      default:
        lower[r] = polygon_lower, upper[r] = kInfinity;
    }
  }
}

void SwayProblem::InitialPoint(std::span<double> x) const { std::copy(x0_.begin(), x0_.end(), x.begin()); }

// The body offset's cost: wc sum c_k^2 (its size) plus ws h sum_j bdd_j^2,
// bdd_j = (c_j - 2 c_j+1 + c_j+2) / h^2 the offset's acceleration at the knots
// (a quadrature of the integral of bdd^2): the ZMP follows the body's
// acceleration, and a servoed robot does not follow a ZMP that races from
// heel to toe.
double SwayProblem::OffsetCost(std::span<const double> x, std::span<double> gradient) const {
  if (n_off_ == 0) return 0.0;
  const double wc = margin_var_ >= 0 ? options_.offset_weight : 1.0 / (offset_scale_ * offset_scale_);
  const double h = offset_.spacing(), ws = options_.offset_smoothing * h / (h * h * h * h);
  const double* c = x.data() + offset_var_;
  double* g = gradient.empty() ? nullptr : gradient.data() + offset_var_;
  double f = 0.0;
  for (int k = 0; k < n_off_; ++k) {
    f += wc * c[k] * c[k];
    if (g) g[k] += 2.0 * wc * c[k];
  }
  for (int j = 0; j + 2 < n_off_; ++j) {
    const double d = c[j] - 2.0 * c[j + 1] + c[j + 2];
    f += ws * d * d;
    if (g) g[j] += 2.0 * ws * d, g[j + 1] -= 4.0 * ws * d, g[j + 2] += 2.0 * ws * d;
  }
  return f;
}

double SwayProblem::Objective(std::span<const double> x) {
  if (margin_var_ >= 0) return n_off_ > 0 ? -x[margin_var_] + OffsetCost(x, {}) : -x[margin_var_];
  double f = 0.0;
  for (int k = 0; k < n_amp_; ++k) f += x[k] * x[k];
  return n_off_ > 0 ? f + OffsetCost(x, {}) : f;
}

void SwayProblem::ObjectiveGradient(std::span<const double> x, std::span<double> gradient) {
  std::fill(gradient.begin(), gradient.end(), 0.0);
  OffsetCost(x, gradient);
  if (margin_var_ >= 0) {
    gradient[margin_var_] = -1.0;
    return;
  }
  for (int k = 0; k < n_amp_; ++k) gradient[k] = 2.0 * x[k];
}

void SwayProblem::Constraints(std::span<const double> x, std::span<double> g) { ConstraintsOfRows(x, all_rows_, g); }

void SwayProblem::ConstraintsOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> g) {
  Update(x);
  UpdateTorques(rows, false);
  const double m = margin_var_ >= 0 ? x[margin_var_] : 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) g[k] = RowConstraint(rows[k], m);
}

double SwayProblem::RowConstraint(int r, double margin) const {
  const RowInfo& info = rows_[r];
  const SwaySample& s = ws_.samples[info.sample];
  switch (info.kind) {
    case RowKind::kRollLimit: return s.th2;
    case RowKind::kSpeedLimit: return s.th2d;
    case RowKind::kJointLimit: return pitch_state_[info.sample][PitchSlot(info.joint)];
    case RowKind::kJointSpeed: return pitch_state_[info.sample][6 + PitchSlot(info.joint)];
    case RowKind::kJointTorque: return torque_[info.sample][info.joint];
    default: return RowValue(s, info.kind) - margin;
  }
}

void SwayProblem::JacobianValues(std::span<const double> x, std::span<double> values) {
  JacobianValuesOfRows(x, all_rows_, values);  // the pattern is row by row
}

void SwayProblem::JacobianValuesOfRows(std::span<const double> x, std::span<const int> rows, std::span<double> values) {
  Update(x);
  UpdateOffsetJacobian(x);
  UpdateTorques(rows, true);
  double* v = values.data();
  for (const int r : rows) {
    RowJacobian(r, v);
    v += row_begin_[r + 1] - row_begin_[r];
  }
}

void SwayProblem::RowJacobian(int r, double* values) const {
  const int i = rows_[r].sample;
  const SwaySample& s = ws_.samples[i];
  const RowKind kind = rows_[r].kind;
  if (kind == RowKind::kJointTorque) {
    const auto& columns = torque_jacobian_[i];
    assert(static_cast<int>(columns.size()) == row_begin_[r + 1] - row_begin_[r]);
    for (std::size_t c = 0; c < columns.size(); ++c) values[c] = columns[c][rows_[r].joint];
    return;
  }
  int k = 0;
  for (int j = 0; j < s.n_nonzero && !IsJointRow(kind); ++j) {
    if (VariableOf(s.param[j]) < 0) continue;
    assert(jacobian_.cols[row_begin_[r] + k] == VariableOf(s.param[j]));
    switch (kind) {
      case RowKind::kRollLimit: values[k++] = s.d_th2[j]; break;
      case RowKind::kSpeedLimit: values[k++] = s.d_th2d[j]; break;
      default: values[k++] = RowDerivative(s, kind, j);
    }
  }
  if (DependsOnOffset(kind))
    for (int m = coef_lo_[i]; m <= coef_hi_[i]; ++m) {
      const OffsetEffect& e = effect_[effect_begin_[i] + m - coef_lo_[i]];
      const auto& d = e.d_polygon;
      switch (kind) {
        case RowKind::kJointLimit: values[k++] = e.d_state[rows_[r].joint]; break;
        case RowKind::kJointSpeed: values[k++] = e.d_state[runtime::kJointCount + rows_[r].joint]; break;
        default: values[k++] = PolygonDerivative(s, kind, {d[0], d[1]}, {Vec2{d[2], d[3]}, Vec2{d[4], d[5]}});
      }
    }
  if (margin_var_ >= 0 && IsPolygonRow(kind)) values[k++] = -1.0;
  assert(k == row_begin_[r + 1] - row_begin_[r]);
}

std::string SwayProblem::VariableName(int i) const {
  if (i < n_amp_) return n_amp_ == 1 ? "amplitude" : fmt::format("amplitude[{}]", i);
  if (offset_var_ >= 0 && i >= offset_var_ && i < offset_var_ + n_off_) return fmt::format("offset[{}]", i - offset_var_);
  if (i == phase_var_) return "phase";
  if (i == margin_var_) return "margin";
  return Nlp::VariableName(i);
}

runtime::SwayParameters SwayProblem::SwayAt(std::span<const double> x) const {
  runtime::SwayParameters p;
  p.amplitude.assign(x.begin(), x.begin() + n_amp_);
  p.phase = phase_var_ >= 0 ? x[phase_var_] : options_.start_phase;
  return p;
}

runtime::OffsetSpline SwayProblem::OffsetAt(std::span<const double> x) const {
  runtime::OffsetSpline b = offset_;
  if (n_off_ > 0) b.SetCoefficients(x.subspan(offset_var_, n_off_));
  return b;
}

void SwayProblem::SampleMargins(std::span<const double> x, std::span<double> margin) {
  Update(x);
  std::fill(margin.begin(), margin.end(), kInfinity);
  for (const RowInfo& r : rows_)
    if (IsPolygonRow(r.kind)) margin[r.sample] = std::min(margin[r.sample], RowValue(ws_.samples[r.sample], r.kind));
}

double SwayProblem::SmallestRowValue() const {
  double smallest = kInfinity;
  for (const RowInfo& r : rows_)
    if (IsPolygonRow(r.kind)) smallest = std::min(smallest, RowValue(ws_.samples[r.sample], r.kind));
  return smallest;
}

double SwayProblem::SmallestMargin(std::span<const double> x) {
  for (const auto& [point, smallest] : smallest_)
    if (point.size() == x.size() && std::equal(x.begin(), x.end(), point.begin())) return smallest;
  Update(x);
  return SmallestRowValue();
}

std::vector<int> SwayProblem::CandidateRows(std::span<const double> x) {
  const int m = num_constraints();
  std::vector<double> g(m), lo(m), hi(m);
  Constraints(x, g);
  ConstraintBounds(lo, hi);
  std::vector<double> slack(m);
  for (int r = 0; r < m; ++r) slack[r] = std::min(g[r] - lo[r], hi[r] - g[r]);
  // Rows of one kind (and joint), in time order (rows_ is ordered by sample).
  std::map<std::pair<int, int>, std::vector<int>> by_kind;
  for (int r = 0; r < m; ++r) by_kind[{static_cast<int>(rows_[r].kind), rows_[r].joint}].push_back(r);
  std::vector<int> out;
  // The body offset moves the ZMP anywhere a row is left out: every polygon
  // row is a candidate (see sway_optimizer.cc).
  if (n_off_ > 0)
    for (int r = 0; r < m; ++r)
      if (IsPolygonRow(rows_[r].kind)) out.push_back(r);
  for (const auto& [kind, rs] : by_kind) {
    const int n = static_cast<int>(rs.size());
    // A torque row's Jacobian costs kernel calls: only those near the effort.
    const bool torque = kind.first == static_cast<int>(RowKind::kJointTorque);
    for (int j = 0; j < n; ++j) {
      const double s = slack[rs[j]];
      if (torque && s > kTorqueCandidateShare * plan_->joint_effort[kind.second]) continue;
      if ((j == 0 || s <= slack[rs[j - 1]]) && (j == n - 1 || s <= slack[rs[j + 1]])) out.push_back(rs[j]);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void SwayProblem::Update(std::span<const double> x) {
  if (cached_x_.size() == x.size() && std::equal(x.begin(), x.end(), cached_x_.begin())) return;
  cached_x_.assign(x.begin(), x.end());
  std::fill(torque_ready_.begin(), torque_ready_.end(), 0);
  std::fill(torque_jacobian_ready_.begin(), torque_jacobian_ready_.end(), 0);
  sway_.amplitude.resize(n_amp_);
  std::copy(x.begin(), x.begin() + n_amp_, sway_.amplitude.begin());
  sway_.phase = phase_var_ >= 0 ? x[phase_var_] : options_.start_phase;
  if (n_off_ == 0) {
    runtime::AnalyzeSensitivity(*plan_, sway_, options_.form, ws_);
    if (!rows_.empty()) smallest_.emplace_back(cached_x_, SmallestRowValue());
    return;
  }
  try {
    offset_.SetCoefficients(x.subspan(offset_var_, n_off_));
    runtime::SetBodyOffset(*moved_, offset_, &dq_db_);
  } catch (...) {
    cached_x_.clear();  // a foot out of reach: nothing valid is cached
    throw;
  }
  runtime::AnalyzeSensitivity(*moved_, sway_, options_.form, ws_);
  // The pitch joints' state as the analysis evaluated it (the sway moves the roll joints only).
  for (std::size_t i = 0; i < plan_->t.size(); ++i) {
    const auto& state = ws_.state[i];
    for (std::size_t jj = 0; jj < kPitchJoints.size(); ++jj)
      pitch_state_[i][jj] = state[kPitchJoints[jj]], pitch_state_[i][6 + jj] = state[runtime::kJointCount + kPitchJoints[jj]];
  }
  if (!rows_.empty()) smallest_.emplace_back(cached_x_, SmallestRowValue());
}

// One kernel call per torque-row sample not yet evaluated at this point, and
// with derivatives one per variable of its rows, in their Jacobian order:
// the sway's parameters move the roll joints (AddSway), the offset's
// coefficients every joint (OffsetEffect::d_state).
void SwayProblem::UpdateTorques(std::span<const int> rows, bool derivatives) {
  if (torque_joints_.empty()) return;
  constexpr int kJ = runtime::kJointCount;
  torque_kernels_.Clear();
  torque_queued_.clear();
  for (const int r : rows) {
    if (rows_[r].kind != RowKind::kJointTorque) continue;
    const int i = rows_[r].sample;
    const bool value = !torque_ready_[i], jacobian = derivatives && !torque_jacobian_ready_[i];
    if (!value && !jacobian) continue;
    const SwaySample& s = ws_.samples[i];
    const model::Side support = plan_->phases.samples[i].support;
    const bool both = s.left && s.right;
    torque_ready_[i] = 1;
    if (!jacobian) {
      torque_queued_.push_back({i, -1, torque_kernels_.Add(ws_.state[i], support, both, nullptr)});
      continue;
    }
    torque_jacobian_ready_[i] = 1;
    int column = 0;
    runtime::TorqueSensitivity::State d;
    for (int j = 0; j < s.n_nonzero; ++j) {
      if (VariableOf(s.param[j]) < 0) continue;
      d.fill(0.0);
      runtime::AddSway(*plan_, {s.d_th2[j], s.d_th2d[j], s.d_th2dd[j]}, d.data(), d.data() + kJ, d.data() + 2 * kJ);
      torque_queued_.push_back({i, column++, torque_kernels_.Add(ws_.state[i], support, both, &d)});
    }
    for (int m = coef_lo_[i]; m <= coef_hi_[i]; ++m)
      torque_queued_.push_back({i, column++, torque_kernels_.Add(ws_.state[i], support, both,
                                                                 &effect_[effect_begin_[i] + m - coef_lo_[i]].d_state)});
    torque_jacobian_[i].resize(column);
    if (column == 0) torque_queued_.push_back({i, -1, torque_kernels_.Add(ws_.state[i], support, both, nullptr)});
  }
  if (torque_queued_.empty()) return;
  torque_kernels_.Evaluate();
  for (const TorqueQuery& q : torque_queued_)
    for (int j = 0; j < kJ; ++j) {
      torque_[q.sample][j] = torque_kernels_.Torque(q.query, j);
      if (q.column >= 0) torque_jacobian_[q.sample][q.column][j] = torque_kernels_.Derivative(q.query, j);
    }
}

// Coefficient m moves the body by B_m(t_i) at sample i, so the joints the IK
// sets by dq_db_[i] B_m(t_i) there; the joint splines (natural, through the
// samples) carry that to the rates of the samples around, and the state
// gradient to the ZMP and the soles. Ankle pitch and roll follow the
// identities th5 = -th3 - th4, th6 = -th2 the plan's splines keep.
void SwayProblem::UpdateOffsetJacobian(std::span<const double> x) {
  if (n_off_ == 0) return;
  if (effect_x_.size() == x.size() && std::equal(x.begin(), x.end(), effect_x_.begin())) return;
  effect_x_.assign(x.begin(), x.end());
  using model::JointRole;
  using model::Side;
  constexpr int kJ = runtime::kJointCount;
  const int n = static_cast<int>(plan_->t.size());
  std::vector<double> y, yd, ydd;
  std::vector<std::array<double, 3 * kJ>> dstate;
  for (int m = 0; m < n_off_; ++m) {
    if (support_hi_[m] < 0) continue;
    const int a = std::max(0, support_lo_[m] - kOffsetWindow), b = std::min(n - 1, support_hi_[m] + kOffsetWindow);
    const int len = b - a + 1;
    y.assign(len, 0.0), yd.resize(len), ydd.resize(len);
    dstate.assign(len, {});
    for (const Side side : {Side::kLeft, Side::kRight})
      for (const JointRole role : {JointRole::kHipYaw, JointRole::kHipRoll, JointRole::kHipPitch, JointRole::kKnee}) {
        const int j = runtime::JointIndex(side, role);
        for (int i = a; i <= b; ++i) {
          const runtime::OffsetSpline::Basis& B = basis_[i];
          const int e = m - B.first;
          y[i - a] = e >= 0 && e < 4 ? dq_db_[i](j, 0) * B.w[e] : 0.0;
        }
        offset_grids_[m].Rates(y, yd, ydd);
        for (int i = 0; i < len; ++i) dstate[i][j] = y[i], dstate[i][kJ + j] = yd[i], dstate[i][2 * kJ + j] = ydd[i];
      }
    for (int i = 0; i < len; ++i)
      for (const Side side : {Side::kLeft, Side::kRight})
        for (int level = 0; level < 3; ++level) {
          double* d = dstate[i].data() + level * kJ;
          d[runtime::JointIndex(side, JointRole::kAnklePitch)] =
              -d[runtime::JointIndex(side, JointRole::kHipPitch)] - d[runtime::JointIndex(side, JointRole::kKnee)];
          d[runtime::JointIndex(side, JointRole::kAnkleRoll)] = -d[runtime::JointIndex(side, JointRole::kHipRoll)];
        }
    for (int i = a; i <= b; ++i)
      if (m >= coef_lo_[i] && m <= coef_hi_[i]) effect_[effect_begin_[i] + m - coef_lo_[i]].d_state = dstate[i - a];
  }
  // The polygon's change: the state gradient (6 x 36, column-major) times
  // each effect's state change, column by column.
  for (int i = 0; i < n; ++i) {
    const double* g = ws_.state_gradient[i].data();
    for (int e = effect_begin_[i]; e < effect_begin_[i + 1]; ++e) {
      OffsetEffect& effect = effect_[e];
      std::array<double, 6> dp{};
      for (int k = 0; k < 3 * kJ; ++k)
        for (int r = 0; r < 6; ++r) dp[r] += g[6 * k + r] * effect.d_state[k];
      effect.d_polygon = dp;
    }
  }
}

// The hull of the two soles (full polygon, double support) has two edges
// parallel to d = S_L - S_R, with outward normals +-u, u = (-d_y, d_x)/|d|.
// Its support value along nu is nu.S + (L/2)|nu_x| + (W/2)|nu_y| (the same for
// both soles, nu being normal to d): h = nu.(S_R + c - p), c = (L/2 sgn nu_x, W/2 sgn nu_y).
namespace {

struct Diagonal {
  Vec2 nu, c;
  double norm = 0;
  double sign = 1;
};

Diagonal DiagonalOf(const SwaySample& s, RowKind kind, double length, double width) noexcept {
  Diagonal d;
  const Vec2 dv{s.sole[0].x - s.sole[1].x, s.sole[0].y - s.sole[1].y};
  d.norm = std::hypot(dv.x, dv.y);
  d.sign = kind == RowKind::kDiagonalPlus ? 1.0 : -1.0;
  d.nu = {-d.sign * dv.y / d.norm, d.sign * dv.x / d.norm};
  d.c = {0.5 * length * (d.nu.x >= 0 ? 1.0 : -1.0), 0.5 * width * (d.nu.y >= 0 ? 1.0 : -1.0)};
  return d;
}

}  // namespace

double SwayProblem::RowValue(const SwaySample& s, RowKind kind) const {
  const double L = plan_->biped.sole.length, W = plan_->biped.sole.width;
  switch (kind) {
    case RowKind::kLateralLow: return s.zmp.y - (s.sole[ExtremeFoot(s, 1, true)].y - 0.5 * W);
    case RowKind::kLateralHigh: return s.sole[ExtremeFoot(s, 1, false)].y + 0.5 * W - s.zmp.y;
    case RowKind::kSagittalLow: return s.zmp.x - (s.sole[ExtremeFoot(s, 0, true)].x - 0.5 * L);
    case RowKind::kSagittalHigh: return s.sole[ExtremeFoot(s, 0, false)].x + 0.5 * L - s.zmp.x;
    case RowKind::kDiagonalPlus:
    case RowKind::kDiagonalMinus: {
      const Diagonal d = DiagonalOf(s, kind, L, W);
      return Dot(d.nu, {s.sole[1].x + d.c.x - s.zmp.x, s.sole[1].y + d.c.y - s.zmp.y});
    }
    default: return 0.0;  // not a polygon row
  }
}

double SwayProblem::RowDerivative(const SwaySample& s, RowKind kind, int j) const {
  switch (kind) {
    case RowKind::kRollLimit: return s.d_th2[j];
    case RowKind::kSpeedLimit: return s.d_th2d[j];
    default: return PolygonDerivative(s, kind, s.d_zmp[j], s.d_sole[j]);
  }
}

double SwayProblem::PolygonDerivative(const SwaySample& s, RowKind kind, const Vec2& dp,
                                      const std::array<Vec2, 2>& dS) const {
  switch (kind) {
    case RowKind::kLateralLow: return dp.y - dS[ExtremeFoot(s, 1, true)].y;
    case RowKind::kLateralHigh: return dS[ExtremeFoot(s, 1, false)].y - dp.y;
    case RowKind::kSagittalLow: return dp.x - dS[ExtremeFoot(s, 0, true)].x;
    case RowKind::kSagittalHigh: return dS[ExtremeFoot(s, 0, false)].x - dp.x;
    case RowKind::kDiagonalPlus:
    case RowKind::kDiagonalMinus: {
      const Diagonal d = DiagonalOf(s, kind, plan_->biped.sole.length, plan_->biped.sole.width);
      // d(nu) = sign (I - u u^T) d(-d_y, d_x) / |d|, u = sign nu.
      const Vec2 dd{dS[0].x - dS[1].x, dS[0].y - dS[1].y};
      const Vec2 dn{-d.sign * dd.y, d.sign * dd.x};
      const double along = Dot(d.nu, dn);
      const Vec2 dnu{(dn.x - d.nu.x * along) / d.norm, (dn.y - d.nu.y * along) / d.norm};
      return Dot(dnu, {s.sole[1].x + d.c.x - s.zmp.x, s.sole[1].y + d.c.y - s.zmp.y}) +
             Dot(d.nu, {dS[1].x - dp.x, dS[1].y - dp.y});
    }
    default: return 0.0;
  }
}

}  // namespace bipedgen::optimize
