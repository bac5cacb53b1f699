#pragma once
// Unit quaternions for rotations. Conventions (docs/conventions.md):
// Hamilton product, storage order (w, x, y, z), active rotations, and
// frames in names: `world_q_hand` rotates hand-frame vectors into the world
// frame, so world_q_hand * v_hand = v_world and
// world_q_forearm.inverse() * world_q_hand = forearm_q_hand.
//
// The scalar type is a template parameter so that the same code runs in
// double, float and ceres::Jet (automatic differentiation in calib/).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>

#include "midhmi/core/error.hpp"

namespace midhmi {

/// Unit quaternion of a rotation: Hamilton product, (w, x, y, z) storage, active rotations.
template <class T>
class Quaternion {
 public:
  using Scalar = T;  ///< the component type (double, float, ceres::Jet)
  using Vector3 = Eigen::Matrix<T, 3, 1>;  ///< a 3-vector of the scalar type
  using Vector4 = Eigen::Matrix<T, 4, 1>;  ///< (w, x, y, z)
  using Matrix3 = Eigen::Matrix<T, 3, 3>;  ///< a rotation matrix

  /// The identity rotation.
  Quaternion() noexcept : wxyz_(T(1), T(0), T(0), T(0)) {}
  static Quaternion identity() noexcept { return Quaternion(); }  ///< no rotation

  /// Checked construction from any non-zero finite (w, x, y, z): the
  /// result is normalised. Throws InputError naming the offending values
  /// for non-finite or zero-norm input.
  static Quaternion from_wxyz(T w, T x, T y, T z) {
    if (auto q = try_from_wxyz(w, x, y, z)) return *q;
    throw InputError(describe_invalid(w, x, y, z));
  }
  /// From (w, x, y, z); normalised; InputError when not finite or of zero norm.
  static Quaternion from_wxyz(const Vector4& wxyz) { return from_wxyz(wxyz[0], wxyz[1], wxyz[2], wxyz[3]); }

