// What bipedgen simulate hands the engine, shared with the Python module: the
// options on the library's terms and a plan's walk as the planned motion.
#pragma once

#include "app/commands.h"
#include "runtime/analysis.h"
#include "simulate/simulation.h"

namespace bipedgen::app {

simulate::SimulationOptions ToSimulationOptions(const SimulateOptions& options);

// The analysed samples and the reference the servos track (the plan's joints
// with the sway). It refers to plan and sway, which must outlive it.
simulate::PlannedMotion PlannedMotionOf(const runtime::GaitPlan& plan, const runtime::SwayParameters& sway,
                                        const runtime::Workspace& ws, runtime::ZmpForm form);

}  // namespace bipedgen::app
