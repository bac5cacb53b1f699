#pragma once
// Detectors and position estimators by name, as the CLI and the Decoder
// select them: detectors shoe | ared | mav | labels, estimators
// soft-zupt | naive | ekf.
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
  std::string name = "shoe";
  ShoeDetector::Params shoe;
  AredDetector::Params ared;
  MavDetector::Params mav;
  /// For any other name: a detector made elsewhere, e.g. the stationarity
  /// MLP of a model file ("mlp"; the CLI loads it), so that this module
  /// needs no model code. Called once per estimator.
  std::function<std::unique_ptr<StationarityDetector>()> make;
};

struct EstimatorConfig {
  std::string name = "soft-zupt";
  SoftZupt::Params soft_zupt;
  ZuptEkf::Params ekf;
};

inline std::unique_ptr<StationarityDetector> make_detector(const DetectorConfig& c, double rate_hz) {
  if (c.name == "shoe") return std::make_unique<ShoeDetector>(c.shoe, rate_hz);
  if (c.name == "ared") return std::make_unique<AredDetector>(c.ared, rate_hz);
  if (c.name == "mav") return std::make_unique<MavDetector>(c.mav, rate_hz);
  if (c.name == "labels" || c.name == "column") return std::make_unique<LabelDetector>();
  if (c.make) return c.make();
  throw ConfigError("unknown stationarity detector '" + c.name + "' (expected shoe, ared, mav or labels)");
}

inline std::unique_ptr<PositionEstimator> make_position_estimator(const EstimatorConfig& c) {
  if (c.name == "soft-zupt") return std::make_unique<SoftZupt>(c.soft_zupt);
  if (c.name == "naive") return std::make_unique<SoftZupt>(SoftZupt::naive());
  if (c.name == "ekf") return std::make_unique<ZuptEkf>(c.ekf);
  throw ConfigError("unknown position estimator '" + c.name + "' (expected soft-zupt, naive or ekf)");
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
