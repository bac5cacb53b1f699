#pragma once
// The one interface behind which the position estimators sit: the paper's
// Soft-ZUPT integrator (soft_zupt.hpp) and the ZUPT-aided error-state
// Kalman filter (zupt_ekf.hpp). HandPoseEstimator feeds either the same
// input, one IMU sample at a time.
//
// "nav" is the estimator's navigation frame: level, z up, with the yaw of
// the attitude source (the IMU's own world, or the attitude filter's).
#include <Eigen/Core>
#include <string_view>

#include "midhmi/geometry/quaternion.hpp"

namespace midhmi {

/// One hand IMU sample as the estimators read it, already rotated and checked by HandPoseEstimator.
struct InertialInput {
  double t = 0.0;   ///< s
  double dt = 0.0;  ///< s since the previous sample; 0 for the first
  Eigen::Vector3d specific_force_body = Eigen::Vector3d::Zero();  ///< m/s^2, gravity included
  Eigen::Vector3d gyro_body = Eigen::Vector3d::Zero();            ///< rad/s
  Eigen::Vector3d linear_acc_nav = Eigen::Vector3d::Zero();       ///< m/s^2, gravity removed, nav frame
  Quatd nav_q_body;         ///< the attitude source's estimate
  bool stationary = false;  ///< the detector's decision for this sample
};

/// The estimate after one sample, in the nav frame (level, z up).
struct InertialState {
  double t = 0.0;  ///< s, the latest sample's time
  Eigen::Vector3d nav_p_body = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d nav_v_body = Eigen::Vector3d::Zero();  ///< m/s
  Quatd nav_q_body;  ///< body to nav; the EKF's own estimate, the attitude source's otherwise
  double alpha = 0.0;        ///< Soft-ZUPT's damping state (0 for estimators without one)
  bool stationary = false;  ///< the detector's decision for the latest sample
};

/// A position estimator: integrates one InertialInput per sample into an InertialState.
class PositionEstimator {
 public:
  virtual ~PositionEstimator() = default;
  /// Back to the initial state (position and velocity zero, gap count zero).
  virtual void reset() noexcept = 0;
  /// One sample. A step with dt <= 0 leaves the state unchanged. Never allocates.
  virtual const InertialState& update(const InertialInput& in) noexcept = 0;
  /// The state after the latest update().
  virtual const InertialState& state() const noexcept = 0;
  /// Steps whose dt exceeded the estimator's gap limit (see its docs).
  virtual long gaps() const noexcept = 0;
  /// The name the CLI and the configuration files use ("soft-zupt", "naive", "ekf").
  virtual std::string_view name() const noexcept = 0;
};

}  // namespace midhmi
