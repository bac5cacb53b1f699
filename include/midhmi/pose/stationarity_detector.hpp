#pragma once
// The interface of every zero-velocity (stationarity) detector: the
// classical SHOE, ARED and moving-variance tests, external labels, and the
// stationarity MLP of the model contract (models/stationarity_mlp.hpp),
// which reads the newest six samples.
#include <cstddef>
#include <string_view>

#include "midhmi/core/imu.hpp"

namespace midhmi {

class StationarityDetector {
 public:
  virtual ~StationarityDetector() = default;

  /// How many of the newest samples the detector reads (recent.from_back(0 .. n-1)).
  virtual std::size_t window_samples() const noexcept = 0;

  /// Decides for the newest sample, recent.from_back(0); `recent` holds at least one
  /// sample and at most its capacity. With fewer than window_samples()
  /// samples (at start-up) a detector decides on what is there.
  /// true = stationary (zero velocity).
  virtual bool is_stationary(const ImuHistory& recent) noexcept = 0;

  virtual void reset() noexcept {}
  virtual std::string_view name() const noexcept = 0;
};

}  // namespace midhmi

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi {

/// A window given in seconds as a sample count at `rate_hz` (at least 1).
inline std::size_t window_length(double window_s, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw ConfigError("sampling rate must be positive, got " + std::to_string(rate_hz) + " Hz");
  if (!(window_s >= 0.0) || !std::isfinite(window_s))
    throw ConfigError("window length must be non-negative, got " + std::to_string(window_s) + " s");
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(window_s * rate_hz)));
}

}  // namespace midhmi
