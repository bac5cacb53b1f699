#include "midhmi/pose/mav_detector.hpp"

#include <Eigen/Core>

namespace midhmi {

MavDetector::MavDetector(const Params& p, double rate_hz) : WindowedDetector(p.window_s, rate_hz, p.max_acc_std * p.max_acc_std) {}

double MavDetector::statistic(const ImuHistory& recent) const noexcept {
  const std::size_t n = samples_in(recent);
  const Eigen::Vector3d mean = mean_acceleration(recent, n);
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) t += (recent.from_back(k).acc - mean).squaredNorm();
  return t / double(n);
}

}  // namespace midhmi
