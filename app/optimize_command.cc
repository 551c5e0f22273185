// bipedgen optimize: the sway problem (optimize/) on the loaded robot and gait;
// the optimum's joint trajectories, margins, solver report and full analysis
// written atomically, or, when no sway works, the worst samples and exit 3
// with nothing written; exit 5 when the solver stops without an answer.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/input_summary.h>
#include <bipedgen/app/optimize_job.h>
#include <bipedgen/app/output_files.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/optimize/sway_optimizer.h>
#include <bipedgen/optimize/sway_output.h>
#include <bipedgen/runtime/analysis_output.h>

namespace bipedgen::app {
namespace {

namespace opt = bipedgen::optimize;
constexpr double kDeg = 180.0 / std::numbers::pi;

std::string Where(const opt::SwaySolution& s) {
  return s.worst.empty() ? std::string() : fmt::format(" at t = {:.3f} s", s.worst.front().t);
}

std::string Summary(const opt::SwayOptimization& r, const opt::SwayOptimizeOptions& o, const runtime::GaitPlan& plan,
                    const runtime::Workspace& ws, const runtime::JointNames& names) {
  const opt::SwaySolution& best = r.optimum;
  const char* kind = o.problem.polygon == opt::SupportPolygon::kLateral ? "lateral" : "2-D";
  std::string s;
  s += fmt::format("optimum  {}: {} margin {:+.2f} mm{}\n", DescribeSway(best), kind, best.margin * 1e3, Where(best));
  if (r.paper_phase) {
    const opt::SwaySolution& p = *r.paper_phase;
    s += fmt::format("paper    phase fixed at 0 (the paper's), amplitude optimised: {}, best lateral margin "
                     "{:+.2f} mm{}{}\n",
                     DescribeAmplitudes(p.sway), p.margin * 1e3, Where(p), p.margin < 0 ? ": no amplitude keeps it positive" : "");
  }
  if (r.from_paper_start) {
    const opt::SwaySolution& p = *r.from_paper_start;
    const bool same = std::abs(p.margin - best.margin) < 1e-6;
    s += fmt::format("start    from phase 0 alone: {}: {}, margin {:+.2f} mm{}\n", opt::ToString(p.report.status), DescribeSway(p),
                     p.margin * 1e3, same ? " (the same optimum)" : " (a different local optimum)");
  }
  std::size_t lat = 0, sag = 0, all = 0;
  const auto& S = ws.samples;
  for (std::size_t i = 1; i < S.size(); ++i) {
    if (S[i].margin_lateral < S[lat].margin_lateral) lat = i;
    if (S[i].margin_sagittal < S[sag].margin_sagittal) sag = i;
    if (S[i].margin < S[all].margin) all = i;
  }
  s += fmt::format("margins  lateral {:+.1f} mm at t = {:.3f} s; sagittal {:+.1f} mm at t = {:.3f} s{}; 2-D {:+.1f} mm\n",
                   S[lat].margin_lateral * 1e3, S[lat].t, S[sag].margin_sagittal * 1e3, S[sag].t,
                   S[sag].margin_sagittal < 0 ? " (outside the foot along x: the lateral sway cannot fix that)" : "",
                   S[all].margin * 1e3);
  const opt::LateralRanges l = opt::ComputeLateralRanges(ws, o.problem.form);
  s += fmt::format("lateral  about the walking line: ZMP {:+.1f}..{:+.1f} mm, F_L {:+.1f}..{:+.1f} mm, "
                   "F_R {:+.1f}..{:+.1f} mm\n",
                   l.zmp_min * 1e3, l.zmp_max * 1e3, l.f_min[0] * 1e3, l.f_max[0] * 1e3, l.f_min[1] * 1e3,
                   l.f_max[1] * 1e3);
  if (!best.offset.empty()) {
    double lo = 0, hi = 0;
    for (const runtime::SampleResult& x : ws.samples) {
      const double v = best.offset.Evaluate(x.t).b;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    const opt::JointDeviation d = opt::ComputeJointDeviation(plan, ws);
    const int worst = static_cast<int>(std::max_element(d.max.begin(), d.max.end()) - d.max.begin());
    double rms = 0;
    for (double v : d.rms) rms += v * v;
    s += fmt::format("offset   body {:+.1f}..{:+.1f} mm along x over the feet ({} knots {:.3f} s apart); joints off the "
                     "recording by {:.1f} deg RMS, at most {:.1f} deg ({})\n",
                     lo * 1e3, hi * 1e3, best.offset.size(), best.offset.spacing(), std::sqrt(rms / d.rms.size()) * kDeg,
                     d.max[worst] * kDeg, names[worst]);
    const opt::JointMargins m = opt::ComputeJointMargins(plan, ws);
    s += fmt::format("limits   every joint {:.1f} deg inside its limits or more ({} at t = {:.3f} s); speeds {:.1f} deg/s "
                     "below the drive limit or more ({} at t = {:.3f} s)\n",
                     m.position * kDeg, names[m.position_joint], m.position_t, m.speed * kDeg, names[m.speed_joint],
                     m.speed_t);
  }
  const runtime::TorqueMargin tm = runtime::ComputeTorqueMargin(plan, ws);
  if (std::isfinite(tm.margin))
    s += fmt::format("torques  every joint {:.3f} N m within its effort or more ({} at t = {:.3f} s: {:+.3f} of {:.3f} N m){}\n",
                     tm.margin, names[tm.joint], tm.t, tm.torque, plan.joint_effort[tm.joint],
                     tm.margin < 0 ? ": BEYOND the drive's effort" : "");
  if (best.multi_start) s += fmt::format("starts   {}\n", StartsLine(*best.multi_start));
  s += fmt::format("solver   {}\n", SolverLine(best));
  return s;
}

}  // namespace

ExitCode RunOptimize(const CommonOptions& common, const PipelineOptions& given, const OptimizeOptions& options) {
  OptimizeJob job = SolveOptimize(common, given, options);
  const opt::SwayOptimization& r = job.result;
  if (!job.solved()) {
    // Why there is nothing to write: to stderr, also with --quiet.
    std::fprintf(stderr, "bipedgen optimize: %s  nothing written to %s\n", DescribeFailure(r.optimum).c_str(),
                 common.out.c_str());
    // Infeasible is an answer about the problem; an iteration limit, a stall
    // or a failure says nothing about it, and a retry may solve it.
    return r.optimum.report.status == opt::SolveStatus::kInfeasible ? ExitCode::kInfeasible
                                                                     : ExitCode::kNotConverged;
  }
  const Inputs& in = job.in;
  const PipelineOptions& pipeline = job.pipeline;
  const opt::SwayOptimizeOptions& o = job.options;
  const runtime::SwayParameters& sway = r.optimum.sway;
  const runtime::GaitPlan& plan = job.plan;
  const runtime::Workspace& ws = *job.ws;
  const runtime::JointNames names = runtime::JointNamesOf(in.robot);

  const nlohmann::ordered_json inputs = InputsJson(in, pipeline);
  OutputSet out(common.out, {in.robot.urdf_path, in.robot.roles_path, in.gait.source}, OutputFolder::kReplaceRun);
  out.Add("inputs.json", inputs.dump(2) + "\n");
  out.Add("trajectory.csv", opt::TrajectoryCsv(ws, names));
  out.Add("trajectory.json", opt::TrajectoryJson(ws, names));
  out.Add("margins.csv", opt::MarginsCsv(ws));
  out.Add("solver.json", opt::SolverJson({r, o, plan, ws, names}));
  out.Add("analysis.csv", runtime::AnalysisCsv(plan, ws));
  out.Add("analysis.json", runtime::AnalysisSummaryJson({plan, ws, sway, in.form}));
  const auto written = out.Commit();
  if (!common.quiet) {
    std::fputs(FormatInputSummary(in.robot, in.gait).c_str(), stdout);
    std::fputs(Summary(r, o, plan, ws, names).c_str(), stdout);
    for (const auto& p : written) std::printf("wrote  %s\n", p.string().c_str());
  }
  return ExitCode::kOk;
}

}  // namespace bipedgen::app
