#pragma once
// JSON values (model metadata, metrics, preprocessing) between nlohmann::json
// and Python's dicts and lists, through their text: one parser each side.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace midhmi::python {

namespace py = pybind11;

inline py::object json_to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

inline nlohmann::json json_from_python(py::handle value) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(value).cast<std::string>());
}

}  // namespace midhmi::python
