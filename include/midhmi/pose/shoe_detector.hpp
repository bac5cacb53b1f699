#pragma once
// SHOE, the stance hypothesis optimal detector (Skog et al., "Zero-velocity
// detection: an algorithm evaluation", IEEE TBME 2010; OpenShoe): the
// generalised likelihood ratio test that the IMU is at rest, i.e. its
// specific force is gravity-sized and constant in direction and its
// angular rate is zero:
//   T = 1/W sum_k ( |a_k - g a_mean/|a_mean||^2 / sigma_a^2 + |w_k|^2 / sigma_w^2 ),
// stationary when T < threshold. Causal: the window is the W newest samples.
#include <Eigen/Core>

#include "midhmi/pose/gravity.hpp"
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

class ShoeDetector final : public StationarityDetector {
 public:
  struct Params {
    // Defaults suit a hand-worn IMU (LPMS-B2 class, 400 Hz): at rest T is a
    // few units, in a reach hundreds to thousands. Foot-mounted IMUs move far
    // more violently; see eval::pyshoe_shoe_params for their settings.
    double window_s = 0.025;          ///< window length, seconds (10 samples at 400 Hz)
    double sigma_acc = 0.05;          ///< accelerometer noise std, m/s^2 (the test's weighting)
    double sigma_gyro = 0.5 * 3.14159265358979323846 / 180.0;  ///< gyroscope noise std, rad/s
    double threshold = 50.0;          ///< on T (dimensionless)
    double gravity = kStandardGravity;  ///< m/s^2
  };

  ShoeDetector(const Params& p, double rate_hz) : p_(p), window_(window_length(p.window_s, rate_hz)) {}

  std::size_t window_samples() const noexcept override { return window_; }
  std::string_view name() const noexcept override { return "shoe"; }

  /// The test statistic T over the newest window (or what is there).
  double statistic(const ImuHistory& recent) const noexcept {
    const std::size_t n = std::min(window_, recent.size());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < n; ++k) mean += recent.from_back(k).acc;
    mean /= double(n);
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

  bool is_stationary(const ImuHistory& recent) noexcept override { return statistic(recent) < p_.threshold; }
  const Params& params() const noexcept { return p_; }

 private:
  Params p_;
  std::size_t window_;
};

}  // namespace midhmi
