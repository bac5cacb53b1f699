#pragma once
// ARED, the angular rate energy detector: at rest when the RMS angular rate
// over the newest window is below a threshold (rad/s):
//   T = 1/W sum_k |w_k|^2 < threshold^2.
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

/// At rest while the RMS angular rate over the newest window stays below a threshold.
class AredDetector final : public WindowedDetector {
 public:
  /// The window and the threshold on the RMS rate.
  struct Params {
    double window_s = 0.025;     ///< seconds
    double max_rate_rms = 0.5;   ///< rad/s
  };

  /// ConfigError when window_length() rejects `p.window_s` at `rate_hz` (the IMU's sampling rate, Hz).
  AredDetector(const Params& p, double rate_hz);

  std::string_view name() const noexcept override { return "ared"; }

  /// Mean squared angular rate over the window, (rad/s)^2.
  double statistic(const ImuHistory& recent) const noexcept override;
};

}  // namespace midhmi
