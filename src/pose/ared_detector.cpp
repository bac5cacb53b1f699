#include "midhmi/pose/ared_detector.hpp"

namespace midhmi {

AredDetector::AredDetector(const Params& p, double rate_hz) : WindowedDetector(p.window_s, rate_hz, p.max_rate_rms * p.max_rate_rms) {}

double AredDetector::statistic(const ImuHistory& recent) const noexcept {
  const std::size_t n = samples_in(recent);
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) t += recent.from_back(k).gyro.squaredNorm();
  return t / double(n);
}

}  // namespace midhmi
