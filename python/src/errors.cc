// bipedgen::InputError as bipedgen.InputError (a ValueError) with its parts as
// attributes, so a script can tell what was refused and where.
#include <pybind11/pybind11.h>

#include <bipedgen/model/input_error.h>
#include "python/src/bindings.h"

namespace py = pybind11;

namespace bipedgen::python {
namespace {

// The parts keep bytes that are not UTF-8 as given (what() escapes them).
py::object Text(const std::string& s) {
  return py::reinterpret_steal<py::object>(PyUnicode_DecodeUTF8(s.data(), py::ssize_t(s.size()), "backslashreplace"));
}

}  // namespace

void BindErrors(py::module_& m) {
  // Held for the process: a static py::object would be released after the interpreter is gone.
  static PyObject* const error = py::exception<InputError>(m, "InputError", PyExc_ValueError).release().ptr();
  py::handle(error).attr("__doc__") =
      "Bad input: str() is the command's message; what, where, expected, got and hint its parts.";
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object exc = py::handle(error)(Text(e.what()));
      const InputError::Parts& parts = e.parts();
      exc.attr("what") = Text(parts.what);
      exc.attr("where") = Text(parts.where);
      exc.attr("expected") = Text(parts.expected);
      exc.attr("got") = Text(parts.got);
      exc.attr("hint") = Text(parts.hint);
      PyErr_SetObject(error, exc.ptr());
    }
  });
}

}  // namespace bipedgen::python
