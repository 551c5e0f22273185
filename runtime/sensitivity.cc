#include <bipedgen/runtime/sensitivity.h>

#include <algorithm>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::runtime {

namespace k = bipedgen::kernels;

namespace {

// The kernels' arguments per sample: q, qd, qdd and the parameters.
int ArgsPerSample(const GaitPlan& plan) { return 3 * kJointCount + plan.biped.num_params(); }

// The kernel's gradient block: per level (q, qd, qdd) per value per joint.
constexpr int kValues = 8;
int GradientAt(int level, int value, int joint) {
  return k::ZmpSensitivityOut::kdZMP5_x_dthL1 + level * kValues * kJointCount + value * kJointCount + joint;
}

// Whether every roll joint turns about its role's axis: the kernel's sway
// directions (+1 hip roll, -1 ankle roll, in the URDF's angles) are then the
// paper's sway.
bool SwayInUrdfSigns(const GaitPlan& plan) {
  for (int leg = 0; leg < 2; ++leg)
    for (const model::JointRole role : {model::JointRole::kHipRoll, model::JointRole::kAnkleRoll})
      if (plan.biped.joint_sign[JointIndex(static_cast<model::Side>(leg), role)] != 1.0) return false;
  return true;
}

// The samples standing on the left foot (group 0), and on the right; each
// sample's place in its group into column.
std::array<int, 2> Group(const GaitPlan& plan, std::vector<int>& column) {
  std::array<int, 2> n{0, 0};
  for (std::size_t i = 0; i < plan.t.size(); ++i)
    column[i] = n[model::SideIndex(plan.phases.samples[i].support)]++;
  return n;
}

}  // namespace

SensitivityWorkspace::SensitivityWorkspace(const GaitPlan& plan, bool with_state_gradient)
    : samples(plan.t.size()),
      state_gradient(with_state_gradient ? plan.t.size() : 0),
      state(with_state_gradient ? plan.t.size() : 0),
      batch_in(static_cast<std::size_t>(ArgsPerSample(plan)) * plan.t.size()),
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
  const int args = ArgsPerSample(plan);
  const auto in_of = [&](int g) { return ws.batch_in.data() + (g ? args * group[0] : 0); };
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
    AddSway(plan, v, q, qd, qdd);
    s.th2 = v.q;
    s.th2d = v.qd;
    if (!ws.state.empty()) {
      std::copy(q, q + kJointCount, ws.state[i].begin());
      std::copy(qd, qd + kJointCount, ws.state[i].begin() + kJointCount);
      std::copy(qdd, qdd + kJointCount, ws.state[i].begin() + 2 * kJointCount);
    }
    const int g = model::SideIndex(ph.support);
    const std::size_t m = static_cast<std::size_t>(group[g]), c = static_cast<std::size_t>(ws.column[i]);
    double* in = in_of(g);
    for (std::size_t j = 0; j < static_cast<std::size_t>(kJointCount); ++j) {
      in[j * m + c] = q[j];
      in[(kJointCount + j) * m + c] = qd[j];
      in[(2 * kJointCount + j) * m + c] = qdd[j];
    }
    for (std::size_t j = 0; j < plan.biped.params.size(); ++j)
      in[(3 * kJointCount + j) * m + c] = plan.biped.params[j];
  }
  for (int g = 0; g < 2; ++g) {
    const std::size_t m = static_cast<std::size_t>(group[g]);
    const double* in = in_of(g);
    plan.biped.zmp_sensitivity_batch[g](
        group[g], in, in + kJointCount * m, in + 2 * kJointCount * m, in + 3 * kJointCount * m, out_of(g));
  }
  const int zx = form == ZmpForm::kPointMasses ? Out::kZMP5_x : Out::kZMP6_x;
  // The partials of value v with respect to level l (th2, th2d, th2dd): the
  // kernel's own, or along the sway in the URDF's signs from its gradient.
  const bool urdf_signs = SwayInUrdfSigns(plan);
  const auto partial = [&](int v, int l) {
    if (urdf_signs) return out[Out::kdZMP5_x_dth2 + 8 * l + v];
    double d = 0.0;
    for (int leg = 0; leg < 2; ++leg) {
      const int hip = JointIndex(static_cast<model::Side>(leg), model::JointRole::kHipRoll);
      const int ankle = JointIndex(static_cast<model::Side>(leg), model::JointRole::kAnkleRoll);
      d += plan.biped.joint_sign[hip] * out[GradientAt(l, v, hip)] -
           plan.biped.joint_sign[ankle] * out[GradientAt(l, v, ankle)];
    }
    return d;
  };
  for (std::size_t i = 0; i < plan.t.size(); ++i) {
    const double t = plan.t[i];
    SwaySample& s = ws.samples[i];
    const PhaseSample& ph = plan.phases.samples[i];
    const int g = model::SideIndex(ph.support);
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
      s.d_th2dd[j] = d.qdd;
    }
    if (!ws.state_gradient.empty()) {
      constexpr std::array<int, 6> kRow = {0, 1, 4, 5, 6, 7};  // ZMP (chosen form) x, y, S_L, S_R
      StateGradient& G = ws.state_gradient[i];
      for (int r = 0; r < 6; ++r) {
        const int v = r < 2 ? zv + r : kRow[r];
        for (int level = 0; level < 3; ++level)
          for (int j = 0; j < kJointCount; ++j)
            G(r, level * kJointCount + j) = out[GradientAt(level, v, j)];
      }
    }
    s.zmp = {out[zx], out[zx + 1]};
    s.sole = {Vec2{out[Out::kS_L_x], out[Out::kS_L_y]}, Vec2{out[Out::kS_R_x], out[Out::kS_R_y]}};
  }
}

}  // namespace bipedgen::runtime
