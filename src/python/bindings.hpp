#pragma once
// The Python extension midhmi._midhmi: one function per part of the library
// adds its classes and functions to the module (docs/python.md). The
// package python/midhmi/ re-exports them.
#include <pybind11/pybind11.h>

namespace midhmi::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_recording(py::module_& m);
void bind_decoder(py::module_& m);
void bind_calibration(py::module_& m);
void bind_pose(py::module_& m);
void bind_features(py::module_& m);
void bind_classifiers(py::module_& m);
void bind_models(py::module_& m);
void bind_training(py::module_& m);

}  // namespace midhmi::python
