#pragma once
// Gravity and the two kinds of accelerometer output (docs/conventions.md).
#include <Eigen/Core>

#include "midhmi/core/imu.hpp"

namespace midhmi {

/// Standard gravity, m/s^2.
inline constexpr double kStandardGravity = 9.80665;

/// The specific force of a body at rest, in a z-up level frame: (0, 0, g).
inline Eigen::Vector3d level_specific_force_at_rest(double g = kStandardGravity) noexcept {
  return Eigen::Vector3d(0.0, 0.0, g);
}

}  // namespace midhmi
