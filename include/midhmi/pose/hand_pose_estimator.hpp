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

#include "midhmi/pose/attitude_filter.hpp"
#include "midhmi/pose/gravity.hpp"
#include "midhmi/pose/pose_kinds.hpp"
#include "midhmi/core/imu.hpp"
#include "midhmi/pose/position_estimator.hpp"
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

/// Where the attitude comes from, what the accelerometer reports, and the calibration offset.
struct HandPoseOptions {
  GravityMode gravity_mode = GravityMode::included;  ///< what the hand IMU's acc field holds
  /// The IMU's on-board quaternion, or the attitude filter on gyro and acc.
  AttitudeSource attitude = AttitudeSource::filter;
  Quatd q_offset;  ///< world_q_nav (world_q_imuworld); identity when not calibrated
  AttitudeFilter::Params filter;  ///< used when `attitude` is AttitudeSource::filter
  double gravity = kStandardGravity;  ///< m/s^2
  std::size_t history_capacity = 64;  ///< samples kept for the detector (>= its window)
};

/// The hand pose after one IMU sample, in the world frame (q_offset applied).
struct HandPose {
  double t = 0.0;  ///< s, the sample's session time
  Eigen::Vector3d world_p_hand = Eigen::Vector3d::Zero();  ///< p_hat(t), m
  Eigen::Vector3d world_v_hand = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d delta_p = Eigen::Vector3d::Zero();       ///< p_hat(t) - p_hat(t-1), m
  Quatd world_q_hand;                                      ///< W_q_H(t)
  double alpha = 0.0;  ///< Soft-ZUPT's damping state (0 for the EKF)
  bool stationary = false;  ///< the detector's decision for this sample
  bool valid = false;  ///< false until a usable attitude exists (e.g. no quaternion given)
};

/// The pose pipeline of one hand IMU: attitude, stationarity, position, in that order per sample.
class HandPoseEstimator {
 public:
  /// ConfigError for a missing detector or estimator, or for linear
  /// acceleration (GravityMode::removed) with the attitude filter as the
  /// attitude source (gravity removed leaves the filter nothing to level on).
  HandPoseEstimator(const HandPoseOptions& options, std::unique_ptr<StationarityDetector> detector,
                    std::unique_ptr<PositionEstimator> estimator);

  /// Back to the start: the detector, estimator and filter are reset and the history emptied.
  void reset() noexcept;

  /// One hand IMU sample (body frame). `imuworld_q_hand` is the IMU's
  /// on-board orientation, needed when the attitude source is the IMU.
  const HandPose& update(const ImuSample& sample, const Quatd* imuworld_q_hand = nullptr) noexcept;

  /// The pose after the latest accepted sample.
  const HandPose& pose() const noexcept { return pose_; }
  const HandPoseOptions& options() const noexcept { return o_; }  ///< as constructed
  /// The stationarity detector the pipeline owns.
  StationarityDetector& detector() noexcept { return *detector_; }
  /// The position estimator the pipeline owns (its gaps() count skipped intervals).
  PositionEstimator& estimator() noexcept { return *estimator_; }
  /// Meaningful only when the attitude source is AttitudeSource::filter.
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
