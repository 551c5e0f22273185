// The optimize command's work without its files and terminal output: the
// options mapped onto the library, the solve, the stride ladder, and the
// optimum's analysis. Shared by bipedgen optimize and the Python module.
#pragma once

#include <optional>
#include <string>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/optimize/sway_optimizer.h>
#include <bipedgen/runtime/analysis.h>

namespace bipedgen::app {

struct OptimizeJob {
  Inputs in;                  // the plan the optimum was found on (after the stride ladder)
  PipelineOptions pipeline;   // as used (the 2-D balance sets offset_room)
  optimize::SwayOptimizeOptions options;
  optimize::SwayOptimization result;
  // Solved only: the plan with the optimum's body offset, and its analysis.
  runtime::GaitPlan plan;
  std::optional<runtime::Workspace> ws;
  bool solved() const { return ws.has_value(); }
};

// Throws InputError for options that do not fit together or the inputs.
OptimizeJob SolveOptimize(const CommonOptions& common, const PipelineOptions& pipeline, const OptimizeOptions& options);

// Why an unsolved job has nothing to show: status, best found, worst samples,
// what to change; the lines bipedgen optimize prints before "nothing written".
std::string DescribeFailure(const optimize::SwaySolution& s);

// One line each: the multi-start and the solver's report.
std::string StartsLine(const optimize::MultiStartReport& m);
std::string SolverLine(const optimize::SwaySolution& s);
std::string DescribeSway(const optimize::SwaySolution& s);
std::string DescribeAmplitudes(const runtime::SwayParameters& s);

}  // namespace bipedgen::app
