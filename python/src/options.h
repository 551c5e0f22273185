// A command's options as the bipedgen command parses them: Python's keyword
// arguments arrive as the command line's arguments and pass the same checks.
#pragma once

#include <string>
#include <vector>

#include <bipedgen/app/commands.h>

namespace bipedgen::python {

struct Options {
  std::string command;  // analyze, optimize or simulate
  app::CommonOptions common;
  app::PipelineOptions pipeline;
  app::AnalyzeOptions analyze;
  app::OptimizeOptions optimize;
  app::SimulateOptions simulate;
};

// Throws InputError with CLI11's message for an option it refuses.
Options ParseOptions(const std::string& command, const std::vector<std::string>& args);

}  // namespace bipedgen::python
