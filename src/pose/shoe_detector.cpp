#include "midhmi/pose/shoe_detector.hpp"

#include <Eigen/Core>

namespace midhmi {

ShoeDetector::ShoeDetector(const Params& p, double rate_hz) : WindowedDetector(p.window_s, rate_hz, p.threshold), p_(p) {}

double ShoeDetector::statistic(const ImuHistory& recent) const noexcept {
  const std::size_t n = samples_in(recent);
  const Eigen::Vector3d mean = mean_acceleration(recent, n);
  const double norm = mean.norm();
  const Eigen::Vector3d g_dir = norm > 0.0 ? Eigen::Vector3d(p_.gravity * mean / norm) : Eigen::Vector3d::Zero();
  const double inv_a = 1.0 / (p_.sigma_acc * p_.sigma_acc);
  const double inv_w = 1.0 / (p_.sigma_gyro * p_.sigma_gyro);
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    t += inv_a * (recent.from_back(k).acc - g_dir).squaredNorm() + inv_w * recent.from_back(k).gyro.squaredNorm();
  }
  return t / double(n);
}

}  // namespace midhmi
