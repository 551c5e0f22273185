// bipedgen report: the paper's figures and the animation in one page, from a
// run's files (--from DIR) or from an analysis done here; and the joint
// trajectories beside the URDF for replay in other robot tools.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <bipedgen/app/commands.h>
#include <bipedgen/app/input_summary.h>
#include <bipedgen/app/output_files.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/app/report/column_table.h>
#include <bipedgen/app/report/report_data.h>
#include <bipedgen/app/report/report_page.h>
#include <bipedgen/app/run_folder.h>
#include <bipedgen/model/input_error.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/runtime/analysis_output.h>
#include <bipedgen/runtime/motion.h>

#ifndef BIPEDGEN_VERSION
#error "BIPEDGEN_VERSION must be defined by the build"
#endif

namespace bipedgen::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using report::ColumnTable;

report::RobotInfo Describe(const model::RobotModel& robot) {
  report::RobotInfo r;
  r.name = robot.name;
  r.urdf_path = robot.urdf_path;
  r.joint_names = runtime::JointNamesOf(robot);
  for (int j = 0; j < 2; ++j) r.foot[j] = {robot.legs[j].foot.length_x, robot.legs[j].foot.width_y};
  return r;
}

// Runs the analysis and returns its CSV text (as analysis.csv holds it).
std::string AnalysisCsvText(const Inputs& in, const runtime::SwayParameters& sway) {
  runtime::Workspace ws(in.plan);
  runtime::Analyze(in.plan, sway, in.form, ws);
  return runtime::AnalysisCsv(in.plan, ws);
}

bool SameTimes(const ColumnTable& a, const ColumnTable& b) {
  if (a.rows() != b.rows()) return false;
  const auto& ta = a.At("t_s");
  const auto& tb = b.At("t_s");
  for (std::size_t i = 0; i < ta.size(); ++i)
    if (std::abs(ta[i] - tb[i]) > 1e-9 * std::max(1.0, std::abs(ta[i]))) return false;
  return true;
}

void CheckTables(const report::ReportInputs& in) {
  report::RequireColumns(in.run, report::RequiredRunColumns(), "the columns of bipedgen's analysis.csv");
  if (in.unbalanced)
    report::RequireColumns(*in.unbalanced, report::RequiredUnbalancedColumns(),
                           "the columns of bipedgen's analysis.csv (the unbalanced case)");
}

// The unbalanced case for a run read from files: the run's folder may hold it
// (a report wrote it there); otherwise it is computed from the robot and gait
// the run used (its inputs.json, unless --robot/--gait say otherwise) with the
// run's time scale and ZMP form, and checked to have the run's sample times.
std::optional<ColumnTable> UnbalancedForRun(const fs::path& dir, const CommonOptions& common,
                                            const PipelineOptions& pipeline, const ordered_json& summary,
                                            const std::optional<ordered_json>& inputs, const ColumnTable& run,
                                            std::vector<std::string>& notes, std::string& computed_csv,
                                            std::vector<fs::path>& read) {
  const fs::path stored = dir / "analysis_unbalanced.csv";
  if (fs::is_regular_file(stored)) {
    ColumnTable t = report::ReadColumnTable(stored.string());
    if (!SameTimes(t, run)) notes.push_back(stored.string() + " has other sample times than the run; fig. 5 and 7a show it on its own times.");
    return t;
  }
  CommonOptions c = common;
  if (inputs) {
    const std::string urdf = JsonString(*inputs, {"robot", "urdf"});
    const std::string roles = JsonString(*inputs, {"robot", "roles"});
    const std::string gait = JsonString(*inputs, {"gait", "source"});
    if (c.robot == DefaultRobotPath() && !urdf.empty()) c.robot = urdf, c.roles = c.roles.empty() ? roles : c.roles;
    if (c.gait == DefaultGaitPath() && !gait.empty()) c.gait = gait;
    c.inertia = RecordedInertia(*inputs, c.inertia);
  }
  PipelineOptions p = pipeline;
  const PipelineOptions defaults;
  if (p.time_scale == defaults.time_scale && p.seconds_per_sample == defaults.seconds_per_sample &&
      JsonString(summary, {"time_scale", "mode"}) == "fixed_per_sample") {
    p.time_scale = "fixed";
    const auto& ts = summary["time_scale"];
    if (ts.contains("seconds_per_recorded_sample") && ts["seconds_per_recorded_sample"].is_number())
      p.seconds_per_sample = ts["seconds_per_recorded_sample"].get<double>();
  }
  if (p.zmp == defaults.zmp && JsonString(summary, {"sway", "zmp_form"}).rfind("eq6", 0) == 0) p.zmp = "eq6";
  try {
    Inputs in = LoadInputs(c, p);
    for (const std::string& f : {in.robot.urdf_path, in.robot.roles_path, in.gait.source}) read.push_back(f);
    const runtime::SwayParameters none{{0.0}, 0.0};
    std::string csv = AnalysisCsvText(in, none);
    ColumnTable t = report::ParseColumnTable(csv, "analysis_unbalanced.csv");
    // A run made with --oversample k has (n - 1) k + 1 samples: find k.
    if (!SameTimes(t, run) && p.oversample == 1 && t.rows() > 1 && run.rows() > t.rows() &&
        (run.rows() - 1) % (t.rows() - 1) == 0) {
      p.oversample = static_cast<int>((run.rows() - 1) / (t.rows() - 1));
      in = LoadInputs(c, p);
      csv = AnalysisCsvText(in, none);
      t = report::ParseColumnTable(csv, "analysis_unbalanced.csv");
    }
    if (!SameTimes(t, run))
      notes.push_back(fmt::format("The unbalanced case (robot {}, gait {}) has {} samples, the run {}: fig. 5 and 7a "
                                  "use their own sample times; pass the run's --robot, --gait and --time-scale options "
                                  "if they differ.",
                                  c.robot, c.gait, t.rows(), run.rows()));
    computed_csv = std::move(csv);
    return t;
  } catch (const InputError& e) {
    notes.push_back(std::string("Fig. 5 and 7a (without balancing) are missing: the unbalanced case could not be "
                                "computed: ") + e.what());
    if (!common.quiet) std::fprintf(stderr, "bipedgen: warning: no unbalanced case: %s\n", e.what());
    return std::nullopt;
  }
}

