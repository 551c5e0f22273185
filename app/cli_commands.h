// The options of analyze, optimize and simulate with their checks: shared by
// the bipedgen command and the Python module, which parses its keyword
// arguments through them (python/src/options.cc), so both refuse alike.
#pragma once

#include <CLI/CLI.hpp>

#include <bipedgen/app/commands.h>

namespace bipedgen::app {

void AddAnalyzeOptions(CLI::App& cmd, AnalyzeOptions& o);
void AddOptimizeOptions(CLI::App& cmd, OptimizeOptions& o);
void AddSimulateOptions(CLI::App& cmd, SimulateOptions& o);

}  // namespace bipedgen::app
