// bipedgen simulate: a run's planned walk replayed in MuJoCo, with the
// verdict (stands or falls, and why) and the engine's measurements beside the
// plan's predictions; or the MuJoCo model itself for MuJoCo's viewer.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/output_files.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/app/simulate_job.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/simulate/sim_output.h>
#include <bipedgen/simulate/simulation.h>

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
  const bool here = !options.amplitude.empty();
  PlanToSimulate planned = LoadPlanToSimulate(common, pipeline, options);
  const Inputs& in = planned.in;
  const runtime::SwayParameters& sway = planned.sway;
  const runtime::Workspace& ws = *planned.ws;
  const std::vector<fs::path>& read = planned.read;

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
