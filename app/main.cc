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

#ifndef BIPEDGEN_VERSION
#error "BIPEDGEN_VERSION must be defined by the build"
#endif

namespace bipedgen::app {

int Main(int argc, char** argv) {
  CLI::App app{"bipedgen: a biped's balance equations, derived symbolically, emitted as "
               "singularity-free C++ kernels, and its lateral sway optimized so the ZMP stays "
               "in the foot.\nExit codes: 0 ok, 1 internal error, 2 bad input, 3 infeasible, "
               "4 generated code stale."};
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
      ->capture_default_str();
  analyze->add_option("--phase", analyze_flags.phase,
                      "sway phase offset [rad]: 0 puts the largest inclination in mid double support (the "
                      "paper's choice), pi/2 = 1.5708 in mid single support")
      ->capture_default_str();

  CommonOptions derive_opts;
  DeriveOptions derive_flags;
  CLI::App* derive = app.add_subcommand(
      "derive", "derive the balance equations for the robot and emit the kernels into generated/");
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
    return RunDerive(derive_opts, derive_flags);
  });
}

}  // namespace bipedgen::app

int main(int argc, char** argv) { return bipedgen::app::Main(argc, argv); }
