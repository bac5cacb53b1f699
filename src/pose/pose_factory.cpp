#include "midhmi/pose/pose_factory.hpp"

#include "midhmi/core/error.hpp"

namespace midhmi {

std::unique_ptr<StationarityDetector> make_detector(const DetectorConfig& c, double rate_hz) {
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

std::unique_ptr<PositionEstimator> make_position_estimator(const EstimatorConfig& c) {
  switch (c.kind) {
    case EstimatorKind::soft_zupt: return std::make_unique<SoftZupt>(c.soft_zupt);
    case EstimatorKind::naive: return std::make_unique<SoftZupt>(SoftZupt::naive());
    case EstimatorKind::ekf: return std::make_unique<ZuptEkf>(c.ekf);
  }
  throw ConfigError("unknown position estimator");
}

HandPoseEstimator make_hand_pose_estimator(const PoseConfig& c, double rate_hz) {
  return HandPoseEstimator(c.options, make_detector(c.detector, rate_hz), make_position_estimator(c.estimator));
}

}  // namespace midhmi
