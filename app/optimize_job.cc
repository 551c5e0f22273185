#include <bipedgen/app/optimize_job.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include <bipedgen/model/input_error.h>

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
  }
  // --compare: auto is all for the lateral problem, paper-phase for 2d (a
  // second 2-D solve from phase 0 would double the job for a comparison).
  const std::string compare = o.compare == "auto" ? (o.balance == "2d" ? "paper-phase" : "all") : o.compare;
  r.compare_paper_start = compare == "all";
  r.compare_paper_phase = compare != "none";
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


// The 2-D margin --stride-scale auto shortens the strides for: what the main
// job's walks need to stand in the engine with the centre of pressure spread
// over the sole (docs/simulate.md).
constexpr double kStrideTargetMargin = 0.005;  // [m]

}  // namespace

std::string DescribeAmplitudes(const runtime::SwayParameters& s) {
  if (s.amplitude.size() == 1) return fmt::format("{:.4f} rad ({:.2f} deg)", s.amplitude[0], s.amplitude[0] * kDeg);
  std::string a = "per step";
  for (double v : s.amplitude) a += fmt::format(" {:.4f}", v);
  return a + " rad";
}

std::string DescribeSway(const opt::SwaySolution& s) {
  return fmt::format("amplitude {}, phase {:.4f} rad ({:.1f} deg)", DescribeAmplitudes(s.sway), s.sway.phase,
                     s.sway.phase * kDeg);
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

std::string DescribeFailure(const opt::SwaySolution& s) {
  std::string m = fmt::format("{}: {}\n", opt::ToString(s.report.status),
                              s.report.note.empty() ? s.report.raw_message : s.report.note);
  m += fmt::format("  best found: {}, margin {:+.2f} mm\n", DescribeSway(s), s.margin * 1e3);
  if (!s.worst.empty()) m += "  worst samples:\n";
  for (const opt::WorstSample& w : s.worst)
    m += fmt::format("    t = {:.3f} s  margin {:+.2f} mm  ({}{}{})\n", w.t, w.margin * 1e3,
                     w.double_support ? "double support"
                                      : (w.support == model::Side::kLeft ? "left foot" : "right foot"),
                     w.limited_by.empty() ? "" : "; limited by ", w.limited_by);
  if (!s.offset.empty() && s.report.status == opt::SolveStatus::kInfeasible)
    m += "  to change: the support polygon limits -> a longer or wider foot, or a slower walk "
         "(--time-scale fixed --seconds-per-sample); the offset's room -> a larger --offset-room; "
         "a joint -> its limits, drive speed or effort in the robot file\n";
  if (s.multi_start) m += fmt::format("  starts: {}\n", StartsLine(*s.multi_start));
  m += fmt::format("  solver: {}\n", SolverLine(s));
  if (s.report.status != opt::SolveStatus::kInfeasible)
    m += "  the solver stopped without an answer: raise --max-iterations, or try another --solver or "
         "--phase-start\n";
  return m;
}

OptimizeJob SolveOptimize(const CommonOptions& common, const PipelineOptions& given, const OptimizeOptions& options) {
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
      Inputs next;
      next.robot = in.robot;
      next.biped = in.biped;
      next.gait = in.gait;
      try {
        PlanInputs(next, shorter);
      } catch (const InputError&) {
        break;  // a stride the plan refuses ends the ladder; the best so far stands
      }
      opt::SwayOptimization rn = opt::OptimizeSway(next.plan, o);
      if (better(rn, r)) in = std::move(next), r = std::move(rn);
    }
  OptimizeJob job{std::move(in), pipeline, o, std::move(r), {}, std::nullopt};
  if (job.result.optimum.report.status != opt::SolveStatus::kSolved) return job;
  // No CheckSway: the roll limits are the problem's own rows, met within the
  // solver's tolerance, and a strict check would refuse an optimum 1e-9 rad on a limit.
  job.plan = job.in.plan;
  if (!job.result.optimum.offset.empty()) runtime::SetBodyOffset(job.plan, job.result.optimum.offset);
  job.ws.emplace(job.plan);
  runtime::Analyze(job.plan, job.result.optimum.sway, job.in.form, *job.ws);
  return job;
}

}  // namespace bipedgen::app
