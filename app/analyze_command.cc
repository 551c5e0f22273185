#include <fmt/format.h>

#include <cstdio>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/input_summary.h>
#include <bipedgen/app/output_files.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/runtime/analysis_output.h>

namespace bipedgen::app {

ExitCode RunAnalyze(const CommonOptions& common, const PipelineOptions& pipeline, const AnalyzeOptions& options) {
  const Inputs in = LoadInputs(common, pipeline);
  const runtime::SwayParameters sway{options.amplitude, options.phase};
  CheckSway(in, sway);
  runtime::Workspace ws(in.plan);
  runtime::Analyze(in.plan, sway, in.form, ws);

  const nlohmann::ordered_json inputs = InputsJson(in, pipeline);
  const std::string summary = runtime::AnalysisSummaryJson({in.plan, ws, sway, in.form});
  OutputSet out(common.out, {in.robot.urdf_path, in.robot.roles_path, in.gait.source}, OutputFolder::kReplaceRun);
  out.Add("inputs.json", inputs.dump(2) + "\n");
  out.Add("analysis.csv", runtime::AnalysisCsv(in.plan, ws));
  out.Add("analysis.json", summary);
  const auto written = out.Commit();
  if (!common.quiet) {
    std::fputs(FormatInputSummary(in.robot, in.gait).c_str(), stdout);
    std::fputs(FormatAnalysisSummary(in, ws).c_str(), stdout);
    for (const auto& p : written) std::printf("wrote  %s\n", p.string().c_str());
  }
  return ExitCode::kOk;
}

}  // namespace bipedgen::app
