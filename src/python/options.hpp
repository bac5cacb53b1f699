#pragma once
// Keyword arguments onto a C++ options struct, one entry per field, with
// the field's (or the CLI option's) name, so that every option is set,
// shown and documented from one table:
//
//   const OptionTable<DecoderOptions> table = {
//       field("debounce_windows", &DecoderOptions::debounce_windows, "windows of the same prediction before a change"),
//       {"force_policy", set_force_policy, get_force_policy, "latch or continuous"}};
//   apply_options(options, table, kwargs, "Decoder");  // ConfigError for an unknown name or a wrong type
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::python {

namespace py = pybind11;

template <class S>
struct Option {
  std::string name;
  std::function<void(S&, py::handle)> set;
  std::function<py::object(const S&)> get;
  std::string doc;
};
template <class S>
using OptionTable = std::vector<Option<S>>;

/// The value as T, or ConfigError naming the option and what it got.
template <class T>
T option_value(py::handle value, const std::string& name) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw ConfigError("option '" + name + "' is a " + std::string(py::str(py::type::of(value).attr("__name__"))) + ", expected " +
                      py::detail::make_caster<T>::name.text);
  }
}

/// A plain member (number, bool, string).
template <class S, class T>
Option<S> field(std::string name, T S::*member, std::string doc) {
  return {name, [member, name](S& s, py::handle v) { s.*member = option_value<T>(v, name); },
          [member](const S& s) { return py::cast(s.*member); }, std::move(doc)};
}

/// Sets every keyword argument through the table; ConfigError for a name
/// it does not have (the message lists those it has).
template <class S>
void apply_options(S& s, const OptionTable<S>& table, const py::kwargs& kwargs, const std::string& who) {
  for (auto [key, value] : kwargs) {
    const std::string name = py::str(key);
    const Option<S>* option = nullptr;
    for (const auto& o : table)
      if (o.name == name) option = &o;
    if (!option) {
      std::string known;
      for (const auto& o : table) known += (known.empty() ? "" : ", ") + o.name;
      throw ConfigError(who + ": unknown option '" + name + "' (known: " + known + ")");
    }
    try {
      option->set(s, value);
    } catch (const ConfigError& e) {
      // Name the caller; the setter's own message says what is wrong.
      throw ConfigError(who + ": " + e.what());
    }
  }
}

/// Every option's value in `s`, by name (e.g. the defaults: option_values(S{}, table)).
template <class S>
py::dict option_values(const S& s, const OptionTable<S>& table) {
  py::dict d;
  for (const auto& o : table) d[py::str(o.name)] = o.get(s);
  return d;
}

/// "name (default repr): doc" lines, for docstrings.
template <class S>
std::string option_docs(const OptionTable<S>& table, const S& defaults = S{}) {
  std::string text;
  for (const auto& o : table)
    text += "  " + o.name + " (default " + std::string(py::repr(o.get(defaults))) + "): " + o.doc + "\n";
  return text;
}

}  // namespace midhmi::python
