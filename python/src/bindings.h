// The parts of the extension module _bipedgen, one file each (module.cc joins them).
#pragma once

#include <pybind11/pybind11.h>

namespace bipedgen::python {

void BindErrors(pybind11::module_& m);   // errors.cc: InputError
void BindOptions(pybind11::module_& m);  // options.cc: keyword arguments through the CLI's option checks
void BindRuns(pybind11::module_& m);     // runs.cc: load, plan, analyze, optimize, simulate
void BindKernels(pybind11::module_& m);  // kernels.cc: the generated kernels over arrays
void BindDerive(pybind11::module_& m);   // derive.cc: the derivation and the generated files

}  // namespace bipedgen::python
