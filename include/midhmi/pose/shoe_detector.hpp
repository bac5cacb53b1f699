#pragma once
// SHOE, the stance hypothesis optimal detector (Skog et al., "Zero-velocity
// detection: an algorithm evaluation", IEEE TBME 2010; OpenShoe): the
// generalised likelihood ratio test that the IMU is at rest, i.e. its
// specific force is gravity-sized and constant in direction and its
// angular rate is zero:
//   T = 1/W sum_k ( |a_k - g a_mean/|a_mean||^2 / sigma_a^2 + |w_k|^2 / sigma_w^2 ),
// stationary when T < threshold. Causal: the window is the W newest samples.
#include "midhmi/pose/gravity.hpp"
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

/// SHOE (Skog et al. 2010): the likelihood-ratio test that the IMU is at rest, over the newest window.
class ShoeDetector final : public WindowedDetector {
 public:
  /// Noise levels that weight the test, the threshold on T, and the window.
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

  /// ConfigError when window_length() rejects `p.window_s` at `rate_hz` (the IMU's sampling rate, Hz).
  ShoeDetector(const Params& p, double rate_hz);

  std::string_view name() const noexcept override { return "shoe"; }

  /// The test statistic T over the newest window (or what is there).
  double statistic(const ImuHistory& recent) const noexcept override;

  const Params& params() const noexcept { return p_; }  ///< as constructed

 private:
  Params p_;
};

}  // namespace midhmi
