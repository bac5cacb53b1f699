#pragma once
// The choices of a hand pose pipeline, as values (strings appear only where
// a user writes them: command lines, files). Light on purpose: the Decoder's
// public header names them without pulling in the estimators.
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"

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
inline std::string_view to_string(DetectorKind k) noexcept {
  switch (k) {
    case DetectorKind::shoe: return "shoe";
    case DetectorKind::ared: return "ared";
    case DetectorKind::mav: return "mav";
    case DetectorKind::labels: return "labels";
    case DetectorKind::mlp: return "mlp";
  }
  return "?";
}
/// ConfigError naming the text and the choices.
inline DetectorKind parse_detector_kind(std::string_view s) {
  for (DetectorKind k : {DetectorKind::shoe, DetectorKind::ared, DetectorKind::mav, DetectorKind::labels, DetectorKind::mlp})
    if (s == to_string(k)) return k;
  throw ConfigError("unknown stationarity detector '" + std::string(s) + "' (expected shoe, ared, mav, labels or mlp)");
}

/// "soft-zupt", "naive", "ekf".
inline std::string_view to_string(EstimatorKind k) noexcept {
  switch (k) {
    case EstimatorKind::soft_zupt: return "soft-zupt";
    case EstimatorKind::naive: return "naive";
    case EstimatorKind::ekf: return "ekf";
  }
  return "?";
}
/// ConfigError naming the text and the choices.
inline EstimatorKind parse_estimator_kind(std::string_view s) {
  for (EstimatorKind k : {EstimatorKind::soft_zupt, EstimatorKind::naive, EstimatorKind::ekf})
    if (s == to_string(k)) return k;
  throw ConfigError("unknown position estimator '" + std::string(s) + "' (expected soft-zupt, naive or ekf)");
}

/// "quaternion" or "filter".
inline std::string_view to_string(AttitudeSource a) noexcept { return a == AttitudeSource::imu_quaternion ? "quaternion" : "filter"; }
/// ConfigError naming the text and the choices.
inline AttitudeSource parse_attitude_source(std::string_view s) {
  if (s == "quaternion") return AttitudeSource::imu_quaternion;
  if (s == "filter") return AttitudeSource::filter;
  throw ConfigError("unknown attitude source '" + std::string(s) + "' (expected 'quaternion' or 'filter')");
}

}  // namespace midhmi
