#pragma once
// Acceleration moving variance (AMVD): at rest when the specific force
// barely varies over the newest window:
//   T = 1/W sum_k |a_k - a_mean|^2 < threshold^2   (threshold in m/s^2).
#include <Eigen/Core>

#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

class MavDetector final : public StationarityDetector {
 public:
  struct Params {
    double window_s = 0.025;   ///< seconds
    double max_acc_std = 0.3;  ///< m/s^2
  };

  MavDetector(const Params& p, double rate_hz) : p_(p), window_(window_length(p.window_s, rate_hz)) {}

  std::size_t window_samples() const noexcept override { return window_; }
  std::string_view name() const noexcept override { return "mav"; }

  /// Total variance of the acceleration over the window, (m/s^2)^2.
  double statistic(const ImuHistory& recent) const noexcept {
    const std::size_t n = std::min(window_, recent.size());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < n; ++k) mean += recent.from_back(k).acc;
    mean /= double(n);
    double t = 0.0;
    for (std::size_t k = 0; k < n; ++k) t += (recent.from_back(k).acc - mean).squaredNorm();
    return t / double(n);
  }
  bool is_stationary(const ImuHistory& recent) noexcept override {
    return statistic(recent) < p_.max_acc_std * p_.max_acc_std;
  }

 private:
  Params p_;
  std::size_t window_;
};

}  // namespace midhmi
