#include "optimize/sway_problem.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "model/input_error.h"

namespace bipedgen::optimize {
namespace {

using runtime::SwaySample;
using runtime::Vec2;

bool IsPolygonRow(RowKind k) noexcept { return k != RowKind::kRollLimit && k != RowKind::kSpeedLimit; }

double Dot(const Vec2& a, const Vec2& b) noexcept { return a.x * b.x + a.y * b.y; }

// The support foot with the smallest (lowest = true) or largest coordinate
// along x (axis 0) or y (axis 1). Single support: the standing foot.
int ExtremeFoot(const SwaySample& s, int axis, bool lowest) noexcept {
  if (!(s.left && s.right)) return s.left ? 0 : 1;
  const double a = axis == 0 ? s.sole[0].x : s.sole[0].y, b = axis == 0 ? s.sole[1].x : s.sole[1].y;
  return (lowest ? a <= b : a >= b) ? 0 : 1;
}


}  // namespace

SwayProblem::SwayProblem(const runtime::GaitPlan& plan, SwayProblemOptions options)
    : plan_(&plan), options_(std::move(options)), ws_(plan) {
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
  if (o.objective == SwayObjective::kMaxMargin) margin_var_ = n_vars_++;
  th2_lower_ = std::max(plan.hip_roll_lower, -plan.ankle_roll_upper);
  th2_upper_ = std::min(plan.hip_roll_upper, -plan.ankle_roll_lower);

  // Which parameters a sample depends on is a matter of its time only, so the
  // structure found at the start holds everywhere.
  std::vector<double> x0(n_vars_, 0.0);
  for (int k = 0; k < n_amp_; ++k) x0[k] = o.start_amplitude[n_start == 1 ? 0 : k];
  if (phase_var_ >= 0) x0[phase_var_] = o.start_phase;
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
    for (RowKind kind : kinds) {
      const int row = static_cast<int>(rows_.size());
      rows_.push_back({static_cast<int>(i), kind});
      row_begin_.push_back(jacobian_.size());
      for (int j = 0; j < s.n_nonzero; ++j)
        if (const int col = VariableOf(s.param[j]); col >= 0) {
          jacobian_.rows.push_back(row);
          jacobian_.cols.push_back(col);
        }
      if (margin_var_ >= 0 && IsPolygonRow(kind)) {
        jacobian_.rows.push_back(row);
        jacobian_.cols.push_back(margin_var_);
      }
    }
  }
  row_begin_.push_back(jacobian_.size());

  // The epigraph starts feasible: m at the smallest margin of the start.
  if (margin_var_ >= 0) {
    std::vector<double> margins(ws_.samples.size());
    SampleMargins(x0, margins);
    x0[margin_var_] = *std::min_element(margins.begin(), margins.end());
  }
  x0_ = x0;
}

int SwayProblem::VariableOf(int param) const noexcept {
  if (param < n_amp_) return param;
  return param == n_amp_ ? phase_var_ : -1;
}

void SwayProblem::VariableBounds(std::span<double> lower, std::span<double> upper) const {
  // A >= 0: the phase's full turn covers the sign. The roll rows bound |A|
  // more tightly; this only keeps the solver in a sensible range.
  const double a_max = std::max(std::abs(th2_lower_), std::abs(th2_upper_));
  for (int k = 0; k < n_amp_; ++k) lower[k] = 0.0, upper[k] = a_max;
  if (phase_var_ >= 0) lower[phase_var_] = options_.phase_lower, upper[phase_var_] = options_.phase_upper;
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
      default:
        lower[r] = polygon_lower, upper[r] = kInfinity;
    }
  }
}

void SwayProblem::InitialPoint(std::span<double> x) const { std::copy(x0_.begin(), x0_.end(), x.begin()); }

double SwayProblem::Objective(std::span<const double> x) {
  if (margin_var_ >= 0) return -x[margin_var_];
  double f = 0.0;
  for (int k = 0; k < n_amp_; ++k) f += x[k] * x[k];
  return f;
}

void SwayProblem::ObjectiveGradient(std::span<const double> x, std::span<double> gradient) {
  std::fill(gradient.begin(), gradient.end(), 0.0);
  if (margin_var_ >= 0) {
    gradient[margin_var_] = -1.0;
    return;
  }
  for (int k = 0; k < n_amp_; ++k) gradient[k] = 2.0 * x[k];
}

void SwayProblem::Constraints(std::span<const double> x, std::span<double> g) {
  Update(x);
  const double m = margin_var_ >= 0 ? x[margin_var_] : 0.0;
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const SwaySample& s = ws_.samples[rows_[r].sample];
    switch (rows_[r].kind) {
      case RowKind::kRollLimit: g[r] = s.th2; break;
      case RowKind::kSpeedLimit: g[r] = s.th2d; break;
      default: g[r] = RowValue(s, rows_[r].kind) - m;
    }
  }
}