  /// As from_wxyz, but returns nullopt instead of throwing.
  static std::optional<Quaternion> try_from_wxyz(T w, T x, T y, T z) noexcept {
    if constexpr (std::is_floating_point_v<T>) {
      if (!(std::isfinite(w) && std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) return std::nullopt;
      const T n = std::sqrt(w * w + x * x + y * y + z * z);
      if (!(n > std::numeric_limits<T>::epsilon()) || !std::isfinite(n)) return std::nullopt;
      return from_unit_wxyz(w / n, x / n, y / n, z / n);
    } else {
      using std::sqrt;
      const T n = sqrt(w * w + x * x + y * y + z * z);
      return from_unit_wxyz(w / n, x / n, y / n, z / n);
    }
  }

  /// Unchecked construction: the caller guarantees unit norm (hot paths,
  /// values produced by this library).
  static Quaternion from_unit_wxyz(T w, T x, T y, T z) noexcept {
    Quaternion q;
    q.wxyz_ << w, x, y, z;
    return q;
  }

  /// Rotation by `angle` radians about the unit vector `axis`.
  static Quaternion from_axis_angle(const Vector3& axis, T angle) noexcept {
    using std::cos;
    using std::sin;
    const T h = angle / T(2);
    const Vector3 u = axis.normalized();
    return from_unit_wxyz(cos(h), sin(h) * u.x(), sin(h) * u.y(), sin(h) * u.z());
  }

  T w() const noexcept { return wxyz_[0]; }  ///< scalar part
  T x() const noexcept { return wxyz_[1]; }  ///< vector part, x
  T y() const noexcept { return wxyz_[2]; }  ///< vector part, y
  T z() const noexcept { return wxyz_[3]; }  ///< vector part, z
  const Vector4& wxyz() const noexcept { return wxyz_; }  ///< (w, x, y, z)
  Vector3 vec() const noexcept { return wxyz_.template tail<3>(); }  ///< (x, y, z)

  /// The inverse rotation (for a unit quaternion).
  Quaternion conjugate() const noexcept { return from_unit_wxyz(w(), -x(), -y(), -z()); }
  /// For a unit quaternion the inverse is the conjugate.
  Quaternion inverse() const noexcept { return conjugate(); }

  /// Hamilton product: (a * b) rotates by b first, then by a.
  Quaternion operator*(const Quaternion& b) const noexcept {
    const Quaternion& a = *this;
    return from_unit_wxyz(a.w() * b.w() - a.x() * b.x() - a.y() * b.y() - a.z() * b.z(),
                          a.w() * b.x() + a.x() * b.w() + a.y() * b.z() - a.z() * b.y(),
                          a.w() * b.y() - a.x() * b.z() + a.y() * b.w() + a.z() * b.x(),
                          a.w() * b.z() + a.x() * b.y() - a.y() * b.x() + a.z() * b.w());
  }

  /// Active rotation of a vector: q v q*, computed without building R(q).
  Vector3 operator*(const Vector3& v) const noexcept { return rotate(v); }
  /// Rotates `v` (R(q) v), without forming the matrix.
  Vector3 rotate(const Vector3& v) const noexcept {
    const Vector3 u = vec();
    const Vector3 t = T(2) * u.cross(v);
    return v + w() * t + u.cross(t);
  }

  /// R(q): the rotation matrix of the paper (and of every Hamilton text),
  /// R(q) v = q v q*. With q = world_q_hand it maps hand to world.
  Matrix3 matrix() const noexcept {
    const T w_ = w(), x_ = x(), y_ = y(), z_ = z();
    Matrix3 r;
    r << T(1) - T(2) * (y_ * y_ + z_ * z_), T(2) * (x_ * y_ - w_ * z_), T(2) * (x_ * z_ + w_ * y_),
        T(2) * (x_ * y_ + w_ * z_), T(1) - T(2) * (x_ * x_ + z_ * z_), T(2) * (y_ * z_ - w_ * x_),
        T(2) * (x_ * z_ - w_ * y_), T(2) * (y_ * z_ + w_ * x_), T(1) - T(2) * (x_ * x_ + y_ * y_);
    return r;
  }

  /// The same rotation with w >= 0 (q and -q are one rotation). At w == 0
  /// the first non-zero vector component is made positive, so that the
  /// result is unique.
  Quaternion canonical() const noexcept {
    bool flip = w() < T(0);
    if (w() == T(0)) {
      flip = x() < T(0) || (x() == T(0) && (y() < T(0) || (y() == T(0) && z() < T(0))));
    }
    return flip ? from_unit_wxyz(-w(), -x(), -y(), -z()) : *this;
  }

  /// Restores unit norm after long products or integration (never throws:
  /// the input is already close to unit norm).
  Quaternion renormalized() const noexcept {
    using std::sqrt;
    const T n = sqrt(wxyz_.squaredNorm());
    return from_unit_wxyz(w() / n, x() / n, y() / n, z() / n);
  }

  /// The same rotation in another scalar type (e.g. float for the networks).
  template <class U>
  Quaternion<U> cast() const noexcept {
    return Quaternion<U>::from_unit_wxyz(U(w()), U(x()), U(y()), U(z()));
  }

 private:
  static std::string describe_invalid(T w, T x, T y, T z) {
    std::ostringstream os;
    if constexpr (std::is_floating_point_v<T>) {
      const bool finite = std::isfinite(w) && std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      os << "invalid quaternion (w, x, y, z) = (" << w << ", " << x << ", " << y << ", " << z << "): "
         << (finite ? "zero norm" : "non-finite component");
    } else {
      os << "invalid quaternion";
    }
    return os.str();
  }

  Vector4 wxyz_;
};

using Quatd = Quaternion<double>;  ///< rotations in double: the pose and calibration code
using Quatf = Quaternion<float>;  ///< rotations in float: the networks' inputs

}  // namespace midhmi
