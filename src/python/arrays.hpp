#pragma once
// NumPy arguments and results. An argument must have exactly the dtype the
// library stores (float32 sEMG, float64 time and IMU values, ...) and the
// documented shape; anything else is an InputError naming the argument:
//   "Decoder.push_emg: x has dtype float64, expected float32"
//   "Decoder.push_emg: x has shape (10, 64), expected (N, 8)"
//   "estimate_pose: t[12] = 0.3 does not increase (t[11] = 0.3)"
// A non-contiguous array is copied into a contiguous one; nothing else is
// converted, so that no argument is silently rounded or reinterpreted.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::python {

namespace py = pybind11;

template <class T>
using Array = py::array_t<T, py::array::c_style>;

/// One expected dimension: a size (or -1 for any) and how the message names it.
struct Dim {
  long size;
  const char* symbol;
};

/// "float32", "float64", "int64", ...
std::string dtype_name(const py::array& a);
template <class T>
std::string dtype_name() {
  return py::str(py::dtype::of<T>()).cast<std::string>();
}

/// The argument `obj` as a C-contiguous array of dtype T (see the top).
template <class T>
Array<T> as_array(py::handle obj, const std::string& name) {
  py::array a = py::array::ensure(obj);
  if (!a) throw InputError(name + ": expected a NumPy array, got " + std::string(py::str(py::type::of(obj).attr("__name__"))));
  if (!py::isinstance<py::array_t<T>>(a))
    throw InputError(name + " has dtype " + dtype_name(a) + ", expected " + dtype_name<T>());
  return Array<T>::ensure(a);
}

/// InputError unless `a` has the shape `dims` (text for messages: "(N, 8)").
void check_shape(const py::array& a, const std::string& name, std::initializer_list<Dim> dims);
/// InputError unless `a` has `rows` rows (as the argument `other` has).
void check_rows(const py::array& a, const std::string& name, py::ssize_t rows, const std::string& other);

/// InputError naming the first non-finite value: "x[3, 5] is nan".
template <class T>
void require_finite(const Array<T>& a, const std::string& name) {
  const T* p = a.data();
  const py::ssize_t n = a.size();
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(double(p[i]))) {
      std::string where;
      py::ssize_t rest = i;
      for (py::ssize_t d = a.ndim() - 1; d >= 0; --d) {
        where = std::to_string(rest % a.shape(d)) + (where.empty() ? "" : ", ") + where;
        rest /= a.shape(d);
      }
      throw InputError(name + "[" + where + "] is " + (std::isnan(double(p[i])) ? "nan" : "infinite"));
    }
}

/// A 1-D array of any integer dtype as ints (labels, class indices);
/// InputError for another dtype or a value outside int32.
std::vector<int> int_vector(py::handle obj, const std::string& name);

/// InputError unless the times strictly increase (and are finite).
void require_increasing(const Array<double>& t, const std::string& name);

/// A 1-D time argument: float64 [N], finite, strictly increasing.
Array<double> time_array(py::handle obj, const std::string& name);

/// Results: new arrays (owned by NumPy) filled from C++ data.
template <class T>
py::array_t<T> new_array(std::vector<py::ssize_t> shape) {
  return py::array_t<T>(std::move(shape));
}
template <class T>
py::array_t<T> vector_array(const std::vector<T>& v) {
  py::array_t<T> a{py::ssize_t(v.size())};
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
/// An Eigen matrix or vector as a row-major array of its shape (vectors 1-D).
template <class Derived>
py::array_t<typename Derived::Scalar> eigen_array(const Eigen::DenseBase<Derived>& m) {
  using T = typename Derived::Scalar;
  if constexpr (Derived::ColsAtCompileTime == 1) {
    py::array_t<T> a{py::ssize_t(m.rows())};
    for (Eigen::Index i = 0; i < m.rows(); ++i) a.mutable_data()[i] = m(i, 0);
    return a;
  } else {
    py::array_t<T> a({py::ssize_t(m.rows()), py::ssize_t(m.cols())});
    T* p = a.mutable_data();
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) *p++ = m(r, c);
    return a;
  }
}

}  // namespace midhmi::python
