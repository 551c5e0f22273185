// bipedgen-derive: the derive subcommand alone, built without the runtime, so
// generated/ can be regenerated even when the runtime does not compile against
// the kernels it has (after a change of the derivation's interface).
#include <CLI/CLI.hpp>

#include <bipedgen/app/cli.h>
#include <bipedgen/app/commands.h>
#include <bipedgen/derive/symbolic/kernel.h>

int main(int argc, char** argv) {
  using namespace bipedgen::app;
  bipedgen::symbolic::KeepLargeBuffersMapped();
  CLI::App app{"bipedgen-derive: derive the balance equations and emit the kernels (same as 'bipedgen derive')"};
  CommonOptions common;
  DeriveOptions options;
  AddCommonOptions(app, common, "generated");
  AddDeriveOptions(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : ToInt(ExitCode::kBadInput);
  }
  return RunReportingErrors("bipedgen-derive", [&] { return RunDerive(common, options); });
}
