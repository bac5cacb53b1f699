#pragma once
// The interface of every zero-velocity (stationarity) detector: the
// classical SHOE, ARED and moving-variance tests, external labels, and the
// stationarity MLP of the model contract (models/stationarity_mlp.hpp),
// which reads the newest six samples.
#include <algorithm>
#include <cstddef>
#include <string_view>

#include "midhmi/core/imu.hpp"

namespace midhmi {

/// A zero-velocity detector: decides per hand IMU sample from the newest few whether the hand is at rest.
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

  /// Forgets any state kept between samples (the stateless tests keep none).
  virtual void reset() noexcept {}
  /// The name the CLI and the configuration files use ("shoe", "ared", "mav", "labels", "mlp").
  virtual std::string_view name() const noexcept = 0;
};

/// The classical tests (SHOE, ARED, MAV): a statistic over the newest window,
/// stationary while it stays below a threshold.
class WindowedDetector : public StationarityDetector {
 public:
  std::size_t window_samples() const noexcept final { return window_; }
  /// The test statistic over the newest window_samples() samples (or what is there).
  virtual double statistic(const ImuHistory& recent) const noexcept = 0;
  bool is_stationary(const ImuHistory& recent) noexcept final { return statistic(recent) < threshold_; }

 protected:
  /// ConfigError when window_length() rejects `window_s` at `rate_hz` (the IMU's
  /// sampling rate, Hz); `threshold` is on statistic().
  WindowedDetector(double window_s, double rate_hz, double threshold);

  /// The samples of the newest window that `recent` holds (1 .. window_samples()).
  std::size_t samples_in(const ImuHistory& recent) const noexcept { return std::min(window_, recent.size()); }

 private:
  std::size_t window_;
  double threshold_;
};

/// A window given in seconds as a sample count at `rate_hz` (at least 1).
/// ConfigError for a rate that is not positive and finite, or a window
/// that is negative or not finite.
std::size_t window_length(double window_s, double rate_hz);

/// The mean specific force of the newest `n` samples of `recent` (n >= 1,
/// at most its size): the gravity estimate of the SHOE and MAV detectors.
Eigen::Vector3d mean_acceleration(const ImuHistory& recent, std::size_t n) noexcept;

}  // namespace midhmi
