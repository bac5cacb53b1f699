#include "midhmi/pose/stationarity_detector.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi {

std::size_t window_length(double window_s, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw ConfigError("sampling rate must be positive, got " + std::to_string(rate_hz) + " Hz");
  if (!(window_s >= 0.0) || !std::isfinite(window_s))
    throw ConfigError("window length must be non-negative, got " + std::to_string(window_s) + " s");
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(window_s * rate_hz)));
}

WindowedDetector::WindowedDetector(double window_s, double rate_hz, double threshold)
    : window_(window_length(window_s, rate_hz)), threshold_(threshold) {}

Eigen::Vector3d mean_acceleration(const ImuHistory& recent, std::size_t n) noexcept {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) mean += recent.from_back(k).acc;
  return mean / double(n);
}

}  // namespace midhmi