// bipedgen simulate's sim.csv and sim.json in the run's folder, if it ran
// there; both or neither (it writes them together), so one alone is a bad input.
std::optional<report::SimulationRun> SimulationOfRun(const fs::path& dir, std::vector<fs::path>& read) {
  const fs::path csv = dir / "sim.csv", json = dir / "sim.json";
  if (!fs::exists(csv) && !fs::exists(json)) return std::nullopt;
  const char* hint = "bipedgen simulate writes sim.csv and sim.json together: run it again, or remove both";
  report::SimulationRun sim;
  sim.table = report::ParseColumnTable(ReadFile(csv, hint), csv.string());
  sim.summary = ReadJson(json, hint);
  sim.summary_source = json.string();
  read.push_back(csv);
  read.push_back(json);
  return sim;
}

}  // namespace

ExitCode RunReport(const CommonOptions& common, const PipelineOptions& pipeline, const ReportOptions& options) {
  report::ReportInputs rep;
  rep.generator = std::string("bipedgen ") + BIPEDGEN_VERSION;
  std::vector<fs::path> read;        // files this run reads (never overwritten)
  std::vector<std::pair<std::string, std::string>> files;  // what it writes besides the page
  model::RobotModel robot;

  if (!options.from.empty()) {
    const fs::path dir = options.from;
    const char* hint = "give --from the folder a bipedgen analyze or optimize run wrote (with analysis.csv and analysis.json)";
    if (!fs::is_directory(dir))
      throw InputError({.what = "not a folder", .where = dir.string(), .expected = "a run's output folder",
                        .got = fs::exists(dir) ? "a file" : "nothing there", .hint = hint});
    rep.run = report::ReadColumnTable((dir / "analysis.csv").string());
    rep.summary = ReadJson(dir / "analysis.json", hint);
    read = {dir / "analysis.csv", dir / "analysis.json"};
    std::string origin = fmt::format("from {} (analysis.csv, analysis.json", dir.string());
    if (fs::is_regular_file(dir / "solver.json")) {
      rep.solver = ReadJson(dir / "solver.json", "solver.json should be the report of bipedgen optimize");
      read.push_back(dir / "solver.json");
      origin += ", solver.json";
    }
    rep.sim = SimulationOfRun(dir, read);
    if (rep.sim) origin += ", sim.csv, sim.json";
    std::optional<ordered_json> inputs;
    if (fs::is_regular_file(dir / "inputs.json")) inputs = ReadJson(dir / "inputs.json", hint), read.push_back(dir / "inputs.json");
    rep.origin = origin + ")";
    report::RequireColumns(rep.run, report::RequiredRunColumns(), "the columns of bipedgen's analysis.csv");
    std::string urdf = common.robot, roles = common.roles;
    if (inputs && common.robot == DefaultRobotPath()) {
      const std::string u = JsonString(*inputs, {"robot", "urdf"});
      if (!u.empty() && fs::is_regular_file(u)) urdf = u, roles = roles.empty() ? JsonString(*inputs, {"robot", "roles"}) : roles;
    }
    robot = model::LoadRobot(urdf, roles);
    std::string computed;
    rep.unbalanced = UnbalancedForRun(dir, common, pipeline, rep.summary, inputs, rep.run, rep.notes, computed, read);
    if (fs::is_regular_file(dir / "analysis_unbalanced.csv")) read.push_back(dir / "analysis_unbalanced.csv");
    if (!computed.empty()) files.emplace_back("analysis_unbalanced.csv", std::move(computed));
    if (!rep.solver) rep.notes.push_back("No solver.json in " + dir.string() + ": no optimizer results to show.");
  } else {
    const Inputs in = LoadInputs(common, pipeline);
    const runtime::SwayParameters sway{options.amplitude, options.phase};
    CheckSway(in, sway);
    runtime::Workspace ws(in.plan);
    runtime::Analyze(in.plan, sway, in.form, ws);
    std::string csv = runtime::AnalysisCsv(in.plan, ws);
    std::string summary = runtime::AnalysisSummaryJson({in.plan, ws, sway, in.form});
    std::string unbalanced = AnalysisCsvText(in, runtime::SwayParameters{{0.0}, 0.0});
    const fs::path out = common.out;
    rep.run = report::ParseColumnTable(csv, (out / "analysis.csv").string());
    rep.summary = ordered_json::parse(summary);
    rep.unbalanced = report::ParseColumnTable(unbalanced, (out / "analysis_unbalanced.csv").string());
    std::string amplitudes;
    for (double a : options.amplitude) amplitudes += (amplitudes.empty() ? "" : ", ") + fmt::format("{}", a);
    rep.origin = fmt::format("analysed in this process: gait {}, sway amplitude {} rad, phase {} rad", in.gait.source,
                             amplitudes, options.phase);
    const ordered_json inputs = InputsJson(in, pipeline);
    files.emplace_back("inputs.json", inputs.dump(2) + "\n");
    files.emplace_back("analysis.csv", std::move(csv));
    files.emplace_back("analysis.json", std::move(summary));
    files.emplace_back("analysis_unbalanced.csv", std::move(unbalanced));
    read = {in.gait.source, in.robot.urdf_path, in.robot.roles_path};
    robot = in.robot;
    rep.notes.push_back("No optimizer run: this page shows the sway given with --amplitude and --phase "
                        "(bipedgen report --from <folder of bipedgen optimize> shows an optimized one).");
  }
  CheckTables(rep);
  rep.robot = Describe(robot);
  if (rep.sim) {
    report::CheckSimulation(*rep.sim, rep.robot);
    // A simulation of an earlier run in the same folder: shown, it would
    // compare the plan with another plan's physics.
    if (const std::string why = report::SimulationMismatch(*rep.sim, rep.run, rep.summary); !why.empty()) {
      const std::string note = fmt::format("{} is not of this run ({}): the physics section is left out; run "
                                           "bipedgen simulate --from {} again.",
                                           rep.sim->table.source, why, options.from);
      rep.notes.push_back(note);
      if (!common.quiet) std::fprintf(stderr, "bipedgen: warning: %s\n", note.c_str());
      rep.sim.reset();
    }
  }

  const report::Libraries libs = report::LoadLibraries(
      options.js_dir.empty() ? report::DefaultJavaScriptDir() : options.js_dir, !options.no_3d);
  if (options.no_3d) rep.notes.push_back("Written with --no-3d: the 3D view is left out.");
  const std::string page = report::RenderPage(rep, libs);
  const std::string trajectory = report::RobotTrajectoryCsv(rep.run, rep.robot);
  const fs::path urdf = robot.urdf_path;

  read.push_back(robot.urdf_path);
  read.push_back(robot.roles_path);
  // A report of a run adds its page to a folder (often the run's own); one
  // of its own analysis makes the folder its run's.
  OutputSet out(common.out, read, options.from.empty() ? OutputFolder::kReplaceRun : OutputFolder::kAddFiles);
  for (auto& [name, content] : files) out.Add(name, std::move(content));
  out.Add("report.html", page);
  out.Add("robot_trajectory.csv", trajectory);
  // The URDF beside the trajectories, so the folder replays on its own.
  out.Add(urdf.filename().string(), ReadFile(urdf, "the robot's URDF"));
  const auto written = out.Commit();
  if (!common.quiet) {
    std::printf("report %zu figures, %zu samples%s%s; open %s\n", report::FigureSpecs(rep).size(), rep.run.rows(),
                rep.unbalanced ? " (and the unbalanced case)" : "", rep.sim ? ", the simulation" : "",
                (out.dir() / "report.html").string().c_str());
    for (const auto& p : written) std::printf("wrote  %s\n", p.string().c_str());
  }
  return ExitCode::kOk;
}

}  // namespace bipedgen::app
