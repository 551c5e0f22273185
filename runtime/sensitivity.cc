#include <bipedgen/runtime/sensitivity.h>

#include <algorithm>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::runtime {

namespace k = bipedgen::kernels;

namespace {

constexpr int kArgs = 3 * kJointCount + k::kNumParameters;  // q, qd, qdd, params per sample

// The samples standing on the left foot (group 0), and on the right; each
// sample's place in its group into column.
std::array<int, 2> Group(const GaitPlan& plan, std::vector<int>& column) {
  std::array<int, 2> n{0, 0};
  for (std::size_t i = 0; i < plan.t.size(); ++i)
    column[i] = n[plan.phases.samples[i].support == model::Side::kLeft ? 0 : 1]++;
  return n;
}

}  // namespace

SensitivityWorkspace::SensitivityWorkspace(const GaitPlan& plan, bool with_state_gradient)
    : samples(plan.t.size()),
      state_gradient(with_state_gradient ? plan.t.size() : 0),
      state(with_state_gradient ? plan.t.size() : 0),
      batch_in(kArgs * plan.t.size()),
      batch_out(k::ZmpSensitivityOut::kCount * plan.t.size()),
      column(plan.t.size()) {}

// Two passes: the kernels' arguments of every sample into the workspace, one
// batch call per standing foot (bit-identical to the per-sample kernels),
// then the derivatives from each sample's outputs.
void AnalyzeSensitivity(const GaitPlan& plan, const SwayParameters& sway, ZmpForm form,
                        SensitivityWorkspace& ws) noexcept {
  using Out = k::ZmpSensitivityOut;
  const int n_amp = static_cast<int>(sway.amplitude.size());
  const std::array<int, 2> group = Group(plan, ws.column);
  // Group g's arguments and outputs start after group 0's, with stride group[g].
  const auto in_of = [&](int g) { return ws.batch_in.data() + (g ? kArgs * group[0] : 0); };
  const auto out_of = [&](int g) { return ws.batch_out.data() + (g ? Out::kCount * group[0] : 0); };
  double q[kJointCount], qd[kJointCount], qdd[kJointCount], out[Out::kCount];
  for (std::size_t i = 0; i < plan.t.size(); ++i) {
    const double t = plan.t[i];
    SwaySample& s = ws.samples[i];
    const PhaseSample& ph = plan.phases.samples[i];
    s.left = ph.double_support() || ph.support == model::Side::kLeft;
    s.right = ph.double_support() || ph.support == model::Side::kRight;
    plan.joints.Evaluate(t, q, qd, qdd);
    const SwayValue v = plan.sway.Evaluate(t, sway);
    for (int leg = 0; leg < 2; ++leg) {
      const int hip = leg * model::kJointsPerLeg + 1, ankle = leg * model::kJointsPerLeg + 5;
      q[hip] += v.q, qd[hip] += v.qd, qdd[hip] += v.qdd;
      q[ankle] -= v.q, qd[ankle] -= v.qd, qdd[ankle] -= v.qdd;
    }
    s.th2 = v.q;
    s.th2d = v.qd;
    if (!ws.state.empty()) {
      std::copy(q, q + kJointCount, ws.state[i].begin());
      std::copy(qd, qd + kJointCount, ws.state[i].begin() + kJointCount);
    }
    const int g = ph.support == model::Side::kLeft ? 0 : 1;
    const std::size_t m = static_cast<std::size_t>(group[g]), c = static_cast<std::size_t>(ws.column[i]);
    double* in = in_of(g);
    for (std::size_t j = 0; j < static_cast<std::size_t>(kJointCount); ++j) {
      in[j * m + c] = q[j];
      in[(kJointCount + j) * m + c] = qd[j];
      in[(2 * kJointCount + j) * m + c] = qdd[j];
    }
    for (std::size_t j = 0; j < static_cast<std::size_t>(k::kNumParameters); ++j)
      in[(3 * kJointCount + j) * m + c] = plan.params[j];
  }
  for (int g = 0; g < 2; ++g) {
    const std::size_t m = static_cast<std::size_t>(group[g]);
    const double* in = in_of(g);
    (g == 0 ? k::ZmpSensitivityLeftBatch : k::ZmpSensitivityRightBatch)(
        group[g], in, in + kJointCount * m, in + 2 * kJointCount * m, in + 3 * kJointCount * m, out_of(g));
  }
  const int zx = form == ZmpForm::kPointMasses ? Out::kZMP5_x : Out::kZMP6_x;
  // The partials of value v with respect to level l (th2, th2d, th2dd).
  const auto partial = [&out](int v, int l) { return out[Out::kdZMP5_x_dth2 + 8 * l + v]; };
  for (std::size_t i = 0; i < plan.t.size(); ++i) {
    const double t = plan.t[i];
    SwaySample& s = ws.samples[i];
    const PhaseSample& ph = plan.phases.samples[i];
    const int g = ph.support == model::Side::kLeft ? 0 : 1;
    const std::size_t m = static_cast<std::size_t>(group[g]), c = static_cast<std::size_t>(ws.column[i]);
    const double* o = out_of(g);
    for (std::size_t e = 0; e < static_cast<std::size_t>(Out::kCount); ++e) out[e] = o[e * m + c];
    const auto [a0, a1] = plan.sway.AmplitudesAt(t, sway.amplitude.size());
    std::array<int, 3> params = {a0, a1, n_amp};
    const int n = a0 == a1 ? 2 : 3;
    if (n == 2) params[1] = n_amp;
    s.n_nonzero = n;
    const int zv = zx - Out::kZMP5_x;  // value index of the chosen ZMP's x
    for (int j = 0; j < n; ++j) {
      const SwayValue d = plan.sway.Derivative(t, sway, params[j]);
      const auto along = [&](int v) { return partial(v, 0) * d.q + partial(v, 1) * d.qd + partial(v, 2) * d.qdd; };
      s.param[j] = params[j];
      s.d_zmp[j] = {along(zv), along(zv + 1)};
      s.d_sole[j] = {Vec2{along(4), along(5)}, Vec2{along(6), along(7)}};
      s.d_th2[j] = d.q;
      s.d_th2d[j] = d.qd;
    }
    if (!ws.state_gradient.empty()) {
      // The kernel's gradient block: per level (q, qd, qdd) per value per joint.
      constexpr int kValues = 8;
      constexpr std::array<int, 6> kRow = {0, 1, 4, 5, 6, 7};  // ZMP (chosen form) x, y, S_L, S_R
      StateGradient& G = ws.state_gradient[i];
      for (int r = 0; r < 6; ++r) {
        const int v = r < 2 ? zv + r : kRow[r];
        for (int level = 0; level < 3; ++level)
          for (int j = 0; j < kJointCount; ++j)
            G(r, level * kJointCount + j) =
                out[Out::kdZMP5_x_dthL1 + level * kValues * kJointCount + v * kJointCount + j];
      }
    }
    s.zmp = {out[zx], out[zx + 1]};
    s.sole = {Vec2{out[Out::kS_L_x], out[Out::kS_L_y]}, Vec2{out[Out::kS_R_x], out[Out::kS_R_y]}};
  }
}

}  // namespace bipedgen::runtime
