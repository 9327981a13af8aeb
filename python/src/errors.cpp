// InputError reaches Python as omnitraj.InputError (a ValueError) with the CLI's text and its
// parts as attributes: file, field, problem.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "core/error.hpp"

namespace py = pybind11;

namespace omnitraj::python {

void add_errors(py::module_& m) {
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input: the same message as the command line's, with .file, .field and .problem";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      // An instance of the exception type, so that its parts can be attached.
      py::object error = py::reinterpret_borrow<py::object>(input_error)(py::str(e.what()));
      error.attr("file") = e.file();
      error.attr("field") = e.field();
      error.attr("problem") = e.problem();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    }
  });
}

}  // namespace omnitraj::python
