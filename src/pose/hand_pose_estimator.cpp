#include "midhmi/pose/hand_pose_estimator.hpp"

#include <algorithm>

#include "midhmi/core/error.hpp"
#include "midhmi/geometry/frames.hpp"

namespace midhmi {

HandPoseEstimator::HandPoseEstimator(const HandPoseOptions& options, std::unique_ptr<StationarityDetector> detector,
                                     std::unique_ptr<PositionEstimator> estimator)
    : o_(options),
      detector_(std::move(detector)),
      estimator_(std::move(estimator)),
      filter_(options.filter),
      history_(std::max(options.history_capacity, detector_ ? detector_->window_samples() : 1)) {
  if (!detector_) throw ConfigError("HandPoseEstimator needs a stationarity detector");
  if (!estimator_) throw ConfigError("HandPoseEstimator needs a position estimator");
  if (o_.gravity_mode == GravityMode::removed && o_.attitude == AttitudeSource::filter) {
    throw ConfigError(
        "linear acceleration (gravity removed) carries no tilt information, so the attitude filter cannot "
        "level: use the IMU's quaternion as the attitude source, or give specific force");
  }
}

void HandPoseEstimator::reset() noexcept {
  detector_->reset();
  estimator_->reset();
  filter_.reset();
  history_.clear();
  pose_ = HandPose{};
  have_previous_ = false;
}

const HandPose& HandPoseEstimator::update(const ImuSample& sample, const Quatd* imuworld_q_hand) noexcept {
  const double dt = have_previous_ ? sample.t - t_previous_ : 0.0;
  if (have_previous_ && !(dt > 0.0)) return pose_;  // out of order or repeated: ignored

  Quatd nav_q_hand;
  Eigen::Vector3d f_body = sample.acc;
  if (o_.attitude == AttitudeSource::imu_quaternion) {
    if (imuworld_q_hand == nullptr) {
      pose_.valid = false;
      return pose_;
    }
    nav_q_hand = *imuworld_q_hand;
    if (o_.gravity_mode == GravityMode::removed) {
      f_body += nav_q_hand.inverse() * level_specific_force_at_rest(o_.gravity);
    }
  } else {
    nav_q_hand = filter_.update(dt, sample.gyro, f_body);
  }

  ImuSample body = sample;
  body.acc = f_body;  // detectors read specific force
  history_.push_back(body);
  const bool stationary = detector_->is_stationary(history_);

  InertialInput in;
  in.t = sample.t;
  in.dt = dt;
  in.specific_force_body = f_body;
  in.gyro_body = sample.gyro;
  in.linear_acc_nav = nav_q_hand * f_body - level_specific_force_at_rest(o_.gravity);
  in.nav_q_body = nav_q_hand;
  in.stationary = stationary;
  const InertialState& s = estimator_->update(in);

  const Eigen::Vector3d p = o_.q_offset * s.nav_p_body;
  pose_.delta_p = have_previous_ && pose_.valid ? Eigen::Vector3d(p - pose_.world_p_hand) : Eigen::Vector3d::Zero();
  pose_.t = sample.t;
  pose_.world_p_hand = p;
  pose_.world_v_hand = o_.q_offset * s.nav_v_body;
  pose_.world_q_hand = apply_offset(o_.q_offset, s.nav_q_body);
  pose_.alpha = s.alpha;
  pose_.stationary = stationary;
  pose_.valid = true;
  t_previous_ = sample.t;
  have_previous_ = true;
  return pose_;
}

}  // namespace midhmi
