#include "midhmi/pose/pose_kinds.hpp"

#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi {

std::string_view to_string(DetectorKind k) noexcept {
  switch (k) {
    case DetectorKind::shoe: return "shoe";
    case DetectorKind::ared: return "ared";
    case DetectorKind::mav: return "mav";
    case DetectorKind::labels: return "labels";
    case DetectorKind::mlp: return "mlp";
  }
  return "?";
}

DetectorKind parse_detector_kind(std::string_view s) {
  for (DetectorKind k : {DetectorKind::shoe, DetectorKind::ared, DetectorKind::mav, DetectorKind::labels, DetectorKind::mlp})
    if (s == to_string(k)) return k;
  throw ConfigError("unknown stationarity detector '" + std::string(s) + "' (expected shoe, ared, mav, labels or mlp)");
}

std::string_view to_string(EstimatorKind k) noexcept {
  switch (k) {
    case EstimatorKind::soft_zupt: return "soft-zupt";
    case EstimatorKind::naive: return "naive";
    case EstimatorKind::ekf: return "ekf";
  }
  return "?";
}

EstimatorKind parse_estimator_kind(std::string_view s) {
  for (EstimatorKind k : {EstimatorKind::soft_zupt, EstimatorKind::naive, EstimatorKind::ekf})
    if (s == to_string(k)) return k;
  throw ConfigError("unknown position estimator '" + std::string(s) + "' (expected soft-zupt, naive or ekf)");
}

std::string_view to_string(AttitudeSource a) noexcept { return a == AttitudeSource::imu_quaternion ? "quaternion" : "filter"; }

AttitudeSource parse_attitude_source(std::string_view s) {
  if (s == "quaternion") return AttitudeSource::imu_quaternion;
  if (s == "filter") return AttitudeSource::filter;
  throw ConfigError("unknown attitude source '" + std::string(s) + "' (expected 'quaternion' or 'filter')");
}

}  // namespace midhmi
