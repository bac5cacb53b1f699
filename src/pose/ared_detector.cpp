#include "midhmi/pose/ared_detector.hpp"

#include <algorithm>

namespace midhmi {

AredDetector::AredDetector(const Params& p, double rate_hz) : p_(p), window_(window_length(p.window_s, rate_hz)) {}

double AredDetector::statistic(const ImuHistory& recent) const noexcept {
  const std::size_t n = std::min(window_, recent.size());
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) t += recent.from_back(k).gyro.squaredNorm();
  return t / double(n);
}

bool AredDetector::is_stationary(const ImuHistory& recent) noexcept {
  return statistic(recent) < p_.max_rate_rms * p_.max_rate_rms;
}

}  // namespace midhmi
