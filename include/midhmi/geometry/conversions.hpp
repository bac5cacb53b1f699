#pragma once
// Named conversions to and from other storage orders. midhmi stores
// (w, x, y, z). Eigen::Quaternion stores (x, y, z, w) in coeffs() but its
// four-argument constructor takes (w, x, y, z); ROS messages
// (geometry_msgs/Quaternion) and most robot APIs use (x, y, z, w). Nothing
// converts implicitly: call one of these.
#include <Eigen/Geometry>
#include <array>

#include "midhmi/geometry/quaternion.hpp"

namespace midhmi {

/// From Eigen's quaternion; InputError when it is not finite or of zero norm (normalised otherwise).
template <class T>
Quaternion<T> from_eigen(const Eigen::Quaternion<T>& e) {
  return Quaternion<T>::from_wxyz(e.w(), e.x(), e.y(), e.z());
}

/// To Eigen's quaternion, same rotation.
template <class T>
Eigen::Quaternion<T> to_eigen(const Quaternion<T>& q) noexcept {
  return Eigen::Quaternion<T>(q.w(), q.x(), q.y(), q.z());
}

/// From the (x, y, z, w) order of ROS and of Eigen's coeffs().
template <class T>
Quaternion<T> from_xyzw(T x, T y, T z, T w) {
  return Quaternion<T>::from_wxyz(w, x, y, z);
}
/// From {x, y, z, w} (ROS order); InputError when not finite or of zero norm.
template <class T>
Quaternion<T> from_xyzw(const std::array<T, 4>& xyzw) {
  return Quaternion<T>::from_wxyz(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
}

/// To the (x, y, z, w) order of ROS and of Eigen's coeffs().
template <class T>
std::array<T, 4> to_xyzw(const Quaternion<T>& q) noexcept {
  return {q.x(), q.y(), q.z(), q.w()};
}

/// {w, x, y, z}, midhmi's storage order.
template <class T>
std::array<T, 4> to_wxyz(const Quaternion<T>& q) noexcept {
  return {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace midhmi
