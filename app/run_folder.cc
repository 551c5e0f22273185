#include <bipedgen/app/run_folder.h>

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include <bipedgen/app/cli.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/input_file.h>

namespace bipedgen::app {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string ReadFile(const fs::path& p, const char* hint) {
  FileText f = ReadRegularFile(p.string(), kMaxRunFileBytes);
  if (f.problem != FileProblem::kNone)
    throw InputError({.what = "cannot read the file",
                      .where = p.string(),
                      .expected = fmt::format("a readable file of at most {}", DescribeSize(kMaxRunFileBytes)),
                      .got = DescribeFileProblem(f),
                      .hint = hint});
  return std::move(f.text);
}

ordered_json ReadJson(const fs::path& p, const char* hint) {
  const std::string text = ReadFile(p, hint);
  try {
    return ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError({.what = "not valid JSON",
                      .where = p.string(),
                      .expected = "the JSON that bipedgen wrote",
                      .got = e.what(),
                      .hint = hint});
  }
}

namespace {

// The value at a path of keys, or null where there is none.
const ordered_json& At(const ordered_json& j, std::initializer_list<const char*> path) {
  static const ordered_json kNull;
  const ordered_json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return kNull;
    p = &(*p)[k];
  }
  return *p;
}

[[noreturn]] void Bad(const fs::path& file, const std::string& key, const std::string& expected, const ordered_json& got) {
  throw InputError({.what = "not a file of bipedgen's",
                    .where = fmt::format("{}: key {}", file.string(), key),
                    .expected = expected,
                    .got = got.is_null() ? std::string("no such key") : got.dump(),
                    .hint = "give --from the folder a bipedgen analyze or optimize run wrote"});
}

}  // namespace

std::string JsonString(const ordered_json& j, std::initializer_list<const char*> path) {
  const ordered_json& v = At(j, path);
  return v.is_string() ? v.get<std::string>() : std::string();
}

std::string RecordedInertia(const ordered_json& inputs, const std::string& given) {
  if (given != CommonOptions{}.inertia) return given;
  return JsonString(inputs, {"robot", "inertia"}) == "rigid" ? "rigid" : given;
}

