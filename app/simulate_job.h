// What bipedgen simulate hands the engine, shared with the Python module: the
// options on the library's terms and a plan's walk as the planned motion.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/simulate/simulation.h>

namespace bipedgen::app {

// The walk simulate replays: a run's folder (options.from, its inputs.json
// and analysis.json) or, with options.amplitude, an analysis here. Throws
// InputError for a folder whose plan no longer matches it.
struct PlanToSimulate {
  Inputs in;                 // the plan with the run's body offset
  PipelineOptions pipeline;  // the run's
  runtime::SwayParameters sway;
  std::optional<runtime::Workspace> ws;     // the plan analysed with the sway
  std::vector<std::filesystem::path> read;  // the files read
};
PlanToSimulate LoadPlanToSimulate(const CommonOptions& common, const PipelineOptions& pipeline,
                                  const SimulateOptions& options);

simulate::SimulationOptions ToSimulationOptions(const SimulateOptions& options);

// The analysed samples and the reference the servos track (the plan's joints
// with the sway). It refers to plan and sway, which must outlive it.
simulate::PlannedMotion PlannedMotionOf(const runtime::GaitPlan& plan, const runtime::SwayParameters& sway,
                                        const runtime::Workspace& ws, runtime::ZmpForm form);

}  // namespace bipedgen::app
