// bipedgen: derive, analyze, optimize and report a biped's balanced gait.
// Thin: parses options, calls the libraries, maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/exit_codes.h>
#include <bipedgen/app/cli.h>
#include <bipedgen/app/cli_commands.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/derive/symbolic/kernel.h>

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
  AddAnalyzeOptions(*analyze, analyze_flags);

  CommonOptions optimize_opts;
  PipelineOptions optimize_pipeline;
  OptimizeOptions optimize_flags;
  CLI::App* optimize = app.add_subcommand(
      "optimize", "choose the sway (amplitude and phase of th2 = -th6) that keeps the ZMP inside the support "
                  "polygon with the largest margin; write the optimized joint trajectories and reports to out/");
  AddCommonOptions(*optimize, optimize_opts, "out");
  AddPipelineOptions(*optimize, optimize_pipeline);
  AddOptimizeOptions(*optimize, optimize_flags);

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
  AddSimulateOptions(*simulate, simulate_flags);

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