void SwayProblem::JacobianValues(std::span<const double> x, std::span<double> values) {
  Update(x);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const SwaySample& s = ws_.samples[rows_[r].sample];
    const RowKind kind = rows_[r].kind;
    int k = row_begin_[r];
    for (int j = 0; j < s.n_nonzero; ++j) {
      if (VariableOf(s.param[j]) < 0) continue;
      assert(jacobian_.cols[k] == VariableOf(s.param[j]));
      switch (kind) {
        case RowKind::kRollLimit: values[k++] = s.d_th2[j]; break;
        case RowKind::kSpeedLimit: values[k++] = s.d_th2d[j]; break;
        default: values[k++] = RowDerivative(s, kind, j);
      }
    }
    if (margin_var_ >= 0 && IsPolygonRow(kind)) values[k++] = -1.0;
    assert(k == row_begin_[r + 1]);
  }
}

std::string SwayProblem::VariableName(int i) const {
  if (i < n_amp_) return n_amp_ == 1 ? "amplitude" : fmt::format("amplitude[{}]", i);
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

void SwayProblem::SampleMargins(std::span<const double> x, std::span<double> margin) {
  Update(x);
  std::fill(margin.begin(), margin.end(), kInfinity);
  for (const RowInfo& r : rows_)
    if (IsPolygonRow(r.kind)) margin[r.sample] = std::min(margin[r.sample], RowValue(ws_.samples[r.sample], r.kind));
}

std::vector<int> SwayProblem::CandidateRows(std::span<const double> x) {
  const int m = num_constraints();
  std::vector<double> g(m), lo(m), hi(m);
  Constraints(x, g);
  ConstraintBounds(lo, hi);
  std::vector<double> slack(m);
  for (int r = 0; r < m; ++r) slack[r] = std::min(g[r] - lo[r], hi[r] - g[r]);
  // Rows of one kind, in time order (rows_ is ordered by sample).
  constexpr int kKinds = static_cast<int>(RowKind::kSpeedLimit) + 1;
  std::array<std::vector<int>, kKinds> by_kind;
  for (int r = 0; r < m; ++r) by_kind[static_cast<int>(rows_[r].kind)].push_back(r);
  std::vector<int> out;
  for (const std::vector<int>& rs : by_kind) {
    const int n = static_cast<int>(rs.size());
    for (int j = 0; j < n; ++j) {
      const double s = slack[rs[j]];
      if ((j == 0 || s <= slack[rs[j - 1]]) && (j == n - 1 || s <= slack[rs[j + 1]])) out.push_back(rs[j]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void SwayProblem::Update(std::span<const double> x) {
  if (cached_x_.size() == x.size() && std::equal(x.begin(), x.end(), cached_x_.begin())) return;
  cached_x_.assign(x.begin(), x.end());
  sway_.amplitude.resize(n_amp_);
  std::copy(x.begin(), x.begin() + n_amp_, sway_.amplitude.begin());
  sway_.phase = phase_var_ >= 0 ? x[phase_var_] : options_.start_phase;
  runtime::AnalyzeSensitivity(*plan_, sway_, options_.form, ws_);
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
  const double L = plan_->foot_length, W = plan_->foot_width;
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
    case RowKind::kRollLimit: return s.th2;
    case RowKind::kSpeedLimit: return s.th2d;
  }
  return 0.0;
}

double SwayProblem::RowDerivative(const SwaySample& s, RowKind kind, int j) const {
  const Vec2& dp = s.d_zmp[j];
  const auto& dS = s.d_sole[j];
  switch (kind) {
    case RowKind::kLateralLow: return dp.y - dS[ExtremeFoot(s, 1, true)].y;
    case RowKind::kLateralHigh: return dS[ExtremeFoot(s, 1, false)].y - dp.y;
    case RowKind::kSagittalLow: return dp.x - dS[ExtremeFoot(s, 0, true)].x;
    case RowKind::kSagittalHigh: return dS[ExtremeFoot(s, 0, false)].x - dp.x;
    case RowKind::kDiagonalPlus:
    case RowKind::kDiagonalMinus: {
      const Diagonal d = DiagonalOf(s, kind, plan_->foot_length, plan_->foot_width);
      // d(nu) = sign (I - u u^T) d(-d_y, d_x) / |d|, u = sign nu.
      const Vec2 dd{dS[0].x - dS[1].x, dS[0].y - dS[1].y};
      const Vec2 dn{-d.sign * dd.y, d.sign * dd.x};
      const double along = Dot(d.nu, dn);
      const Vec2 dnu{(dn.x - d.nu.x * along) / d.norm, (dn.y - d.nu.y * along) / d.norm};
      return Dot(dnu, {s.sole[1].x + d.c.x - s.zmp.x, s.sole[1].y + d.c.y - s.zmp.y}) +
             Dot(d.nu, {dS[1].x - dp.x, dS[1].y - dp.y});
    }
    case RowKind::kRollLimit: return s.d_th2[j];
    case RowKind::kSpeedLimit: return s.d_th2d[j];
  }
  return 0.0;
}

}  // namespace bipedgen::optimize
