#pragma once
// Acceleration moving variance (AMVD): at rest when the specific force
// barely varies over the newest window:
//   T = 1/W sum_k |a_k - a_mean|^2 < threshold^2   (threshold in m/s^2).
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

/// At rest while the specific force's variance over the newest window stays below a threshold.
class MavDetector final : public WindowedDetector {
 public:
  /// The window and the threshold, as a standard deviation.
  struct Params {
    double window_s = 0.025;   ///< seconds
    double max_acc_std = 0.3;  ///< m/s^2
  };

  /// ConfigError when window_length() rejects `p.window_s` at `rate_hz` (the IMU's sampling rate, Hz).
  MavDetector(const Params& p, double rate_hz);

  std::string_view name() const noexcept override { return "mav"; }

  /// Total variance of the acceleration over the window, (m/s^2)^2.
  double statistic(const ImuHistory& recent) const noexcept override;
};

}  // namespace midhmi
