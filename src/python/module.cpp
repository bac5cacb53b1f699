// midhmi._midhmi: the library's own code for Python, NumPy in and out.
#include "bindings.hpp"
#include "midhmi/core/version.hpp"

PYBIND11_MODULE(_midhmi, m) {
  namespace mp = midhmi::python;
  m.doc() = "midhmi's C++ library for Python (docs/python.md); use it through the package `midhmi`.";
  m.attr("__version__") = std::string(midhmi::library_version());
  mp::bind_errors(m);
  mp::bind_recording(m);
  mp::bind_decoder(m);
  mp::bind_calibration(m);
  mp::bind_pose(m);
  mp::bind_features(m);
  mp::bind_classifiers(m);
  mp::bind_models(m);
  mp::bind_training(m);
}
