#include "runtime/controller.h"

#include <algorithm>
#include <cmath>

#include "generated/biped_kernels.h"

namespace bipedgen::runtime {
namespace {

namespace k = bipedgen::kernels;
using Out = k::BalanceOut;

Point3 At(const double* out, int i) noexcept { return {out[i], out[i + 1], out[i + 2]}; }

bool Finite(const Point3& p) noexcept { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

ControllerModel MakeControllerModel(const model::RobotModel& robot, ZmpForm form) {
  ControllerModel m;
  m.params = model::PaperParameters(robot);  // throws for legs that are not mirror images
  m.total_mass = robot.TotalMass();
  const model::FootModel& foot = robot.leg(model::Side::kLeft).foot;
  m.foot_length = foot.length_x;
  m.foot_width = foot.width_y;
  m.form = form;
  return m;
}

ControllerModel DefaultControllerModel(ZmpForm form) noexcept {
  ControllerModel m;
  std::copy(std::begin(k::kDefaultParameters), std::end(k::kDefaultParameters), m.params.begin());
  m.total_mass = m.params[model::kM0];
  for (int i = model::kM1; i <= model::kM6; ++i) m.total_mass += 2.0 * m.params[i];
  m.foot_length = 0.100;
  m.foot_width = 0.060;
  m.form = form;
  return m;
}

// The same steps as Analyze's per-sample body (analysis.cc), without the world
// frame and the spring, which need the history a controller keeps itself.
// tests/controller checks that both agree sample by sample over the gait.
const TickResult& Tick(const ControllerModel& model, const JointState& joints, const SupportState& support,
                       ControllerWorkspace& ws) noexcept {
  const double* params = model.params.data();
  const double h6 = params[model::kH6], gZ = params[model::kGZ];
  double* out = ws.kernel_out.data();
  TickResult& r = ws.result;
  const int s1 = static_cast<int>(support.standing);
  (s1 == 0 ? k::BalanceLeft : k::BalanceRight)(joints.q.data(), joints.qd.data(), joints.qdd.data(), params, out);

  r.support = support;
  r.F = {At(out, Out::kF_L_x), At(out, Out::kF_R_x)};
  r.S = {At(out, Out::kS_L_x), At(out, Out::kS_R_x)};
  r.cg = At(out, Out::kCG_x);
  r.v_cg = At(out, Out::kvCG_x);
  r.a_cg = At(out, Out::kaCG_x);
  r.zmp5 = {out[Out::kZMP5_x], out[Out::kZMP5_y]};
  r.zmp6 = {out[Out::kZMP6_x], out[Out::kZMP6_y]};
  const double Oz_R = out[Out::kOz_R];
  r.ground_z = -Oz_R;

  const bool dbl = support.double_support;
  const Vec2& zmp = model.form == ZmpForm::kPointMasses ? r.zmp5 : r.zmp6;
  r.margin = SupportMargin(zmp, r.S, dbl || s1 == 0, dbl || s1 == 1, model.foot_length, model.foot_width);

  // Reactions: (10-11) in single support, at the ZMP of (5); (16-20) in double support.
  for (int j = 0; j < 2; ++j) {
    r.reaction[j] = {};
    r.contact_point[j] = {r.S[j].x, r.S[j].y, r.F[j].z - h6};
    r.contact_point_valid[j] = false;
    r.mu[j] = 0.0;
  }
  if (dbl) {
    for (int j = 0; j < 2; ++j) {
      r.reaction[j] = {out[Out::kRX_L + j], out[Out::kRY_L + j], out[Out::kRZ_L + j]};
      r.contact_point_valid[j] = out[Out::kcontact_ok_L + j] != 0.0;
      r.contact_point[j] = {r.F[j].x + out[Out::kdx_L + j], r.F[j].y + out[Out::kdy_L + j], r.F[j].z - h6};
      r.mu[j] = out[Out::kmu_L + j];
    }
  } else {
    r.reaction[s1] = At(out, Out::kRSS_x);
    r.contact_point[s1] = {r.zmp5.x, r.zmp5.y, -Oz_R};
    r.contact_point_valid[s1] = true;
    r.mu[s1] = out[Out::kmu_L + s1];
  }

  r.in_domain = r.a_cg.z - gZ >= k::kMinVerticalLoadFraction * std::abs(gZ) &&
                std::abs(r.F[0].y - r.F[1].y) >= k::kMinFootSeparation;
  bool finite = true;
  for (const double v : ws.kernel_out) finite = finite && std::isfinite(v);
  r.finite = finite && std::isfinite(r.margin.signed_distance) && Finite(r.contact_point[0]) &&
             Finite(r.contact_point[1]);
  return r;
}

}  // namespace bipedgen::runtime
