#include <bipedgen/app/simulate_job.h>

#include <fmt/format.h>

#include <cstdio>

#include <bipedgen/app/run_folder.h>
#include <bipedgen/model/input_error.h>

namespace bipedgen::app {

namespace fs = std::filesystem;
namespace sim = bipedgen::simulate;

PlanToSimulate LoadPlanToSimulate(const CommonOptions& common, const PipelineOptions& pipeline,
                                  const SimulateOptions& options) {
  CommonOptions c = common;
  PlanToSimulate r;
  r.pipeline = pipeline;
  r.sway = {options.amplitude, options.phase};
  std::size_t run_samples = 0;
  const bool here = !options.amplitude.empty();
  RunInputs run;
  if (!here) {
    run = ReadRunInputs(options.from, common, pipeline);
    c = run.common, r.pipeline = run.pipeline, r.sway = run.sway, r.read = run.read, run_samples = run.samples;
  }
  r.in = LoadInputs(c, r.pipeline);
  // MuJoCo takes an implausible tensor as a point mass (simulate/mjcf.h);
  // with --inertia rigid LoadInputs has said so already.
  if (!c.quiet && r.in.inertia == model::InertiaModel::kPoint)
    for (const std::string& w : model::RigidInertias(r.in.robot).warnings)
      std::fprintf(stderr, "bipedgen: warning: %s (in MuJoCo too)\n", w.c_str());
  ApplyBodyOffset(run, r.in.plan);
  CheckSway(r.in, r.sway);
  const runtime::Workspace& ws = r.ws.emplace(r.in.plan);
  runtime::Analyze(r.in.plan, r.sway, r.in.form, *r.ws);
  if (!here && ws.samples.size() != run_samples)
    throw InputError({.what = "the run's folder does not match the inputs it names",
                      .where = (fs::path(options.from) / "analysis.json").string(),
                      .expected = fmt::format("{} samples, as the plan rebuilt from {} and {} has", ws.samples.size(),
                                              c.robot, c.gait),
                      .got = fmt::format("{} samples", run_samples),
                      .hint = "the robot or gait changed since the run, or other --time-scale/--oversample options "
                              "were given: run analyze or optimize again"});
  for (const std::string& f : {r.in.robot.urdf_path, r.in.robot.roles_path, r.in.gait.source}) r.read.push_back(f);
  return r;
}

sim::SimulationOptions ToSimulationOptions(const SimulateOptions& options) {
  sim::SimulationOptions o;
  o.engine.timestep = options.timestep;
  o.engine.friction = options.friction;
  o.engine.contact_time_constant = options.contact_time_constant;
  o.fall_tilt = options.fall_tilt_deg * sim::kRadPerDeg;
  o.feet.spring_gain = options.foot_spring_gain;
  o.feet.compliance = options.foot_compliance;
  o.feet.cop_shift_rate = options.cop_shift_rate;
  o.feet.cop_shift_leak = options.cop_shift_leak;
  o.feet.cop_highpass = options.cop_highpass;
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
    runtime::AddSway(plan, plan.sway.Evaluate(t, sway), q, qd, qdd);
  };
  return motion;
}

}  // namespace bipedgen::app
