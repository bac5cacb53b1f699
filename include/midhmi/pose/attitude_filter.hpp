#pragma once
// Attitude from a gyroscope and an accelerometer alone, for IMUs without
// on-board fusion: a Mahony complementary filter on SO(3) with gyro-bias
// estimation (Mahony, Hamel, Pflimlin, IEEE TAC 2008). World frame: z up,
// yaw starts at 0 (it is unobservable without a magnetometer).
//
//   e      = f_hat x (R(q)^T e_z)        tilt error: measured vs predicted "up" in the body
//   b     += -ki e dt                    gyro-bias estimate
//   w      = gyro - b + kp e
//   q     <- q * exp(w dt)
//
// The accelerometer correction is skipped while |f| differs from g by more
// than `accel_gate` (the body is accelerating, so f is not "up").
// Start-up: for the first `level_time_s` the body is taken to be at rest:
// the attitude is levelled from the mean specific force and the gyro bias
// from the mean angular rate.
#include <Eigen/Core>

#include "midhmi/geometry/quaternion.hpp"
#include "midhmi/pose/gravity.hpp"

namespace midhmi {

/// Mahony complementary filter: world_q_body (z up, yaw 0 at start) from gyro and accelerometer.
class AttitudeFilter {
 public:
  /// Gains, gates and limits; units on each field.
  struct Params {
    double kp = 0.5;              ///< rad/s: proportional gain on the tilt error
    double ki = 0.05;             ///< rad/s^2: integral gain (bias estimation)
    double accel_gate = 1.0;      ///< m/s^2: correct only while ||f| - g| is below this
    double level_time_s = 0.1;    ///< s: initial rest period used to level and to seed the bias
    bool seed_bias_at_rest = true;  ///< take the mean rate of the rest period as the initial bias
    double max_bias = 0.2;        ///< rad/s: clamp of each bias component
    double max_dt = 0.1;          ///< s: longer gaps are not integrated
    double gravity = kStandardGravity;  ///< m/s^2, the magnitude the gate compares |f| with
  };

  AttitudeFilter() : AttitudeFilter(Params{}) {}
  /// Parameters as given (not checked: the gains are the user's tuning).
  explicit AttitudeFilter(const Params& p) : p_(p) {}

  /// Back to the start-up state: not levelled, zero bias, identity attitude.
  void reset() noexcept;

  /// One sample: `dt` seconds since the previous one (ignored for the first),
  /// body angular rate (rad/s) and specific force (m/s^2, gravity included).
  const Quatd& update(double dt, const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force) noexcept;

  /// The current attitude, body to world.
  const Quatd& world_q_body() const noexcept { return q_; }
  /// The current gyro-bias estimate, rad/s, body frame.
  const Eigen::Vector3d& gyro_bias() const noexcept { return bias_; }
  /// true once the start-up rest period (`level_time_s`) is over.
  bool levelled() const noexcept { return levelled_; }
  const Params& params() const noexcept { return p_; }  ///< as constructed

  /// The attitude with yaw `yaw` (radians, about world z) whose "up" matches
  /// a measured specific force at rest: R(q) f / |f| = e_z.
  static Quatd level_from_gravity(const Eigen::Vector3d& specific_force, double yaw = 0.0) noexcept;

 private:
  Eigen::Vector3d clamp_bias(const Eigen::Vector3d& b) const noexcept;

  Params p_;
  Quatd q_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_f_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_w_ = Eigen::Vector3d::Zero();
  long samples_ = 0;
  double elapsed_ = 0.0;
  bool levelled_ = false;
};

}  // namespace midhmi
