// bipedgen simulate: a run's planned walk replayed in MuJoCo, with the
// verdict (stands or falls, and why) and the engine's measurements beside the
// plan's predictions; or the MuJoCo model itself for MuJoCo's viewer.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "app/output_files.h"
#include "app/pipeline.h"
#include "app/run_folder.h"
#include "app/simulate_job.h"
#include "model/input_error.h"
#include "runtime/analysis.h"
#include "simulate/sim_output.h"
#include "simulate/simulation.h"

namespace bipedgen::app {
namespace {

namespace fs = std::filesystem;
namespace sim = bipedgen::simulate;

std::string Mm(double m) { return fmt::format("{:.2f} mm", m * 1e3); }

std::string Summary(const sim::SimulationResult& r, const runtime::JointNames& names, double duration) {
  const sim::Verdict& v = r.verdict;
  std::string s;
  if (v.stands) {
    s += fmt::format("simulate: the walk stands for its {:.2f} s in MuJoCo\n", duration);
  } else {
    s += fmt::format("simulate: the walk FALLS at t = {:.3f} s of {:.2f} s, {}{}\n", v.fall_time, duration, v.direction,
                     v.edge.empty() ? "" : " over the " + v.edge);
    if (v.has_cause)
      s += fmt::format("  first cause: {} of the {} foot at t = {:.3f} s ({})\n", sim::KindName(v.cause.kind),
                       v.cause.foot == model::Side::kLeft ? "left" : "right", v.cause.t, v.cause.detail);
  }
  s += fmt::format("  CoP - planned ZMP, RMS: single support x {} y {}, double support x {} y {}\n",
                   Mm(r.cop_single_x.rms), Mm(r.cop_single_y.rms), Mm(r.cop_double_x.rms), Mm(r.cop_double_y.rms));
  double share = 0;
  int worst = 0;
  for (int j = 0; j < runtime::kJointCount; ++j)
    if (r.joints[j].effort > 0 && r.joints[j].max_torque / r.joints[j].effort > share)
      share = r.joints[j].max_torque / r.joints[j].effort, worst = j;
  s += fmt::format("  largest torque {:.0f}% of its effort limit ({}); trunk drift {} max, loaded sole tilt "
                   "{:.2f} deg max\n",
                   share * 100, names[worst], Mm(r.drift_max), r.max_foot_tilt / sim::kRadPerDeg);
  s += fmt::format("  {} steps of {:.2g} s, {:.2f} s simulated in {:.2f} s\n", r.steps, r.timestep, r.simulated_time,
                   r.wall_time);
  return s;
}

}  // namespace

ExitCode RunSimulate(const CommonOptions& common, const PipelineOptions& pipeline, const SimulateOptions& options) {
  // The plan: a run's folder, or an analysis here with the given sway.
  CommonOptions c = common;
  PipelineOptions p = pipeline;
  runtime::SwayParameters sway{options.amplitude, options.phase};
  std::vector<fs::path> read;
  std::size_t run_samples = 0;
  const bool here = !options.amplitude.empty();
  RunInputs run;
  if (!here) {
    run = ReadRunInputs(options.from, common, pipeline);
    c = run.common, p = run.pipeline, sway = run.sway, read = run.read, run_samples = run.samples;
  }
  Inputs in = LoadInputs(c, p);
  ApplyBodyOffset(run, in.plan);
  CheckSway(in, sway);
  runtime::Workspace ws(in.plan);
  runtime::Analyze(in.plan, sway, in.form, ws);
  if (!here && ws.samples.size() != run_samples)
    throw InputError({.what = "the run's folder does not match the inputs it names",
                      .where = (fs::path(options.from) / "analysis.json").string(),
                      .expected = fmt::format("{} samples, as the plan rebuilt from {} and {} has", ws.samples.size(),
                                              c.robot, c.gait),
                      .got = fmt::format("{} samples", run_samples),
                      .hint = "the robot or gait changed since the run, or other --time-scale/--oversample options "
                              "were given: run analyze or optimize again"});
  for (const std::string& f : {in.robot.urdf_path, in.robot.roles_path, in.gait.source}) read.push_back(f);

  const sim::SimulationOptions o = ToSimulationOptions(options);
  const sim::PlannedMotion motion = PlannedMotionOf(in.plan, sway, ws, in.form);

  if (!options.export_mjcf.empty()) {
    const fs::path file = options.export_mjcf;
    OutputSet out(file.has_parent_path() ? file.parent_path() : fs::path("."), read);
    out.AddFile(file, sim::ExportMjcf(in.robot, motion, o));
    const auto written = out.Commit();
    if (!common.quiet)
      for (const auto& w : written) std::printf("wrote  %s (MJCF, %zu keyframes)\n", w.string().c_str(), ws.samples.size());
    return ExitCode::kOk;
  }

  const sim::SimulationResult r = sim::Simulate(in.robot, motion, o);
  const runtime::JointNames names = runtime::JointNamesOf(in.robot);
  const double duration = ws.samples.back().t - ws.samples.front().t;
  OutputSet out(common.out.empty() ? fs::path(here ? "out" : options.from) : fs::path(common.out), read);
  out.Add("sim.csv", sim::SimCsv(r, names));
  out.Add("sim.json", sim::SimJson({r, o, in.robot, names, duration, ws.samples.size()}));
  const auto written = out.Commit();
  if (!common.quiet) {
    std::fputs(Summary(r, names, duration).c_str(), stdout);
    for (const auto& w : written) std::printf("wrote  %s\n", w.string().c_str());
  }
  return r.verdict.stands ? ExitCode::kOk : ExitCode::kFalls;
}

}  // namespace bipedgen::app
