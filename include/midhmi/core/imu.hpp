#pragma once
// An inertial sample and what its accelerometer reports: the types that
// recordings, drivers, importers and the pose estimators share, so that
// none of the lower modules needs the pose module for them.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"
#include "midhmi/core/ring_buffer.hpp"

namespace midhmi {

/// What an accelerometer stream holds. Always stated, never guessed.
enum class GravityMode {
  /// Specific force, as an accelerometer measures it: +g along world +z at rest.
  included,
  /// Linear acceleration with gravity already removed (e.g. the LPMS-B2's
  /// "linear acceleration" output).
  removed,
};

inline std::string_view to_string(GravityMode m) noexcept { return m == GravityMode::included ? "included" : "removed"; }

inline GravityMode parse_gravity_mode(std::string_view s) {
  if (s == "included") return GravityMode::included;
  if (s == "removed") return GravityMode::removed;
  throw ConfigError("unknown gravity mode '" + std::string(s) + "' (expected 'included' or 'removed')");
}

/// A body-frame IMU sample. `acc` is specific force or linear acceleration
/// as the stream's GravityMode says; `gyro` is the angular rate.
struct ImuSample {
  double t = 0.0;                                  ///< seconds, session clock
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();   ///< m/s^2, body frame
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  ///< rad/s, body frame
  /// An external stationarity label for this sample: 1 stationary, 0
  /// moving, -1 none. Read only by LabelDetector.
  std::int8_t stationary_label = -1;
};

/// The most recent samples, for the stationarity detectors: from_back(0) is
/// the newest. Fixed capacity, so a push never allocates.
using ImuHistory = RingBuffer<ImuSample>;

}  // namespace midhmi
