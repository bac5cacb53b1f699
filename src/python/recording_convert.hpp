#pragma once
// Recordings between Python (midhmi.Recording and its streams, NumPy arrays,
// python/midhmi/recording.py) and C++ (io::Recording). Both directions copy
// the samples once: the Python objects own their arrays, so no view into
// C++ memory can outlive it.
#include <pybind11/pybind11.h>

#include <string>

#include "midhmi/io/recording.hpp"

namespace midhmi::python {

namespace py = pybind11;

/// A midhmi.Recording as an io::Recording, checked: dtypes and shapes here
/// (InputError naming `name`.emg.data, ...), then io::validate_recording
/// (finite values, increasing time, label ranges) with `name` as the source.
io::Recording recording_from_python(py::handle recording, const std::string& name);

/// An io::Recording as a midhmi.Recording.
py::object recording_to_python(const io::Recording& recording);

/// A path (str or os.PathLike) as text, or nullopt for anything else.
std::optional<std::string> path_of(py::handle obj);

}  // namespace midhmi::python
