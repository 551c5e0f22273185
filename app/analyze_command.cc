#include <fmt/format.h>

#include <cstdio>

#include "app/commands.h"
#include "app/input_summary.h"
#include "app/output_files.h"
#include "model/robot_loader.h"
#include "runtime/gait_io.h"

namespace bipedgen::app {

ExitCode RunAnalyze(const CommonOptions& common) {
  const model::RobotModel robot = model::LoadRobot(common.robot, common.roles);
  runtime::GaitReadOptions read;
  read.csv_angle_unit =
      common.csv_angle_unit == "rad" ? runtime::AngleUnit::kRadians : runtime::AngleUnit::kDegrees;
  const runtime::GaitRecording gait = runtime::ReadGait(common.gait, read);

  nlohmann::ordered_json summary = {{"robot", SummariseRobot(robot)}, {"gait", SummariseGait(gait)}};
  OutputSet out(common.out, {robot.urdf_path, robot.roles_path, gait.source});
  out.Add("inputs.json", summary.dump(2) + "\n");
  const auto written = out.Commit();
  if (!common.quiet) {
    std::fputs(FormatInputSummary(robot, gait).c_str(), stdout);
    for (const auto& p : written) std::printf("wrote  %s\n", p.string().c_str());
  }
  return ExitCode::kOk;
}

}  // namespace bipedgen::app
