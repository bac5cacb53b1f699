#pragma once
// The rotation group's exponential map, logarithm, hat operator and
// Jacobians, on unit quaternions (docs/conventions.md).
//
//   exp(phi): rotation vector (angle * unit axis, radians) -> quaternion
//   log(q):   quaternion -> rotation vector with angle in [0, pi]
//   plus(q, d)  = q * exp(d)            (right, body-frame perturbation)
//   minus(a, b) = log(b^-1 * a)         so that plus(b, minus(a, b)) = a
//
// Jacobians (Barfoot's / Sophus' convention):
//   exp(phi + d) ~= exp(Jl(phi) d) * exp(phi) ~= exp(phi) * exp(Jr(phi) d)
//   log(exp(phi) * exp(d)) ~= phi + Jr^-1(phi) d
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "midhmi/geometry/quaternion.hpp"

namespace midhmi::so3 {

template <class T>
using Vector3 = Eigen::Matrix<T, 3, 1>;  ///< 3-vector of scalar T (rotation vectors, rad)
template <class T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;  ///< 3 x 3 matrix of scalar T

/// Skew-symmetric matrix: hat(a) * b = a x b.
template <class Derived>
Matrix3<typename Derived::Scalar> hat(const Eigen::MatrixBase<Derived>& v) noexcept {
  using T = typename Derived::Scalar;
  Matrix3<T> m;
  m << T(0), -v.z(), v.y(), v.z(), T(0), -v.x(), -v.y(), v.x(), T(0);
  return m;
}

/// Inverse of hat for a skew-symmetric matrix.
template <class T>
Vector3<T> vee(const Matrix3<T>& m) noexcept {
  return Vector3<T>(m(2, 1), m(0, 2), m(1, 0));
}

namespace detail {
// Below this squared angle the Taylor series are exact to rounding.
template <class T>
constexpr double small_angle_sq() {
  return std::is_same_v<T, float> ? 1e-6 : 1e-10;
}
}  // namespace detail

/// The rotation of rotation vector `phi_in` (angle times unit axis, rad); exact to rounding at small angles.
template <class Derived>
Quaternion<typename Derived::Scalar> exp(const Eigen::MatrixBase<Derived>& phi_in) noexcept {
  using T = typename Derived::Scalar;
  const Vector3<T> phi = phi_in;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = phi.squaredNorm();
  if (theta_sq < T(detail::small_angle_sq<T>())) {
    // cos(t/2) ~ 1 - t^2/8, sin(t/2)/t ~ 1/2 - t^2/48; no sqrt, so Jets keep finite derivatives at 0.
    const T w = T(1) - theta_sq / T(8);
    const T s = T(0.5) - theta_sq / T(48);
    return Quaternion<T>::from_unit_wxyz(w, s * phi.x(), s * phi.y(), s * phi.z()).renormalized();
  }
  const T theta = sqrt(theta_sq);
  const T s = sin(theta / T(2)) / theta;
  return Quaternion<T>::from_unit_wxyz(cos(theta / T(2)), s * phi.x(), s * phi.y(), s * phi.z());
}

/// The rotation vector of `q_in`, angle in [0, pi] (rad).
template <class T>
Vector3<T> log(const Quaternion<T>& q_in) noexcept {
  using std::atan2;
  using std::sqrt;
  const Quaternion<T> q = q_in.canonical();
  const Vector3<T> v = q.vec();
  const T n_sq = v.squaredNorm();
  if (n_sq < T(detail::small_angle_sq<T>())) {
    // 2 atan(n / w) / n ~ (2 / w) (1 - n^2 / (3 w^2)), w ~ 1 here.
    const T w = q.w();
    return (T(2) / w) * (T(1) - n_sq / (T(3) * w * w)) * v;
  }
  const T n = sqrt(n_sq);
  return (T(2) * atan2(n, q.w()) / n) * v;
}

/// Rotation angle in [0, pi].
template <class T>
T angle(const Quaternion<T>& q) noexcept {
  using std::abs;
  using std::atan2;
  return T(2) * atan2(q.vec().norm(), abs(q.w()));
}

/// q * exp(delta): a body-frame (right) perturbation of `q` by `delta` (rad).
template <class T, class Derived>
Quaternion<T> plus(const Quaternion<T>& q, const Eigen::MatrixBase<Derived>& delta) noexcept {
  return q * so3::exp(delta);
}

/// log(b^-1 * a), so that plus(b, minus(a, b)) = a (rad, b's body frame).
template <class T>
Vector3<T> minus(const Quaternion<T>& a, const Quaternion<T>& b) noexcept {
  return so3::log(b.inverse() * a);
}

/// Left Jacobian of SO(3).
template <class Derived>
Matrix3<typename Derived::Scalar> left_jacobian(const Eigen::MatrixBase<Derived>& phi_in) noexcept {
  using T = typename Derived::Scalar;
  const Vector3<T> phi = phi_in;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Matrix3<T> k = hat(phi);
  const T theta_sq = phi.squaredNorm();
  if (theta_sq < T(detail::small_angle_sq<T>())) {
    return Matrix3<T>::Identity() + T(0.5) * k + (T(1) / T(6)) * k * k;
  }
  const T theta = sqrt(theta_sq);
  return Matrix3<T>::Identity() + ((T(1) - cos(theta)) / theta_sq) * k +
         ((theta - sin(theta)) / (theta_sq * theta)) * k * k;
}

/// Inverse of the left Jacobian; regular for angles in [0, 2 pi).
template <class Derived>
Matrix3<typename Derived::Scalar> left_jacobian_inverse(const Eigen::MatrixBase<Derived>& phi_in) noexcept {
  using T = typename Derived::Scalar;
  const Vector3<T> phi = phi_in;
  using std::sqrt;
  using std::tan;
  const Matrix3<T> k = hat(phi);
  const T theta_sq = phi.squaredNorm();
  if (theta_sq < T(detail::small_angle_sq<T>())) {
    return Matrix3<T>::Identity() - T(0.5) * k + (T(1) / T(12)) * k * k;
  }
  const T theta = sqrt(theta_sq);
  // (1 + cos t) / (2 t sin t) written as cot(t/2) / (2 t): regular at t = pi.
  const T c = T(1) / theta_sq - (T(1) / tan(theta / T(2))) / (T(2) * theta);
  return Matrix3<T>::Identity() - T(0.5) * k + c * k * k;
}

/// Jr(phi) = Jl(-phi): exp(phi + d) ~= exp(phi) * exp(Jr(phi) d).
template <class Derived>
Matrix3<typename Derived::Scalar> right_jacobian(const Eigen::MatrixBase<Derived>& phi) noexcept {
  return left_jacobian(-phi);
}

/// Jr^-1(phi): log(exp(phi) * exp(d)) ~= phi + Jr^-1(phi) d.
template <class Derived>
Matrix3<typename Derived::Scalar> right_jacobian_inverse(const Eigen::MatrixBase<Derived>& phi) noexcept {
  return left_jacobian_inverse(-phi);
}

}  // namespace midhmi::so3
