// Loading the inputs and planning the gait, shared by analyze and optimize.
#pragma once

#include <string>

#include <bipedgen/app/commands.h>
#include <bipedgen/derive/biped/paper.h>
#include <bipedgen/model/rigid_inertia.h>
#include <bipedgen/model/robot_model.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::app {

struct Inputs {
  model::RobotModel robot;
  model::InertiaModel inertia = model::InertiaModel::kPoint;  // the kernels' (--inertia)
  runtime::BipedModel biped;  // the robot's kernels and values (LoadRobotKernels)
  runtime::GaitRecording gait;
  runtime::GaitPlan plan;
  runtime::ZmpForm form = runtime::ZmpForm::kPointMasses;
};

// The gait readers' options from the command's (--csv-angle-unit, --knee-sign, --bvh-map).
runtime::GaitReadOptions GaitReadOptionsOf(const CommonOptions& common);
// The planner's options from the pipeline's; the drive limit from the robot.
runtime::PlanOptions PlanOptionsOf(const PipelineOptions& pipeline, const model::RobotModel& robot);

// Loads the robot, its kernels (compiled and cached for a robot without the
// paper's layout, app/robot_kernels.h) and the gait, and plans; says on
// stderr (unless quiet) when it compiled kernels, and warns of brief touches.
Inputs LoadInputs(const CommonOptions& common, const PipelineOptions& pipeline);
// The plan (and ZMP form) of in's robot, kernels and gait for other pipeline
// options, without reading the files again. Throws InputError as PlanGait does.
void PlanInputs(Inputs& in, const PipelineOptions& pipeline);

// The warning for the retargeting's ankles stopped at their limits: how many
// samples, the largest tilt, where.
std::string DescribeAnkleStop(const Inputs& in);

// The warning for a plan's brief touches: which foot, when, and what they count as.
std::string DescribeBriefTouches(const runtime::Phases& phases);

// The default gait with the given sway, as the paper comparison's walk.
biped::WalkSamples WalkForComparison(const CommonOptions& common, const runtime::SwayParameters& sway);

// Validates a sway against the plan: finite values, amplitude count, roll
// joint limits.
void CheckSway(const Inputs& in, const runtime::SwayParameters& sway);

}  // namespace bipedgen::app
