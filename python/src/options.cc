#include "python/src/options.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <bipedgen/app/cli.h>
#include <bipedgen/app/cli_commands.h>
#include <bipedgen/model/input_error.h>
#include "python/src/bindings.h"

namespace py = pybind11;

namespace bipedgen::python {

Options ParseOptions(const std::string& command, const std::vector<std::string>& args) {
  Options o;
  o.command = command;
  CLI::App app{"bipedgen"};
  CLI::App* cmd = app.add_subcommand(command);
  app::AddCommonOptions(*cmd, o.common, "out");
  app::AddPipelineOptions(*cmd, o.pipeline);
  if (command == "analyze")
    app::AddAnalyzeOptions(*cmd, o.analyze);
  else if (command == "optimize")
    app::AddOptimizeOptions(*cmd, o.optimize);
  else if (command == "simulate")
    app::AddSimulateOptions(*cmd, o.simulate);
  else
    throw InputError({.what = "unknown command", .where = "command", .expected = "analyze, optimize or simulate",
                      .got = command, .hint = ""});
  // CLI11 takes the arguments last first.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  reversed.push_back(command);
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::string given;
    for (const std::string& a : args) given += (given.empty() ? "" : " ") + a;
    throw InputError({.what = e.what(),
                      .where = fmt::format("bipedgen.{}()", command),
                      .expected = fmt::format("the options of 'bipedgen {} --help', '-' written '_'", command),
                      .got = given,
                      .hint = "a keyword is an option's name: amplitude_start=0.1 is --amplitude-start 0.1"});
  }
  return o;
}

void BindOptions(py::module_& m) {
  py::class_<Options>(m, "Options", "A command's parsed options (bipedgen <command> --help lists them).")
      .def_readonly("command", &Options::command)
      .def_property_readonly("robot", [](const Options& o) { return o.common.robot; })
      .def_property_readonly("gait", [](const Options& o) { return o.common.gait; });
  m.def("parse_options", &ParseOptions, py::arg("command"), py::arg("args"),
        "The command's options from its command-line arguments, checked as bipedgen checks them.");
}

}  // namespace bipedgen::python
