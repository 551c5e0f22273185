// load, plan, analyze, optimize and simulate as bipedgen's commands run them
// (app/pipeline.h, app/optimize_job.h, app/simulate_job.h), with the results
// the commands write as text (CSV, JSON) and the analysis as an array.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include <bipedgen/app/input_summary.h>
#include <bipedgen/app/optimize_job.h>
#include <bipedgen/app/pipeline.h>
#include <bipedgen/app/simulate_job.h>
#include <bipedgen/model/robot_loader.h>
#include <bipedgen/optimize/sway_output.h>
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/options.h"
#include <bipedgen/runtime/analysis_output.h>
#include <bipedgen/simulate/sim_output.h>

namespace py = pybind11;

namespace bipedgen::python {
namespace {

namespace opt = bipedgen::optimize;
namespace sim = bipedgen::simulate;

// What analyze or optimize computed: the inputs, the plan analysed (for
// optimize with the optimum's body offset), the sway and the samples.
struct Run {
  Options options;
  std::optional<app::OptimizeJob> job;  // optimize only
  app::Inputs in;                       // analyze only (optimize: job->in)
  runtime::SwayParameters sway;
  std::optional<runtime::Workspace> own_ws;

  const app::Inputs& inputs() const { return job ? job->in : in; }
  const runtime::GaitPlan& plan() const { return job ? job->plan : in.plan; }
  const runtime::Workspace& ws() const { return job ? *job->ws : *own_ws; }
  const app::PipelineOptions& pipeline() const { return job ? job->pipeline : options.pipeline; }
  runtime::JointNames names() const { return runtime::JointNamesOf(inputs().robot); }
  const app::OptimizeJob& optimization() const {
    if (!job) throw py::attribute_error("an analysis has no solver report: it comes from bipedgen.optimize()");
    return *job;
  }
};

std::shared_ptr<Run> Analyze(const Options& o) {
  auto r = std::make_shared<Run>();
  r->options = o;
  r->in = app::LoadInputs(o.common, o.pipeline);
  r->sway = {o.analyze.amplitude, o.analyze.phase};
  app::CheckSway(r->in, r->sway);
  r->own_ws.emplace(r->in.plan);
  runtime::Analyze(r->in.plan, r->sway, r->in.form, *r->own_ws);
  return r;
}

// An unsolved optimization: the solver's status and the CLI's account of it.
struct NotSolved {
  std::string status, message;
  int exit_code;
};

std::shared_ptr<Run> Optimize(const Options& o) {
  auto r = std::make_shared<Run>();
  r->options = o;
  {
    py::gil_scoped_release free;
    r->job.emplace(app::SolveOptimize(o.common, o.pipeline, o.optimize));
  }
  if (!r->job->solved()) {
    const opt::SwaySolution& s = r->job->result.optimum;
    const bool infeasible = s.report.status == opt::SolveStatus::kInfeasible;
    throw NotSolved{std::string(opt::ToString(s.report.status)), app::DescribeFailure(s),
                    app::ToInt(infeasible ? app::ExitCode::kInfeasible : app::ExitCode::kNotConverged)};
  }
  r->sway = r->job->result.optimum.sway;
  return r;
}

py::array Table(const Run& r) {
  const std::size_t cols = runtime::AnalysisColumnNames().size(), rows = r.ws().samples.size();
  std::vector<double> v(rows * cols);
  runtime::AnalysisTable(r.ws(), v.data());
  return Own(std::move(v), {py::ssize_t(rows), py::ssize_t(cols)});
}

struct Simulation {
  std::shared_ptr<const Run> run;  // the plan and sway the motion refers to
  sim::SimulationOptions options;
  sim::SimulationResult result;
};

std::shared_ptr<Simulation> Simulate(std::shared_ptr<const Run> run, const Options& o) {
  auto s = std::make_shared<Simulation>();
  s->run = run;
  s->options = app::ToSimulationOptions(o.simulate);
  const sim::PlannedMotion motion = app::PlannedMotionOf(run->plan(), run->sway, run->ws(), run->inputs().form);
  py::gil_scoped_release free;
  s->result = sim::Simulate(run->inputs().robot, motion, s->options);
  return s;
}

// bipedgen simulate --from folder: the run rebuilt from its folder, then simulated.
std::shared_ptr<Simulation> SimulateFolder(const Options& o) {
  auto r = std::make_shared<Run>();
  r->options = o;
  app::PlanToSimulate planned = app::LoadPlanToSimulate(o.common, o.pipeline, o.simulate);
  r->options.pipeline = planned.pipeline;
  r->in = std::move(planned.in);
  r->sway = planned.sway;
  r->own_ws.emplace(std::move(*planned.ws));
  return Simulate(r, o);
}

std::string SimJson(const Simulation& s) {
  const auto& samples = s.run->ws().samples;
  const runtime::JointNames names = s.run->names();
  return sim::SimJson({s.result, s.options, s.run->inputs().robot, names, samples.back().t - samples.front().t,
                       samples.size()});
}

}  // namespace

void BindRuns(py::module_& m) {
  static PyObject* const not_solved =
      py::exception<NotSolved>(m, "NotSolvedError", PyExc_RuntimeError).release().ptr();
  py::handle(not_solved).attr("__doc__") =
      "optimize found no balancing sway: status (infeasible, ...) and exit_code (3 or 5) as the command's.";
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const NotSolved& e) {
      py::object exc = py::handle(not_solved)(py::str(e.message));
      exc.attr("status") = e.status;
      exc.attr("exit_code") = e.exit_code;
      PyErr_SetObject(not_solved, exc.ptr());
    }
  });

  py::class_<runtime::GaitRecording>(m, "GaitRecording", "A recorded gait as the readers give it (radians, Gait2392's knee).")
      .def_readonly("source", &runtime::GaitRecording::source)
      .def_readonly("format", &runtime::GaitRecording::format)
      .def_readonly("sample_rate_hz", &runtime::GaitRecording::sample_rate_hz)
      .def_property_readonly("summary_json", [](const runtime::GaitRecording& g) { return app::SummariseGait(g).dump(); })
      .def("array", [](py::object self, const std::string& name) {
        const runtime::GaitRecording& g = self.cast<const runtime::GaitRecording&>();
        const std::vector<double>* v = name == "time"                ? &g.time
                                       : name == "hip_flexion_left"  ? &g.hip_flexion_left
                                       : name == "hip_flexion_right" ? &g.hip_flexion_right
                                       : name == "knee_angle_left"   ? &g.knee_angle_left
                                       : name == "knee_angle_right"  ? &g.knee_angle_right
                                                                     : nullptr;
        if (!v) throw py::key_error(name);
        return View(*v, self);
      });

  py::class_<app::Inputs>(m, "Inputs", "A loaded robot and gait, and the plan made of them.")
      .def_property_readonly("robot_json", [](const app::Inputs& in) { return app::SummariseRobot(in.robot, in.inertia).dump(); })
      .def_property_readonly("urdf_path", [](const app::Inputs& in) { return in.robot.urdf_path; })
      .def_property_readonly("roles_path", [](const app::Inputs& in) { return in.robot.roles_path; })
      .def_property_readonly("joint_names",
                             [](const app::Inputs& in) {
                               const runtime::JointNames n = runtime::JointNamesOf(in.robot);
                               return std::vector<std::string>(n.begin(), n.end());
                             })
      .def_property_readonly("gait", [](const app::Inputs& in) -> const runtime::GaitRecording& { return in.gait; })
      .def_property_readonly("plan_t", [](py::object self) { return View(self.cast<const app::Inputs&>().plan.t, self); })
      .def_property_readonly("params",
                             [](py::object self) {
                               const auto& p = self.cast<const app::Inputs&>().plan.biped.params;
                               return View(p.data(), {py::ssize_t(p.size())}, self);
                             })
      .def_property_readonly("stride_scale", [](const app::Inputs& in) { return in.plan.stride_scale; })
      .def_property_readonly("windows",
                             [](const app::Inputs& in) {
                               std::vector<std::tuple<double, double, std::string>> w;
                               for (const runtime::DoubleSupportWindow& x : in.plan.phases.windows)
                                 w.emplace_back(x.t_begin, x.t_end, x.next == model::Side::kLeft ? "L" : "R");
                               return w;
                             });

  m.def("load", [](const Options& o) { return app::LoadInputs(o.common, o.pipeline); }, py::arg("options"),
        "The robot, the gait and the plan, as analyze and optimize load them.");
  m.def("load_robot_json",
        [](const Options& o) {
          return app::SummariseRobot(model::LoadRobot(o.common.robot, o.common.roles),
                                     model::ParseInertiaModel(o.common.inertia, "inertia"))
              .dump();
        },
        py::arg("options"));
  m.def("read_gait", [](const Options& o) { return runtime::ReadGait(o.common.gait, app::GaitReadOptionsOf(o.common)); },
        py::arg("options"));

  py::class_<Run, std::shared_ptr<Run>>(m, "Run", "An analysis or an optimization and its results.")
      .def_property_readonly("command", [](const Run& r) { return r.options.command; })
      .def_property_readonly("inputs", [](const Run& r) -> const app::Inputs& { return r.inputs(); })
      .def_property_readonly("amplitude", [](const Run& r) { return r.sway.amplitude; })
      .def_property_readonly("phase", [](const Run& r) { return r.sway.phase; })
      .def_property_readonly("analysis_columns", [](const Run&) { return runtime::AnalysisColumnNames(); })
      .def("analysis_table", &Table, "analysis.csv's numbers: one row per sample, one column per name")
      .def("analysis_csv", [](const Run& r) { return runtime::AnalysisCsv(r.plan(), r.ws()); })
      .def("analysis_json",
           [](const Run& r) { return runtime::AnalysisSummaryJson({r.plan(), r.ws(), r.sway, r.inputs().form}); })
      .def("inputs_json", [](const Run& r) { return app::InputsJson(r.inputs(), r.pipeline()).dump(2) + "\n"; })
      .def("margins_csv", [](const Run& r) { return opt::MarginsCsv(r.ws()); })
      .def("trajectory_csv", [](const Run& r) { return opt::TrajectoryCsv(r.ws(), r.names()); })
      .def("trajectory_json", [](const Run& r) { return opt::TrajectoryJson(r.ws(), r.names()); })
      .def("solver_json",
           [](const Run& r) {
             const app::OptimizeJob& j = r.optimization();
             const runtime::JointNames names = r.names();
             return opt::SolverJson({j.result, j.options, j.plan, *j.ws, names});
           });

  m.def("analyze", &Analyze, py::arg("options"), "bipedgen analyze without its files");
  m.def("optimize", &Optimize, py::arg("options"), "bipedgen optimize without its files; the solve frees the GIL");

  py::class_<Simulation, std::shared_ptr<Simulation>>(m, "Simulation", "A run's walk replayed in MuJoCo.")
      .def_property_readonly("stands", [](const Simulation& s) { return s.result.verdict.stands; })
      .def_property_readonly("run", [](const Simulation& s) { return std::const_pointer_cast<Run>(s.run); })
      .def("sim_json", &SimJson)
      .def("sim_csv", [](const Simulation& s) { return sim::SimCsv(s.result, s.run->names()); });
  m.def("simulate", &Simulate, py::arg("run"), py::arg("options"),
        "bipedgen simulate on a run, without its files; the engine frees the GIL");
  m.def("simulate_folder", &SimulateFolder, py::arg("options"),
        "bipedgen simulate --from <folder> (options.from), without its files");
}

}  // namespace bipedgen::python
