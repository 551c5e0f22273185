#include <bipedgen/runtime/controller.h>

#include <algorithm>
#include <cmath>

#include <bipedgen/model/shipped_robot.h>

namespace bipedgen::runtime {
namespace {

bool Finite(const Point3& p) noexcept { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

ControllerModel MakeControllerModel(const model::RobotModel& robot, ZmpForm form) {
  return MakeControllerModel(ShippedKernels(robot), form);
}

ControllerModel MakeControllerModel(BipedModel biped, ZmpForm form) {
  return {.biped = std::move(biped), .form = form};
}

ControllerModel DefaultControllerModel(ZmpForm form) { return MakeControllerModel(model::ShippedRobot(), form); }

// Analyze's per-sample step (EvaluateBalance and the margin), without the
// world frame and the spring, which need the history a controller keeps itself.
// tests/controller checks that both agree sample by sample over the gait.
const TickResult& Tick(const ControllerModel& model, const JointState& joints, const SupportState& support,
                       ControllerWorkspace& ws) noexcept {
  TickResult& r = ws.result;
  EvaluateBalance(model.biped, joints.q.data(), joints.qd.data(), joints.qdd.data(), support.standing,
                  support.double_support, ws.kernel_out.data(), r);
  r.support = support;
  r.ground_z = -r.Oz_R;
  const Vec2& zmp = model.form == ZmpForm::kPointMasses ? r.zmp5 : r.zmp6;
  r.margin = SupportMargin(zmp, r.S, support, model.biped.sole);

  bool finite = true;
  for (const double v : ws.kernel_out) finite = finite && std::isfinite(v);
  r.finite = finite && std::isfinite(r.margin.signed_distance) && Finite(r.contact_point[0]) &&
             Finite(r.contact_point[1]);
  return r;
}

}  // namespace bipedgen::runtime
