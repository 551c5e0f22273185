// Reading back a run's folder (what analyze or optimize wrote): its files as
// text and JSON, and the inputs that rebuild the run's plan and sway.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include <bipedgen/app/commands.h>
#include <bipedgen/runtime/analysis.h>
#include <bipedgen/runtime/sway.h>

namespace bipedgen::app {

// Throws InputError (with the hint) when the file is missing or unreadable.
std::string ReadFile(const std::filesystem::path& p, const char* hint);
// Throws InputError when the file is not valid JSON.
nlohmann::ordered_json ReadJson(const std::filesystem::path& p, const char* hint);
// The string at a path of keys, or "" where there is none.
std::string JsonString(const nlohmann::ordered_json& j, std::initializer_list<const char*> path);
// --inertia as the run had it (inputs.json's robot.inertia), unless `given` is
// not the default.
std::string RecordedInertia(const nlohmann::ordered_json& inputs, const std::string& given);

struct RunInputs {
  CommonOptions common;      // robot, roles and gait as the run had them (options given here win)
  PipelineOptions pipeline;  // the run's time scale, ZMP form and oversampling
  runtime::SwayParameters sway;
  std::vector<double> body_offset;  // the body offset's coefficients [m] (analysis.json); empty: none
  double body_offset_spacing = 0.0;  // [s]
  std::size_t samples = 0;   // the run's sample count (analysis.json)
  std::vector<std::filesystem::path> read;  // the files read
};

// From dir's inputs.json and analysis.json. A --robot or --gait other than
// the default overrides the run's; pipeline options other than the defaults
// override the run's. Throws InputError for a folder without those files.
RunInputs ReadRunInputs(const std::filesystem::path& dir, const CommonOptions& common, const PipelineOptions& pipeline);

// The run's body offset on plan (a no-op without one). Throws InputError when
// it does not fit the plan (another gait or time scale).
void ApplyBodyOffset(const RunInputs& run, runtime::GaitPlan& plan);

}  // namespace bipedgen::app
