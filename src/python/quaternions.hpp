#pragma once
// Quaternions between NumPy ([..., 4] float64, w x y z as everywhere in
// midhmi) and Quatd.
#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "arrays.hpp"
#include "midhmi/geometry/quaternion.hpp"

namespace midhmi::python {

/// One quaternion argument (4 values, any non-zero norm: normalised as
/// Quatd::from_wxyz does); InputError naming it.
Quatd quaternion_arg(py::handle value, const std::string& name);

/// Rows of an [N, 4] array, each normalised; InputError naming the row of a
/// zero or non-finite one.
std::vector<Quatd> quaternion_rows(const Array<double>& q, const std::string& name);

/// w, x, y, z.
py::array_t<double> wxyz(const Quatd& q);

}  // namespace midhmi::python
