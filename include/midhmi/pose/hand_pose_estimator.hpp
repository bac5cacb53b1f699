#pragma once
// Hand pose from the hand IMU (the paper's SZPR pipeline): attitude source
// (the IMU's own quaternion, or the attitude filter) -> q_offset ->
// stationarity detector -> position estimator (Soft-ZUPT or ZUPT-EKF).
// Per IMU sample it gives p_hat(t), W_q_H(t) and the teleoperation
// increment delta_p(t) = p_hat(t) - p_hat(t-1).
//
// Frames: the attitude source defines a level, z-up "nav" frame (the IMU's
// world, or the filter's, yaw 0 at start). Gravity is removed there, the
// estimator integrates there, and q_offset = world_q_nav maps the result to
// the world: world_p_hand = q_offset * nav_p_hand, W_q_H = q_offset * nav_q_hand.
//
// Real time: after construction update() allocates nothing.
#include <memory>
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"
#include "midhmi/geometry/frames.hpp"
#include "midhmi/pose/attitude_filter.hpp"
#include "midhmi/pose/gravity.hpp"
#include "midhmi/pose/pose_kinds.hpp"
#include "midhmi/core/imu.hpp"
#include "midhmi/pose/position_estimator.hpp"
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

struct HandPoseOptions {
  GravityMode gravity_mode = GravityMode::included;
  AttitudeSource attitude = AttitudeSource::filter;
  Quatd q_offset;  ///< world_q_nav (world_q_imuworld); identity when not calibrated
  AttitudeFilter::Params filter;
  double gravity = kStandardGravity;
  std::size_t history_capacity = 64;  ///< samples kept for the detector (>= its window)
};

struct HandPose {
  double t = 0.0;
  Eigen::Vector3d world_p_hand = Eigen::Vector3d::Zero();  ///< p_hat(t), m
  Eigen::Vector3d world_v_hand = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d delta_p = Eigen::Vector3d::Zero();       ///< p_hat(t) - p_hat(t-1), m
  Quatd world_q_hand;                                      ///< W_q_H(t)
  double alpha = 0.0;
  bool stationary = false;
  bool valid = false;  ///< false until a usable attitude exists (e.g. no quaternion given)
};

class HandPoseEstimator {
 public:
  HandPoseEstimator(const HandPoseOptions& options, std::unique_ptr<StationarityDetector> detector,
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

  void reset() noexcept {
    detector_->reset();
    estimator_->reset();
    filter_.reset();
    history_.clear();
    pose_ = HandPose{};
    have_previous_ = false;
  }

  /// One hand IMU sample (body frame). `imuworld_q_hand` is the IMU's
  /// on-board orientation, needed when the attitude source is the IMU.
  const HandPose& update(const ImuSample& sample, const Quatd* imuworld_q_hand = nullptr) noexcept {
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

  const HandPose& pose() const noexcept { return pose_; }
  const HandPoseOptions& options() const noexcept { return o_; }
  StationarityDetector& detector() noexcept { return *detector_; }
  PositionEstimator& estimator() noexcept { return *estimator_; }
  const AttitudeFilter& attitude_filter() const noexcept { return filter_; }

 private:
  HandPoseOptions o_;
  std::unique_ptr<StationarityDetector> detector_;
  std::unique_ptr<PositionEstimator> estimator_;
  AttitudeFilter filter_;
  ImuHistory history_;
  HandPose pose_;
  double t_previous_ = 0.0;
  bool have_previous_ = false;
};

}  // namespace midhmi
