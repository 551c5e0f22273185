// NumPy views of memory a C++ object owns: the object is the array's base,
// so the array keeps it alive and nothing is copied. Read-only: the memory is
// the result's.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

namespace bipedgen::python {

inline pybind11::array View(const double* data, std::vector<pybind11::ssize_t> shape, pybind11::handle owner) {
  std::vector<pybind11::ssize_t> strides(shape.size(), sizeof(double));
  for (std::size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  pybind11::array a(pybind11::dtype::of<double>(), shape, strides, data, owner);
  a.attr("setflags")(pybind11::arg("write") = false);
  return a;
}

inline pybind11::array View(const std::vector<double>& v, pybind11::handle owner) {
  return View(v.data(), {pybind11::ssize_t(v.size())}, owner);
}

// A new array that owns its vector (no copy of the numbers).
inline pybind11::array Own(std::vector<double>&& v, std::vector<pybind11::ssize_t> shape) {
  auto* held = new std::vector<double>(std::move(v));
  pybind11::capsule free(held, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  std::vector<pybind11::ssize_t> strides(shape.size(), sizeof(double));
  for (std::size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  return pybind11::array(pybind11::dtype::of<double>(), shape, strides, held->data(), free);
}

}  // namespace bipedgen::python
