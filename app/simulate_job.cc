#include "app/simulate_job.h"

namespace bipedgen::app {

namespace sim = bipedgen::simulate;

sim::SimulationOptions ToSimulationOptions(const SimulateOptions& options) {
  sim::SimulationOptions o;
  o.engine.timestep = options.timestep;
  o.engine.friction = options.friction;
  o.fall_tilt = options.fall_tilt_deg * sim::kRadPerDeg;
  return o;
}

sim::PlannedMotion PlannedMotionOf(const runtime::GaitPlan& plan, const runtime::SwayParameters& sway,
                                   const runtime::Workspace& ws, runtime::ZmpForm form) {
  sim::PlannedMotion motion;
  motion.samples = ws.samples;
  motion.form = form;
  motion.reference = [&plan, &sway](double t, double* q, double* qd) {
    double qdd[runtime::kJointCount];
    plan.joints.Evaluate(t, q, qd, qdd);
    runtime::AddSway(plan.sway.Evaluate(t, sway), q, qd, qdd);
  };
  return motion;
}

}  // namespace bipedgen::app
