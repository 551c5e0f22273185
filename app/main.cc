// bipedgen: derive, analyze, optimize and report a biped's balanced gait.
// Thin: parses options, calls the libraries, maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/cli.h"
#include "app/pipeline.h"
#include "derive/symbolic/kernel.h"

#ifndef BIPEDGEN_VERSION
#error "BIPEDGEN_VERSION must be defined by the build"
#endif

namespace bipedgen::app {

int Main(int argc, char** argv) {
  CLI::App app{"bipedgen: a biped's balance equations, derived symbolically, emitted as "
               "singularity-free C++ kernels, and its lateral sway optimized so the ZMP stays "
               "in the foot.\nExit codes: 0 ok, 1 internal error, 2 bad input, 3 infeasible, "
               "4 generated code stale, 5 the solver did not converge, 6 the walk falls in simulation."};
  app.set_version_flag("--version", std::string("bipedgen ") + BIPEDGEN_VERSION);
  app.require_subcommand(1);

  CommonOptions analyze_opts;
  PipelineOptions analyze_pipeline;
  AnalyzeOptions analyze_flags;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "run the paper's pipeline on the robot and the gait with a given sway; write out/");
  AddCommonOptions(*analyze, analyze_opts, "out");
  AddPipelineOptions(*analyze, analyze_pipeline);
  analyze->add_option("--amplitude", analyze_flags.amplitude,
                      "sway amplitude th2 [rad]: one, or one per double-support window")
      ->check(FiniteReal())
      ->capture_default_str();
  analyze->add_option("--phase", analyze_flags.phase,
                      "sway phase offset [rad]: 0 puts the largest inclination in mid double support (the "
                      "paper's choice), pi/2 = 1.5708 in mid single support; within +-2 pi")
      ->check(PhaseValue())
      ->capture_default_str();

  CommonOptions optimize_opts;
  PipelineOptions optimize_pipeline;
  OptimizeOptions optimize_flags;
  CLI::App* optimize = app.add_subcommand(
      "optimize", "choose the sway (amplitude and phase of th2 = -th6) that keeps the ZMP inside the support "
                  "polygon with the largest margin; write the optimized joint trajectories and reports to out/");
  AddCommonOptions(*optimize, optimize_opts, "out");
  AddPipelineOptions(*optimize, optimize_pipeline);
  optimize->add_option("--solver", optimize_flags.solver, "ipopt or nlopt")
      ->check(CLI::IsMember({"ipopt", "nlopt"}))
      ->capture_default_str();
  optimize->add_option("--algorithm", optimize_flags.algorithm,
                       "with --solver nlopt: slsqp (default) or mma (gradient-based), cobyla (derivative-free)")
      ->check(CLI::IsMember({"slsqp", "mma", "cobyla"}));
  optimize->add_option("--hessian", optimize_flags.hessian,
                       "with --solver ipopt: quasi-newton (default, L-BFGS) or finite-difference (central differences "
                       "of the exact gradient); no exact Hessian exists")
      ->check(CLI::IsMember({"quasi-newton", "finite-difference", "exact"}));
  optimize->add_option("--objective", optimize_flags.objective,
                       "max-margin: the largest smallest margin; min-amplitude: the smallest sway with --margin")
      ->check(CLI::IsMember({"max-margin", "min-amplitude"}))
      ->capture_default_str();
  optimize->add_option("--margin", optimize_flags.margin, "the margin min-amplitude requires [m]")
      ->check(NonNegativeReal())
      ->capture_default_str();
  optimize->add_flag("--per-step", optimize_flags.per_step, "one amplitude per double-support window");
  optimize->add_option("--polygon", optimize_flags.polygon,
                       "lateral: the ZMP within the support polygon's lateral extent (the paper's criterion); full: "
                       "inside every edge of the 2-D polygon")
      ->check(CLI::IsMember({"lateral", "full"}))
      ->capture_default_str();
  optimize->add_option("--phase-start", optimize_flags.phase_start,
                       "initial sway phase [rad], in [-pi, pi]: pi/2 the half-step phase; the paper's 0 is also run "
                       "and reported")
      ->check(FiniteReal())
      ->capture_default_str();
  optimize->add_option("--amplitude-start", optimize_flags.amplitude_start,
                       "initial sway amplitude [rad], at most the largest the roll joints' limits allow")
      ->check(NonNegativeReal())
      ->capture_default_str();
  optimize->add_option("--max-iterations", optimize_flags.max_iterations,
                       "Ipopt's iteration limit, NLopt's evaluation limit")
      ->transform(IntegerIn(1, 100000000))
      ->capture_default_str();
  optimize->add_option("--balance", optimize_flags.balance,
                       "lateral: the th2 = -th6 sway alone (the paper's problem); 2d: also the body's forward offset "
                       "over the feet, by the legs' IK, against the full polygon (needs --floor flat)")
      ->check(CLI::IsMember({"lateral", "2d"}))
      ->capture_default_str();
  optimize->add_option("--offset-spacing", optimize_flags.offset_spacing,
                       "with --balance 2d: the body offset's knots at most this far apart [s]")
      ->check(PositiveReal())
      ->capture_default_str();
  optimize->add_option("--offset-room", optimize_flags.offset_room,
                       "with --balance 2d: how far the body may move along x [m]; the legs are lowered to reach "
                       "anywhere within it")
      ->check(RealIn(1e-4, 0.2, "m"))
      ->capture_default_str();

