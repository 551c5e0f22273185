// Command-line pieces shared by bipedgen and bipedgen-derive: the common
// options, the shipped defaults, and the mapping of errors to exit codes.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "app/commands.h"

namespace bipedgen::app {

void AddCommonOptions(CLI::App& cmd, CommonOptions& o, const std::string& default_out);
void AddPipelineOptions(CLI::App& cmd, PipelineOptions& o);
void AddDeriveOptions(CLI::App& cmd, DeriveOptions& o);

// Runs a command: InputError -> exit 2 with its message, any other exception
// -> exit 1 (internal error); prints "<program>: error: ..." to stderr.
int RunReportingErrors(const std::string& program, const std::function<ExitCode()>& command);

}  // namespace bipedgen::app
