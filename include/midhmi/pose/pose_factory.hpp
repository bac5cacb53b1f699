#pragma once
// Detectors and position estimators by kind (pose_kinds.hpp), as the CLI
// and the Decoder select them.
#include <functional>
#include <memory>

#include "midhmi/pose/ared_detector.hpp"
#include "midhmi/pose/hand_pose_estimator.hpp"
#include "midhmi/pose/label_detector.hpp"
#include "midhmi/pose/mav_detector.hpp"
#include "midhmi/pose/shoe_detector.hpp"
#include "midhmi/pose/soft_zupt.hpp"
#include "midhmi/pose/zupt_ekf.hpp"

namespace midhmi {

/// Which stationarity detector, with the parameters of each kind (only the chosen one's are read).
struct DetectorConfig {
  DetectorKind kind = DetectorKind::shoe;  ///< which detector make_detector() builds
  ShoeDetector::Params shoe;  ///< for DetectorKind::shoe
  AredDetector::Params ared;  ///< for DetectorKind::ared
  MavDetector::Params mav;  ///< for DetectorKind::mav
  /// For DetectorKind::mlp: the detector made elsewhere (the stationarity
  /// MLP of a model file, which the caller loads), so that this module
  /// needs no model code. Called once per estimator.
  std::function<std::unique_ptr<StationarityDetector>()> make;
};

/// Which position estimator, with the parameters of each kind (only the chosen one's are read).
struct EstimatorConfig {
  EstimatorKind kind = EstimatorKind::soft_zupt;  ///< which estimator make_position_estimator() builds
  SoftZupt::Params soft_zupt;  ///< for EstimatorKind::soft_zupt (EstimatorKind::naive has fixed ones)
  ZuptEkf::Params ekf;  ///< for EstimatorKind::ekf
};

/// The detector `c.kind` names, for samples at `rate_hz`. ConfigError for
/// DetectorKind::mlp without `c.make`, or a window length window_length()
/// rejects.
std::unique_ptr<StationarityDetector> make_detector(const DetectorConfig& c, double rate_hz);

/// The position estimator `c.kind` names.
std::unique_ptr<PositionEstimator> make_position_estimator(const EstimatorConfig& c);

/// Everything that defines a hand pose pipeline.
struct PoseConfig {
  HandPoseOptions options;  ///< attitude source, gravity mode, calibration offset
  DetectorConfig detector;  ///< the stationarity detector and its parameters
  EstimatorConfig estimator;  ///< the position estimator and its parameters
};

/// The whole pipeline of `c` for hand IMU samples at `rate_hz`.
HandPoseEstimator make_hand_pose_estimator(const PoseConfig& c, double rate_hz);

}  // namespace midhmi