RunInputs ReadRunInputs(const fs::path& dir, const CommonOptions& common, const PipelineOptions& pipeline) {
  const char* hint = "give --from the folder a bipedgen analyze or optimize run wrote (inputs.json, analysis.json)";
  if (!fs::is_directory(dir))
    throw InputError({.what = "not a folder", .where = dir.string(), .expected = "a run's output folder",
                      .got = fs::exists(dir) ? "a file" : "nothing there", .hint = hint});
  RunInputs r;
  const fs::path inputs_path = dir / "inputs.json", analysis_path = dir / "analysis.json";
  const ordered_json inputs = ReadJson(inputs_path, hint);
  const ordered_json analysis = ReadJson(analysis_path, hint);
  r.read = {inputs_path, analysis_path};

  r.common = common;
  const std::string urdf = JsonString(inputs, {"robot", "urdf"});
  const std::string roles = JsonString(inputs, {"robot", "roles"});
  const std::string gait = JsonString(inputs, {"gait", "source"});
  if (urdf.empty()) Bad(inputs_path, "robot.urdf", "the URDF's path", At(inputs, {"robot", "urdf"}));
  if (gait.empty()) Bad(inputs_path, "gait.source", "the recording's path", At(inputs, {"gait", "source"}));
  if (common.robot == DefaultRobotPath()) r.common.robot = urdf, r.common.roles = common.roles.empty() ? roles : common.roles;
  if (common.gait == DefaultGaitPath()) r.common.gait = gait;
  r.common.inertia = RecordedInertia(inputs, common.inertia);
  // A knee convention the run was told is told again; a detected one is found again.
  if (common.knee_sign == CommonOptions{}.knee_sign &&
      JsonString(inputs, {"gait", "knee_convention", "decided_by"}) == "option")
    r.common.knee_sign =
        JsonString(inputs, {"gait", "knee_convention", "file"}).starts_with("flexion positive") ? "positive" : "negative";

  // The pipeline as the run had it; runs written before inputs.json carried it
  // have the default pipeline.
  r.pipeline = pipeline;
  const PipelineOptions defaults;
  const ordered_json& p = At(inputs, {"pipeline"});
  // Runs written before --smoothing were smoothed to a fixed 0.1 deg.
  if (pipeline.smoothing == defaults.smoothing) r.pipeline.smoothing = "0.1";
  if (p.is_object()) {
    if (pipeline.time_scale == defaults.time_scale && p.value("time_scale", "").size())
      r.pipeline.time_scale = p.value("time_scale", defaults.time_scale);
    if (pipeline.seconds_per_sample == defaults.seconds_per_sample && p.contains("seconds_per_sample") &&
        p["seconds_per_sample"].is_number())
      r.pipeline.seconds_per_sample = p["seconds_per_sample"].get<double>();
    if (pipeline.zmp == defaults.zmp && p.value("zmp", "").size()) r.pipeline.zmp = p.value("zmp", defaults.zmp);
    if (pipeline.oversample == defaults.oversample && p.contains("oversample") && p["oversample"].is_number_integer())
      r.pipeline.oversample = p["oversample"].get<int>();
    if (pipeline.floor == defaults.floor && (p.value("floor", "") == "flat" || p.value("floor", "") == "recorded"))
      r.pipeline.floor = p.value("floor", defaults.floor);
    if (pipeline.offset_room == defaults.offset_room && p.contains("offset_room_m") && p["offset_room_m"].is_number())
      r.pipeline.offset_room = p["offset_room_m"].get<double>();
    if (pipeline.smoothing == defaults.smoothing && p.contains("smoothing")) {
      const ordered_json& smoothing = p["smoothing"];
      const std::string text = smoothing.is_string() ? smoothing.get<std::string>() : "";
      if (!AutoOrInProblem(text, 0.0, kMaxSmoothingDeg, "an RMS", "deg").empty())
        Bad(inputs_path, "pipeline.smoothing",
            fmt::format("auto or a residual target in 0 to {} deg, as --smoothing takes", kMaxSmoothingDeg), smoothing);
      r.pipeline.smoothing = text;
    }
    // The stride the run walked, which auto may have found by solving.
    if (pipeline.stride_scale == defaults.stride_scale && p.contains("stride_scale_used") &&
        p["stride_scale_used"].is_number())
      r.pipeline.stride_scale = fmt::format("{:.17g}", p["stride_scale_used"].get<double>());
  } else {
    if (pipeline.time_scale == defaults.time_scale && JsonString(analysis, {"time_scale", "mode"}) == "fixed_per_sample") {
      r.pipeline.time_scale = "fixed";
      const ordered_json& sps = At(analysis, {"time_scale", "seconds_per_recorded_sample"});
      if (sps.is_number()) r.pipeline.seconds_per_sample = sps.get<double>();
    }
    if (pipeline.zmp == defaults.zmp && JsonString(analysis, {"sway", "zmp_form"}).rfind("eq6", 0) == 0)
      r.pipeline.zmp = "eq6";
  }

  const ordered_json& amplitude = At(analysis, {"sway", "amplitude_rad"});
  const ordered_json& phase = At(analysis, {"sway", "phase_rad"});
  if (!amplitude.is_array() || amplitude.empty())
    Bad(analysis_path, "sway.amplitude_rad", "a list of amplitudes [rad]", amplitude);
  for (const ordered_json& a : amplitude)
    if (!a.is_number()) Bad(analysis_path, "sway.amplitude_rad", "numbers [rad]", amplitude);
  if (!phase.is_number()) Bad(analysis_path, "sway.phase_rad", "a phase [rad]", phase);
  r.sway.amplitude = amplitude.get<std::vector<double>>();
  r.sway.phase = phase.get<double>();
  const ordered_json& offset = At(analysis, {"sway", "body_offset"});
  if (!offset.is_null()) {
    const ordered_json& x = At(offset, {"x_m"});
    const ordered_json& h = At(offset, {"spacing_s"});
    if (!x.is_array() || x.empty() || !std::all_of(x.begin(), x.end(), [](const ordered_json& v) { return v.is_number(); }))
      Bad(analysis_path, "sway.body_offset.x_m", "the offset's coefficients [m]", x);
    if (!h.is_number() || !(h.get<double>() > 0.0)) Bad(analysis_path, "sway.body_offset.spacing_s", "a knot spacing > 0 s", h);
    r.body_offset = x.get<std::vector<double>>();
    r.body_offset_spacing = h.get<double>();
  }
  const ordered_json& count = At(analysis, {"samples", "count"});
  if (!count.is_number_unsigned()) Bad(analysis_path, "samples.count", "the run's sample count", count);
  r.samples = count.get<std::size_t>();
  return r;
}

void ApplyBodyOffset(const RunInputs& run, runtime::GaitPlan& plan) {
  if (run.body_offset.empty()) return;
  runtime::OffsetSpline b = runtime::ZeroBodyOffset(plan, run.body_offset_spacing);
  b.SetCoefficients(run.body_offset);
  runtime::SetBodyOffset(plan, b);
}

}  // namespace bipedgen::app
