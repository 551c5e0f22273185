#include <pybind11/pybind11.h>

#include "python/src/bindings.h"

PYBIND11_MODULE(_bipedgen, m) {
  m.doc() = "bipedgen's libraries; use the package bipedgen (python/bipedgen/__init__.py)";
  m.attr("__version__") = BIPEDGEN_VERSION;
  bipedgen::python::BindErrors(m);
  bipedgen::python::BindOptions(m);
  bipedgen::python::BindRuns(m);
  bipedgen::python::BindKernels(m);
  bipedgen::python::BindDerive(m);
}
