#pragma once
// ARED, the angular rate energy detector: at rest when the RMS angular rate
// over the newest window is below a threshold (rad/s):
//   T = 1/W sum_k |w_k|^2 < threshold^2.
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

class AredDetector final : public StationarityDetector {
 public:
  struct Params {
    double window_s = 0.025;     ///< seconds
    double max_rate_rms = 0.5;   ///< rad/s
  };

  AredDetector(const Params& p, double rate_hz) : p_(p), window_(window_length(p.window_s, rate_hz)) {}

  std::size_t window_samples() const noexcept override { return window_; }
  std::string_view name() const noexcept override { return "ared"; }

  /// Mean squared angular rate over the window, (rad/s)^2.
  double statistic(const ImuHistory& recent) const noexcept {
    const std::size_t n = std::min(window_, recent.size());
    double t = 0.0;
    for (std::size_t k = 0; k < n; ++k) t += recent.from_back(k).gyro.squaredNorm();
    return t / double(n);
  }
  bool is_stationary(const ImuHistory& recent) noexcept override {
    return statistic(recent) < p_.max_rate_rms * p_.max_rate_rms;
  }

 private:
  Params p_;
  std::size_t window_;
};

}  // namespace midhmi
