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

#include "app/commands.h"
#include "app/input_summary.h"
#include "app/output_files.h"
#include "app/pipeline.h"
#include "model/input_error.h"
#include "optimize/sway_optimizer.h"
#include "optimize/sway_output.h"
#include "runtime/analysis_output.h"

namespace bipedgen::app {
namespace {

namespace opt = bipedgen::optimize;
constexpr double kDeg = 180.0 / std::numbers::pi;

opt::SwayOptimizeOptions ToLibrary(const OptimizeOptions& o, runtime::ZmpForm form) {
  const bool ipopt = o.solver == "ipopt";
  if (ipopt && !o.algorithm.empty())
    throw InputError({.what = "--algorithm applies to NLopt only",
                      .where = "--algorithm",
                      .expected = "--solver nlopt with --algorithm slsqp|mma|cobyla",
                      .got = fmt::format("--solver ipopt --algorithm {}", o.algorithm),
                      .hint = "add --solver nlopt, or drop --algorithm"});
  if (!ipopt && !o.hessian.empty())
    throw InputError({.what = "--hessian applies to Ipopt only",
                      .where = "--hessian",
                      .expected = "--solver ipopt",
                      .got = fmt::format("--solver {} --hessian {}", o.solver, o.hessian),
                      .hint = "drop --hessian"});
  if (o.hessian == "exact")
    throw InputError({.what = "no exact Hessian is available",
                      .where = "--hessian",
                      .expected = "quasi-newton or finite-difference",
                      .got = "exact",
                      .hint = "the generated kernels give exact first derivatives only; finite-difference takes "
                              "central differences of the exact gradient (not exact)"});
  opt::SwayOptimizeOptions r;
  opt::SwayProblemOptions& p = r.problem;
  p.objective = o.objective == "min-amplitude" ? opt::SwayObjective::kMinAmplitude : opt::SwayObjective::kMaxMargin;
  p.polygon = o.polygon == "full" ? opt::SupportPolygon::kFull : opt::SupportPolygon::kLateral;
  p.form = form;
  p.per_step = o.per_step;
  p.required_margin = o.margin;
  p.start_amplitude = {o.amplitude_start};
  p.start_phase = o.phase_start;
  if (o.balance == "2d") {
    p.polygon = opt::SupportPolygon::kFull;
    p.offset_spacing = o.offset_spacing;
    r.compare_paper_start = false;  // a second 2-D solve would double the job for a comparison
  }
  r.solver.backend = ipopt ? opt::Backend::kIpopt : opt::Backend::kNlopt;
  r.solver.ipopt.max_iterations = o.max_iterations;
  r.solver.ipopt.hessian =
      o.hessian == "finite-difference" ? opt::IpoptHessian::kFiniteDifference : opt::IpoptHessian::kLimitedMemory;
  r.solver.nlopt.max_evaluations = o.max_iterations;
  r.solver.nlopt.algorithm = o.algorithm == "mma"      ? opt::NloptAlgorithm::kMma
                             : o.algorithm == "cobyla" ? opt::NloptAlgorithm::kCobyla
                                                       : opt::NloptAlgorithm::kSlsqp;
  return r;
}

std::string Amplitudes(const runtime::SwayParameters& s) {
  if (s.amplitude.size() == 1) return fmt::format("{:.4f} rad ({:.2f} deg)", s.amplitude[0], s.amplitude[0] * kDeg);
  std::string a = "per step";
  for (double v : s.amplitude) a += fmt::format(" {:.4f}", v);
  return a + " rad";
}

std::string Sway(const opt::SwaySolution& s) {
  return fmt::format("amplitude {}, phase {:.4f} rad ({:.1f} deg)", Amplitudes(s.sway), s.sway.phase,
                     s.sway.phase * kDeg);
}

std::string Where(const opt::SwaySolution& s) {
  return s.worst.empty() ? std::string() : fmt::format(" at t = {:.3f} s", s.worst.front().t);
}

std::string SolverLine(const opt::SwaySolution& s) {
  const opt::SolveReport& r = s.report;
  std::string line = fmt::format("{} ({}): {} ({}, code {})", r.solver, r.algorithm, opt::ToString(r.status),
                                 r.raw_message, r.raw_code);
  if (r.iterations >= 0) line += fmt::format(", {} iterations", r.iterations);
  line += fmt::format(", {} evaluations, {:.1f} ms", r.evaluations, r.seconds * 1e3);
  if (s.working_set_rounds > 0)
    line += fmt::format("; working set {} of {} rows, {} round{}", s.working_set_rows, s.constraints,
                        s.working_set_rounds, s.working_set_rounds == 1 ? "" : "s");
  return line;
}

// The multi-start in a line: how many starts, which won.
std::string StartsLine(const opt::MultiStartReport& m) {
  const opt::SwayStart& won = m.starts[m.best];
  const auto fallbacks = std::count_if(m.starts.begin(), m.starts.end(), [](const opt::SwayStart& t) { return t.fallback; });
  std::string line = fmt::format("{} tried on {} (the given one, {} seeded by a scan of {} phases{}), {:.1f} ms: ",
                                 m.starts.size(), m.problem, m.starts.size() - 1 - fallbacks, m.scan.phase.size(),
                                 fallbacks > 0 ? fmt::format(", {} fallbacks", fallbacks) : std::string(),
                                 m.seconds * 1e3);
  const char* verb = won.status == opt::SolveStatus::kSolved ? "won" : "came closest";
  if (m.best == 0) return line + fmt::format("the given start {}", verb);
  const opt::SwayStart& given = m.starts[0];
  return line + fmt::format("start {} {} (amplitude {:.4f} rad, phase {:.4f} rad: {:+.2f} mm); the given start ended "
                            "{} at {:+.2f} mm",
                            m.best + 1, verb, won.start_amplitude[0], won.start_phase, won.margin * 1e3,
                            opt::ToString(given.status), given.margin * 1e3);
}

// Why there is nothing to write: to stderr, also with --quiet.
void ReportFailure(const opt::SwaySolution& s, const std::string& out) {
  std::fprintf(stderr, "bipedgen optimize: %s: %s\n", std::string(opt::ToString(s.report.status)).c_str(),
               s.report.note.empty() ? s.report.raw_message.c_str() : s.report.note.c_str());
  std::fprintf(stderr, "  best found: %s, margin %+.2f mm\n", Sway(s).c_str(), s.margin * 1e3);
  if (!s.worst.empty()) std::fprintf(stderr, "  worst samples:\n");
  for (const opt::WorstSample& w : s.worst)
    std::fprintf(stderr, "    t = %.3f s  margin %+.2f mm  (%s%s%s)\n", w.t, w.margin * 1e3,
                 w.double_support ? "double support" : (w.support == 0 ? "left foot" : "right foot"),
                 w.limited_by.empty() ? "" : "; limited by ", w.limited_by.c_str());
  if (!s.offset.empty() && s.report.status == opt::SolveStatus::kInfeasible)
    std::fprintf(stderr, "  to change: the support polygon limits -> a longer or wider foot, or a slower walk "
                         "(--time-scale fixed --seconds-per-sample); the offset's room -> a larger --offset-room; "
                         "a joint -> its limits or drive speed in the robot file\n");
  if (s.multi_start) std::fprintf(stderr, "  starts: %s\n", StartsLine(*s.multi_start).c_str());
  std::fprintf(stderr, "  solver: %s\n", SolverLine(s).c_str());
  if (s.report.status != opt::SolveStatus::kInfeasible)
    std::fprintf(stderr, "  the solver stopped without an answer: raise --max-iterations, or try another --solver or "
                         "--phase-start\n");
  std::fprintf(stderr, "  nothing written to %s\n", out.c_str());
}

std::string Summary(const opt::SwayOptimization& r, const opt::SwayOptimizeOptions& o, const runtime::GaitPlan& plan,
                    const runtime::Workspace& ws, const runtime::JointNames& names) {
  const opt::SwaySolution& best = r.optimum;
  const char* kind = o.problem.polygon == opt::SupportPolygon::kLateral ? "lateral" : "2-D";
  std::string s;
  s += fmt::format("optimum  {}: {} margin {:+.2f} mm{}\n", Sway(best), kind, best.margin * 1e3, Where(best));
  if (r.paper_phase) {
    const opt::SwaySolution& p = *r.paper_phase;
    s += fmt::format("paper    phase fixed at 0 (the paper's), amplitude optimised: {}, best lateral margin "
                     "{:+.2f} mm{}{}\n",
                     Amplitudes(p.sway), p.margin * 1e3, Where(p), p.margin < 0 ? ": no amplitude keeps it positive" : "");
  }
  if (r.from_paper_start) {
    const opt::SwaySolution& p = *r.from_paper_start;
    const bool same = std::abs(p.margin - best.margin) < 1e-6;
    s += fmt::format("start    from phase 0 alone: {}: {}, margin {:+.2f} mm{}\n", opt::ToString(p.report.status), Sway(p),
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
  if (best.multi_start) s += fmt::format("starts   {}\n", StartsLine(*best.multi_start));
  s += fmt::format("solver   {}\n", SolverLine(best));
  return s;
}

}  // namespace

// The 2-D margin --stride-scale auto shortens the strides for: what the main
// job's walks need to stand in the engine with the centre of pressure spread
// over the sole (docs/simulate.md).
constexpr double kStrideTargetMargin = 0.005;  // [m]

ExitCode RunOptimize(const CommonOptions& common, const PipelineOptions& given, const OptimizeOptions& options) {
  PipelineOptions pipeline = given;
  if (options.balance == "2d") {
    if (pipeline.floor != "flat")
      throw InputError({.what = "the 2-D balance needs the flat floor",
                        .where = "--balance 2d",
                        .expected = "--floor flat",
                        .got = fmt::format("--floor {}", pipeline.floor),
                        .hint = "the body moves over feet that keep their paths on a flat floor: add --floor flat"});
    pipeline.offset_room = options.offset_room;
  }
  Inputs in = LoadInputs(common, pipeline);
  const opt::SwayOptimizeOptions o = ToLibrary(options, in.form);
  // Refused for both solvers alike, before either runs: NLopt fails on a start
  // outside the bounds, Ipopt would move it inside unsaid.
  if (const double a_max = opt::MaxSwayAmplitude(in.plan); options.amplitude_start > a_max)
    throw InputError({.what = "start amplitude outside the amplitude bounds",
                      .where = "--amplitude-start",
                      .expected = fmt::format("0 to {:.4f} rad (the largest |th2| the roll joints' limits allow)", a_max),
                      .got = fmt::format("{:.6g} rad", options.amplitude_start),
                      .hint = "use 0.1, the default"});
  opt::SwayOptimization r = opt::OptimizeSway(in.plan, o);
  // --stride-scale auto on the flat floor: shorter strides, down the ladder,
  // while no sway is found to balance the walk (infeasible, or stalled at a
  // point that violates the constraints) or, maximising the margin, while it
  // stays below kStrideTargetMargin; the best solved one is kept.
  const auto short_of_target = [&](const opt::SwayOptimization& x) {
    const opt::SolveStatus status = x.optimum.report.status;
    if (status == opt::SolveStatus::kInfeasible || status == opt::SolveStatus::kStalled) return true;
    return status == opt::SolveStatus::kSolved && o.problem.objective == opt::SwayObjective::kMaxMargin &&
           x.optimum.margin < kStrideTargetMargin;
  };
  const auto better = [](const opt::SwayOptimization& a, const opt::SwayOptimization& b) {
    const bool a_ok = a.optimum.report.status == opt::SolveStatus::kSolved;
    const bool b_ok = b.optimum.report.status == opt::SolveStatus::kSolved;
    return a_ok != b_ok ? a_ok : a.optimum.margin > b.optimum.margin;
  };
  if (pipeline.stride_scale == "auto" && pipeline.floor == "flat")
    for (const double s : runtime::kStrideLadder) {
      if (!short_of_target(r)) break;
      if (s >= in.plan.stride_scale) continue;
      PipelineOptions shorter = pipeline;
      shorter.stride_scale = fmt::format("{}", s);
      CommonOptions again = common;
      again.quiet = true;  // its warnings were given
      Inputs next;
      try {
        next = LoadInputs(again, shorter);
      } catch (const InputError&) {
        break;  // a stride the plan refuses ends the ladder; the best so far stands
      }
      opt::SwayOptimization rn = opt::OptimizeSway(next.plan, o);
      if (better(rn, r)) in = std::move(next), r = std::move(rn);
    }
  if (r.optimum.report.status != opt::SolveStatus::kSolved) {
    ReportFailure(r.optimum, common.out);
    // Infeasible is an answer about the problem; an iteration limit, a stall
    // or a failure says nothing about it, and a retry may solve it.
    return r.optimum.report.status == opt::SolveStatus::kInfeasible ? ExitCode::kInfeasible
                                                                     : ExitCode::kNotConverged;
  }
  // No CheckSway: the roll limits are the problem's own rows, met within the
  // solver's tolerance, and a strict check would refuse an optimum 1e-9 rad on a limit.
  const runtime::SwayParameters& sway = r.optimum.sway;
  runtime::GaitPlan plan = in.plan;
  if (!r.optimum.offset.empty()) runtime::SetBodyOffset(plan, r.optimum.offset);
  runtime::Workspace ws(plan);
  runtime::Analyze(plan, sway, in.form, ws);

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