  CommonOptions report_opts;
  PipelineOptions report_pipeline;
  ReportOptions report_flags;
  CLI::App* report = app.add_subcommand(
      "report", "write out/report.html (the paper's figures 4-11 and the animation, one offline page) and "
                "out/robot_trajectory.csv beside the URDF, from a run's folder (--from) or a new analysis");
  AddCommonOptions(*report, report_opts, "out");
  AddPipelineOptions(*report, report_pipeline);
  CLI::Option* report_from = report->add_option(
      "--from", report_flags.from,
      "a run's output folder (analysis.csv, analysis.json, and solver.json if any); without it the analysis is run "
      "here with --amplitude and --phase")->check(PathValue());
  report->add_option("--amplitude", report_flags.amplitude,
                     "without --from: sway amplitude th2 [rad], one or one per double-support window")
      ->check(FiniteReal())
      ->capture_default_str()
      ->excludes(report_from);
  report->add_option("--phase", report_flags.phase, "without --from: sway phase offset [rad], within +-2 pi")
      ->check(PhaseValue())
      ->capture_default_str()
      ->excludes(report_from);
  report->add_flag("--no-3d", report_flags.no_3d, "leave out three.js and the 3D view (a smaller page)");
  report->add_option("--js-dir", report_flags.js_dir,
                     "where the Debian packages libjs-chart.js and libjs-three put their files "
                     "(default /usr/share/javascript, or $BIPEDGEN_JS_DIR)")
      ->check(PathValue());

  CommonOptions simulate_opts;
  PipelineOptions simulate_pipeline;
  SimulateOptions simulate_flags;
  CLI::App* simulate = app.add_subcommand(
      "simulate", "replay a run's planned walk in MuJoCo (position servos, a floating robot on a flat floor); write "
                  "sim.csv and sim.json (the verdict: stands, or falls with when, where and why) beside the run");
  AddCommonOptions(*simulate, simulate_opts, "");
  AddPipelineOptions(*simulate, simulate_pipeline);
  CLI::Option* simulate_from =
      simulate->add_option("--from", simulate_flags.from,
                           "a run's output folder (inputs.json, analysis.json): its robot, gait and sway; the results "
                           "go there unless --out says otherwise")
          ->check(PathValue())
          ->capture_default_str();
  simulate->add_option("--amplitude", simulate_flags.amplitude,
                       "instead of --from: analyse here with this sway amplitude [rad], one or one per double-support "
                       "window")
      ->check(FiniteReal())
      ->excludes(simulate_from);
  simulate->add_option("--phase", simulate_flags.phase, "with --amplitude: the sway phase [rad], within +-2 pi")
      ->check(PhaseValue())
      ->capture_default_str()
      ->excludes(simulate_from);
  simulate->add_option("--export-mjcf", simulate_flags.export_mjcf,
                       "write the MuJoCo model (MJCF) with a keyframe per plan sample to this file instead of "
                       "simulating, for MuJoCo's own viewer")
      ->check(PathValue());
  simulate->add_option("--timestep", simulate_flags.timestep, "simulation time step [s], at most 5e-4")
      ->check(PositiveReal())
      ->capture_default_str();
  simulate->add_option("--friction", simulate_flags.friction, "friction coefficient of the soles on the floor")
      ->check(PositiveReal())
      ->capture_default_str();
  simulate->add_option("--fall-tilt", simulate_flags.fall_tilt_deg,
                       "the trunk tilted this far from upright has fallen [deg]")
      ->check(RealIn(1.0, 89.0, "deg"))
      ->capture_default_str();

  CommonOptions derive_opts;
  DeriveOptions derive_flags;
  CLI::App* derive = app.add_subcommand(
      "derive", "derive the balance equations for the robot and emit the kernels: the paper's robot into generated/, "
      "any other robot as a CMake package into --out");
  AddCommonOptions(*derive, derive_opts, "generated");
  AddDeriveOptions(*derive, derive_flags);
  // The (5)-(6) distance is shown along the default gait with the half-step sway.
  derive_flags.walk = [](const CommonOptions& c) { return WalkForComparison(c, {{0.2}, 1.5707963267948966}); };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : ToInt(ExitCode::kBadInput);
  }

  return RunReportingErrors("bipedgen", [&] {
    if (*analyze) return RunAnalyze(analyze_opts, analyze_pipeline, analyze_flags);
    if (*optimize) return RunOptimize(optimize_opts, optimize_pipeline, optimize_flags);
    if (*report) return RunReport(report_opts, report_pipeline, report_flags);
    if (*simulate) return RunSimulate(simulate_opts, simulate_pipeline, simulate_flags);
    return RunDerive(derive_opts, derive_flags);
  });
}

}  // namespace bipedgen::app

int main(int argc, char** argv) {
  bipedgen::symbolic::KeepLargeBuffersMapped();  // derive emits kernels one after another
  return bipedgen::app::Main(argc, argv);
}
