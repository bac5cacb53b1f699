// Recordings: read, write, validate, list streams (io/recording_file.hpp).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "midhmi/io/recording_file.hpp"
#include "recording_convert.hpp"

namespace midhmi::python {

void bind_recording(py::module_& m) {
  m.def(
      "read_recording",
      [](const std::filesystem::path& path) {
        std::vector<std::string> warnings;
        io::Recording r;
        {
          py::gil_scoped_release unlocked;
          r = io::read_recording(path, &warnings);
        }
        // A file its writer did not close is read up to its last complete rows: say so as Python does.
        for (const auto& w : warnings)
          if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
        return recording_to_python(r);
      },
      py::arg("path"),
      "Reads and validates a recording file (docs/recording-format.md) into a midhmi.Recording. InputError naming the file,\n"
      "stream, dataset, row and column for anything malformed; a file cut off mid-write is read up to its last complete\n"
      "rows, with a UserWarning per trimmed stream.");
  m.def(
      "write_recording",
      [](const std::filesystem::path& path, py::handle recording) {
        const io::Recording r = recording_from_python(recording, "recording");
        py::gil_scoped_release unlocked;
        io::write_recording(path, r);
      },
      py::arg("path"), py::arg("recording"),
      "Writes a midhmi.Recording to `path` (via path.partial, renamed when complete), after the reader's validation:\n"
      "InputError for what read_recording would refuse, midhmi.Error when the file cannot be written.");
  m.def(
      "validate_recording", [](py::handle recording, const std::string& name) { (void)recording_from_python(recording, name); },
      py::arg("recording"), py::arg("name") = "recording",
      "The checks read_recording makes (dtypes, shapes, finite values, increasing time, label ranges); InputError on the\n"
      "first problem, naming `name` and the stream.");
  m.def(
      "streams_in",
      [](py::handle recording) {
        // Only which streams are present matters here: no samples are copied.
        io::Recording present;
        if (!recording.attr("emg").is_none()) present.emg.emplace();
        if (!recording.attr("hand_imu").is_none()) present.hand_imu.emplace();
        if (!recording.attr("forearm_imu").is_none()) present.forearm_imu.emplace();
        if (!recording.attr("force").is_none()) present.force.emplace();
        if (!recording.attr("mocap").is_none()) present.mocap.emplace();
        if (!recording.attr("labels").is_none()) present.labels.emplace();
        if (!recording.attr("truth").is_none()) present.truth.emplace();
        return io::streams_in(present);
      },
      py::arg("recording"), "The names of the streams present, in file order: emg, hand_imu, forearm_imu, force, mocap, labels, truth.");
}

}  // namespace midhmi::python
