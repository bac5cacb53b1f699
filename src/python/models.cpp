// Model files (models/model_file.hpp): the metadata as a dict, after the
// strict check the Decoder makes when it loads one.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "json_convert.hpp"
#include "midhmi/models/model_file.hpp"

namespace midhmi::python {

void bind_models(py::module_& m) {
  m.def(
      "model_metadata",
      [](const std::filesystem::path& path) {
        std::string text;
        {
          py::gil_scoped_release unlocked;
          text = models::Model<float>::load(path).metadata().to_json_string();
        }
        return json_to_python(nlohmann::json::parse(text));
      },
      py::arg("path"),
      "The metadata of a model file (docs/model-file.md: format, networks, preprocessing, window, calibration, wrist and\n"
      "any other keys, such as the training provenance), as a dict. The file is loaded as the Decoder loads it: InputError\n"
      "naming the first tensor that is missing, mis-shaped, of the wrong dtype, or unexpected.");
}

}  // namespace midhmi::python
