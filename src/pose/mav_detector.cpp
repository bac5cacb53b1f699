#include "midhmi/pose/mav_detector.hpp"

#include <Eigen/Core>
#include <algorithm>

namespace midhmi {

MavDetector::MavDetector(const Params& p, double rate_hz) : p_(p), window_(window_length(p.window_s, rate_hz)) {}

double MavDetector::statistic(const ImuHistory& recent) const noexcept {
  const std::size_t n = std::min(window_, recent.size());
  const Eigen::Vector3d mean = mean_acceleration(recent, n);
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) t += (recent.from_back(k).acc - mean).squaredNorm();
  return t / double(n);
}

bool MavDetector::is_stationary(const ImuHistory& recent) noexcept {
  return statistic(recent) < p_.max_acc_std * p_.max_acc_std;
}

}  // namespace midhmi
