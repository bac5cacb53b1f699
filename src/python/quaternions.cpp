#include "quaternions.hpp"

namespace midhmi::python {

Quatd quaternion_arg(py::handle value, const std::string& name) {
  const Array<double> q = as_array<double>(value, name);
  check_shape(q, name, {{4, "4"}});
  require_finite(q, name);
  try {
    return Quatd::from_wxyz(q.data()[0], q.data()[1], q.data()[2], q.data()[3]);
  } catch (const InputError& e) {
    throw InputError(name + ": " + e.what());
  }
}

std::vector<Quatd> quaternion_rows(const Array<double>& q, const std::string& name) {
  require_finite(q, name);
  std::vector<Quatd> out;
  out.reserve(std::size_t(q.shape(0)));
  const double* p = q.data();
  for (py::ssize_t i = 0; i < q.shape(0); ++i, p += 4) {
    try {
      out.push_back(Quatd::from_wxyz(p[0], p[1], p[2], p[3]));
    } catch (const InputError& e) {
      throw InputError(name + "[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return out;
}

py::array_t<double> wxyz(const Quatd& q) {
  py::array_t<double> a(4);
  double* p = a.mutable_data();
  p[0] = q.w();
  p[1] = q.x();
  p[2] = q.y();
  p[3] = q.z();
  return a;
}

}  // namespace midhmi::python
