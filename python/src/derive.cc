// bipedgen derive from Python: the generated files as text, and the check of
// a folder against them (bipedgen derive --check).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <bipedgen/derive/generate.h>
#include <bipedgen/model/rigid_inertia.h>
#include <bipedgen/model/robot_loader.h>
#include "python/src/bindings.h"
#include "python/src/options.h"

namespace py = pybind11;

namespace bipedgen::python {

void BindDerive(py::module_& m) {
  m.def(
      "derive",
      [](const Options& o) {
        const model::RobotModel robot = model::LoadRobot(o.common.robot, o.common.roles);
        derive::Generated gen;
        {
          py::gil_scoped_release free;
          gen = derive::GenerateKernels(robot, derive::KernelSet::kProduct, symbolic::ScalarType::kDouble,
                                        model::ParseInertiaModel(o.common.inertia, "inertia"));
        }
        py::dict files;
        for (const derive::GeneratedFile& f : gen.files) files[py::str(f.path)] = f.content;
        py::list kernels;
        for (const derive::KernelSummary& k : gen.kernels)
          kernels.append(py::dict(py::arg("name") = k.name, py::arg("outputs") = k.outputs,
                                  py::arg("arithmetic_ops") = k.ops.total_arithmetic(),
                                  py::arg("divisions") = k.divisions, py::arg("temporaries") = k.temporaries));
        return py::dict(py::arg("files") = files, py::arg("kernels") = kernels,
                        py::arg("derive_seconds") = gen.derive_seconds, py::arg("emit_seconds") = gen.emit_seconds);
      },
      py::arg("options"), "Every generated file for the robot, as bipedgen derive writes it.");
  m.def(
      "derive_check",
      [](const Options& o, const std::string& folder) {
        const model::RobotModel robot = model::LoadRobot(o.common.robot, o.common.roles);
        derive::Staleness s;
        {
          py::gil_scoped_release free;
          s = derive::CompareWithFolder(
              derive::GenerateKernels(robot, derive::KernelSet::kProduct, symbolic::ScalarType::kDouble,
                                      model::ParseInertiaModel(o.common.inertia, "inertia")),
              folder);
        }
        return py::dict(py::arg("stale") = s.stale(), py::arg("missing") = s.missing,
                        py::arg("differing") = s.differing, py::arg("extra") = s.extra);
      },
      py::arg("options"), py::arg("folder"), "bipedgen derive --check: what differs between the folder and the derivation.");
}

}  // namespace bipedgen::python
