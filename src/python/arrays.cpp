#include "arrays.hpp"

#include "midhmi/core/number_format.hpp"

namespace midhmi::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string shape_text(std::initializer_list<Dim> dims) {
  std::string s = "(";
  bool first = true;
  for (const Dim& d : dims) {
    s += (first ? "" : ", ") + (d.size < 0 ? std::string(d.symbol) : std::to_string(d.size));
    first = false;
  }
  return s + (dims.size() == 1 ? ",)" : ")");
}

}  // namespace

std::string dtype_name(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

void check_shape(const py::array& a, const std::string& name, std::initializer_list<Dim> dims) {
  bool ok = a.ndim() == py::ssize_t(dims.size());
  py::ssize_t d = 0;
  for (const Dim& dim : dims) {
    if (!ok) break;
    ok = dim.size < 0 || a.shape(d) == dim.size;
    ++d;
  }
  if (!ok) throw InputError(name + " has shape " + shape_text(a) + ", expected " + shape_text(dims));
}

void check_rows(const py::array& a, const std::string& name, py::ssize_t rows, const std::string& other) {
  if (a.shape(0) != rows)
    throw InputError(name + " has " + std::to_string(a.shape(0)) + " rows, " + other + " has " + std::to_string(rows));
}

void require_increasing(const Array<double>& t, const std::string& name) {
  require_finite(t, name);
  const double* p = t.data();
  const std::string short_name = name.substr(name.rfind(": ") == std::string::npos ? 0 : name.rfind(": ") + 2);
  for (py::ssize_t i = 1; i < t.size(); ++i)
    if (!(p[i] > p[i - 1]))
      throw InputError(name + "[" + std::to_string(i) + "] = " + format_number(p[i]) + " does not increase (" + short_name + "[" +
                       std::to_string(i - 1) + "] = " + format_number(p[i - 1]) + ")");
}

std::vector<int> int_vector(py::handle obj, const std::string& name) {
  py::array a = py::array::ensure(obj);
  if (!a || (a.dtype().kind() != 'i' && a.dtype().kind() != 'u'))
    throw InputError(name + " has dtype " + (a ? dtype_name(a) : std::string("?")) + ", expected an integer type");
  const Array<long long> v = Array<long long>::ensure(a.attr("astype")("int64"));
  check_shape(v, name, {{-1, "N"}});
  std::vector<int> out(std::size_t(v.size()));
  for (py::ssize_t i = 0; i < v.size(); ++i) {
    const long long x = v.data()[i];
    if (x < -2147483647LL || x > 2147483647LL) throw InputError(name + "[" + std::to_string(i) + "] = " + std::to_string(x) + " is outside int32");
    out[std::size_t(i)] = int(x);
  }
  return out;
}

Array<double> time_array(py::handle obj, const std::string& name) {
  Array<double> t = as_array<double>(obj, name);
  check_shape(t, name, {{-1, "N"}});
  require_increasing(t, name);
  return t;
}

}  // namespace midhmi::python
