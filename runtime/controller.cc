#include <bipedgen/runtime/controller.h>

#include <algorithm>
#include <cmath>

#include <bipedgen/generated/biped_kernels.h>

namespace bipedgen::runtime {
namespace {

namespace k = bipedgen::kernels;
bool Finite(const Point3& p) noexcept { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

ControllerModel MakeControllerModel(const model::RobotModel& robot, ZmpForm form) {
  return MakeControllerModel(robot, ShippedKernels(robot), form);
}

ControllerModel MakeControllerModel(const model::RobotModel& robot, KernelSet kernels, ZmpForm form) {
  ControllerModel m;
  m.kernels = std::move(kernels);
  m.total_mass = robot.TotalMass();
  const SoleSize sole = CommonSole(robot);
  m.foot_length = sole.length;
  m.foot_width = sole.width;
  m.form = form;
  return m;
}

ControllerModel DefaultControllerModel(ZmpForm form) {
  ControllerModel m;
  model::ParameterVector p;
  std::copy(std::begin(k::kDefaultParameters), std::end(k::kDefaultParameters), p.begin());
  m.kernels = ShippedKernels(p);
  m.total_mass = p[model::kM0];
  for (int i = model::kM1; i <= model::kM6; ++i) m.total_mass += 2.0 * p[i];
  m.foot_length = 0.100;
  m.foot_width = 0.060;
  m.form = form;
  return m;
}

// Analyze's per-sample step (EvaluateBalance and the margin), without the
// world frame and the spring, which need the history a controller keeps itself.
// tests/controller checks that both agree sample by sample over the gait.
const TickResult& Tick(const ControllerModel& model, const JointState& joints, const SupportState& support,
                       ControllerWorkspace& ws) noexcept {
  TickResult& r = ws.result;
  const int s1 = static_cast<int>(support.standing);
  const bool dbl = support.double_support;
  EvaluateBalance(model.kernels, joints.q.data(), joints.qd.data(), joints.qdd.data(), s1, dbl, ws.kernel_out.data(),
                  r);
  r.support = support;
  r.ground_z = -r.Oz_R;
  const Vec2& zmp = model.form == ZmpForm::kPointMasses ? r.zmp5 : r.zmp6;
  r.margin = SupportMargin(zmp, r.S, dbl || s1 == 0, dbl || s1 == 1, model.foot_length, model.foot_width);

  bool finite = true;
  for (const double v : ws.kernel_out) finite = finite && std::isfinite(v);
  r.finite = finite && std::isfinite(r.margin.signed_distance) && Finite(r.contact_point[0]) &&
             Finite(r.contact_point[1]);
  return r;
}

}  // namespace bipedgen::runtime
