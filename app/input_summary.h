// A summary of the validated inputs: what was loaded, in numbers a person can
// check against the robot file and the recording.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include <bipedgen/model/rigid_inertia.h>
#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::app {

// The robot as loaded, and the inertia model its kernels take (--inertia).
nlohmann::ordered_json SummariseRobot(const model::RobotModel& robot, model::InertiaModel inertia);
nlohmann::ordered_json SummariseGait(const runtime::GaitRecording& gait);

struct PipelineOptions;
struct Inputs;
// inputs.json: the robot, the gait and the pipeline's options, so that a later
// command (report, simulate) can rebuild the same plan from the run's folder.
nlohmann::ordered_json InputsJson(const Inputs& in, const PipelineOptions& pipeline);

// A few lines for the terminal.
std::string FormatInputSummary(const model::RobotModel& robot, const runtime::GaitRecording& gait);

// The walk in a few lines: time scale, steps, margins, forces.
std::string FormatAnalysisSummary(const Inputs& in, const runtime::Workspace& ws);

}  // namespace bipedgen::app
