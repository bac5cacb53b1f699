#pragma once
// The choices of a hand pose pipeline, as values (strings appear only where
// a user writes them: command lines, files). Light on purpose: the Decoder's
// public header names them without pulling in the estimators.
#include <string_view>

namespace midhmi {

/// The stationarity detector.
enum class DetectorKind {
  shoe,    ///< SHOE, the generalised likelihood ratio test (Skog et al.)
  ared,    ///< angular rate energy
  mav,     ///< moving variance of the acceleration
  labels,  ///< external labels in the samples (ImuSample::stationary_label)
  mlp,     ///< the stationarity MLP of a model file (made by the models module)
};

/// The position estimator.
enum class EstimatorKind {
  soft_zupt,  ///< the paper's Soft-ZUPT (Algorithm 1)
  naive,      ///< plain integration, no zero-velocity use (a reference)
  ekf,        ///< the ZUPT error-state Kalman filter
};

/// Where the hand's attitude comes from.
enum class AttitudeSource {
  imu_quaternion,  ///< the IMU's on-board orientation, imuworld_q_hand
  filter,          ///< AttitudeFilter on gyro and accelerometer
};

/// "shoe", "ared", "mav", "labels", "mlp".
std::string_view to_string(DetectorKind k) noexcept;
/// ConfigError naming the text and the choices.
DetectorKind parse_detector_kind(std::string_view s);

/// "soft-zupt", "naive", "ekf".
std::string_view to_string(EstimatorKind k) noexcept;
/// ConfigError naming the text and the choices.
EstimatorKind parse_estimator_kind(std::string_view s);

/// "quaternion" or "filter".
std::string_view to_string(AttitudeSource a) noexcept;
/// ConfigError naming the text and the choices.
AttitudeSource parse_attitude_source(std::string_view s);

}  // namespace midhmi
