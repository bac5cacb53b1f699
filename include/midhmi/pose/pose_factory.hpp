#pragma once
// Detectors and position estimators by kind (pose_kinds.hpp), as the CLI
// and the Decoder select them.
#include <functional>
#include <memory>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/pose/ared_detector.hpp"
#include "midhmi/pose/hand_pose_estimator.hpp"
#include "midhmi/pose/label_detector.hpp"
#include "midhmi/pose/mav_detector.hpp"
#include "midhmi/pose/shoe_detector.hpp"
#include "midhmi/pose/soft_zupt.hpp"
#include "midhmi/pose/zupt_ekf.hpp"

namespace midhmi {

struct DetectorConfig {
  DetectorKind kind = DetectorKind::shoe;
  ShoeDetector::Params shoe;
  AredDetector::Params ared;
  MavDetector::Params mav;
  /// For DetectorKind::mlp: the detector made elsewhere (the stationarity
  /// MLP of a model file, which the caller loads), so that this module
  /// needs no model code. Called once per estimator.
  std::function<std::unique_ptr<StationarityDetector>()> make;
};

struct EstimatorConfig {
  EstimatorKind kind = EstimatorKind::soft_zupt;
  SoftZupt::Params soft_zupt;
  ZuptEkf::Params ekf;
};

inline std::unique_ptr<StationarityDetector> make_detector(const DetectorConfig& c, double rate_hz) {
  switch (c.kind) {
    case DetectorKind::shoe: return std::make_unique<ShoeDetector>(c.shoe, rate_hz);
    case DetectorKind::ared: return std::make_unique<AredDetector>(c.ared, rate_hz);
    case DetectorKind::mav: return std::make_unique<MavDetector>(c.mav, rate_hz);
    case DetectorKind::labels: return std::make_unique<LabelDetector>();
    case DetectorKind::mlp:
      if (c.make) return c.make();
      throw ConfigError("the stationarity detector 'mlp' needs a model file's network (none was given)");
  }
  throw ConfigError("unknown stationarity detector");
}

inline std::unique_ptr<PositionEstimator> make_position_estimator(const EstimatorConfig& c) {
  switch (c.kind) {
    case EstimatorKind::soft_zupt: return std::make_unique<SoftZupt>(c.soft_zupt);
    case EstimatorKind::naive: return std::make_unique<SoftZupt>(SoftZupt::naive());
    case EstimatorKind::ekf: return std::make_unique<ZuptEkf>(c.ekf);
  }
  throw ConfigError("unknown position estimator");
}

/// Everything that defines a hand pose pipeline.
struct PoseConfig {
  HandPoseOptions options;
  DetectorConfig detector;
  EstimatorConfig estimator;
};

inline HandPoseEstimator make_hand_pose_estimator(const PoseConfig& c, double rate_hz) {
  return HandPoseEstimator(c.options, make_detector(c.detector, rate_hz), make_position_estimator(c.estimator));
}

}  // namespace midhmi
