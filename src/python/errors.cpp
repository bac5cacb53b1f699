// midhmi's exceptions as Python exceptions, with the C++ messages:
//   midhmi.Error(RuntimeError)          midhmi::Error
//   midhmi.InputError(Error, ValueError)  midhmi::InputError: the caller's data
//   midhmi.ConfigError(Error, ValueError) midhmi::ConfigError: an argument or option
#include <Python.h>

#include "bindings.hpp"
#include "midhmi/core/error.hpp"

namespace midhmi::python {
namespace {

// The types live as long as the interpreter (pybind11's own exception
// registrations are kept the same way).
PyObject* error_type = nullptr;
PyObject* input_error_type = nullptr;
PyObject* config_error_type = nullptr;

PyObject* new_type(const char* name, const char* doc, PyObject* bases) {
  PyObject* t = PyErr_NewExceptionWithDoc(name, doc, bases, nullptr);
  if (!t) throw py::error_already_set();
  return t;
}

}  // namespace

void bind_errors(py::module_& m) {
  error_type = new_type("midhmi.Error", "Base of midhmi's exceptions (midhmi::Error).", PyExc_RuntimeError);
  py::tuple input_bases = py::make_tuple(py::handle(error_type), py::handle(PyExc_ValueError));
  input_error_type = new_type("midhmi.InputError",
                              "The caller's data is malformed: a file, an array, a field, a value (midhmi::InputError).",
                              input_bases.ptr());
  config_error_type = new_type("midhmi.ConfigError", "An argument or option is invalid (midhmi::ConfigError).", input_bases.ptr());
  m.attr("Error") = py::handle(error_type);
  m.attr("InputError") = py::handle(input_error_type);
  m.attr("ConfigError") = py::handle(config_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error_type, e.what());
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error_type, e.what());
    } catch (const Error& e) {
      PyErr_SetString(error_type, e.what());
    }
  });
}

}  // namespace midhmi::python
