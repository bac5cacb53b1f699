#pragma once
// A ZUPT-aided error-state Kalman filter (the field's standard for inertial
// position with stationary phases: OpenShoe, Nilsson et al. 2012; PyShoe,
// Wagstaff et al. 2017), behind the same PositionEstimator interface as
// Soft-ZUPT. docs/pose.md gives the equations; in short:
//
// Nominal state: nav_p_body, nav_v_body, nav_q_body, accelerometer bias
// b_a, gyroscope bias b_g. Strapdown mechanisation in the z-up nav frame
// (gravity included in the accelerometer):
//   w = gyro - b_g,  f = acc - b_a
//   q+ = q * exp(w dt);  a = R(q * exp(w dt / 2)) f - (0, 0, g)
//   p+ = p + v dt + a dt^2 / 2;  v+ = v + a dt
// Error state (15): [dp, dv, dtheta, db_a, db_g], with the attitude error in
// the nav frame (q_true = exp(dtheta) * q). Its continuous-time dynamics
//   dp' = dv,  dv' = -[R f]x dtheta - R db_a - R n_a,  dtheta' = -R db_g - R n_g,
//   db_a' = n_ba,  db_g' = n_bg
// are discretised to first order (F = I + A dt, Q from the noise densities).
// Zero-velocity update while the detector says stationary: z = 0 - v,
// H = [0 I 0 0 0], R = sigma_v^2 I; optional zero-angular-rate update
// z = 0 - (gyro - b_g), H = [0 0 0 0 I] (gyro = bias at rest). Joseph-form
// covariance update; the attitude reset Jacobian I - [dtheta/2]x is applied.
//
// Start-up: the attitude is levelled from the mean specific force over the
// first stationary interval (at most init_time_s); the yaw, which no
// measurement here observes, is taken from the attitude source so that both
// share one nav frame, and stays free (its variance only grows).
//
// Real time: fixed-size Eigen types, no allocation in update().
#include <Eigen/Core>
#include <limits>

#include "midhmi/geometry/quaternion.hpp"
#include "midhmi/pose/gravity.hpp"
#include "midhmi/pose/position_estimator.hpp"

namespace midhmi {

/// ZUPT-aided error-state Kalman filter (15 states: position, velocity, attitude, both biases).
class ZuptEkf final : public PositionEstimator {
 public:
  // Offsets of the error state's 3-blocks, and its size.
  static constexpr int kP = 0;      ///< position error, m
  static constexpr int kV = 3;      ///< velocity error, m/s
  static constexpr int kTheta = 6;  ///< attitude error, rad, nav frame
  static constexpr int kBa = 9;     ///< accelerometer bias error, m/s^2
  static constexpr int kBg = 12;    ///< gyroscope bias error, rad/s
  static constexpr int kN = 15;     ///< error-state dimension
  using Matrix15 = Eigen::Matrix<double, kN, kN>;  ///< error-state covariance
  using Vector15 = Eigen::Matrix<double, kN, 1>;   ///< error-state vector

  /// Noise densities, pseudo-measurements, initial uncertainties and limits; units on each field.
  struct Params {
    // Noise densities (continuous time). A white sensor noise of per-sample
    // std s at sample interval dt has density s * sqrt(dt).
    double acc_noise_density = 0.035;       ///< m/s^2/sqrt(Hz): velocity random walk
    double gyro_noise_density = 6e-4;       ///< rad/s/sqrt(Hz): angle random walk
    double acc_bias_random_walk = 1e-4;     ///< m/s^3/sqrt(Hz)
    double gyro_bias_random_walk = 1e-5;    ///< rad/s^2/sqrt(Hz)
    bool estimate_biases = true;            ///< false: biases stay at their initial values (a 9-state filter)
    double zupt_velocity_std = 0.01;        ///< m/s: the zero-velocity pseudo-measurement
    /// m: a stance is rarely perfectly still (a foot rolls, a hand trembles
    /// about the wrist): the sensor then moves at about |w| times this lever
    /// arm, and the pseudo-measurement's std grows to hypot(zupt_velocity_std,
    /// lever * |w|). 0 turns the adaptation off.
    double zupt_lever_arm = 0.0;
    /// rad/s: no zero-velocity update while |gyro - b_g| exceeds this (a
    /// detector's "stationary" at the edge of a stance). Infinity turns it off.
    double zupt_max_rate = std::numeric_limits<double>::infinity();

    bool zero_rate_update = false;          ///< also a zero-angular-rate update while stationary
    double zaru_rate_std = 0.005;           ///< rad/s
    /// rad/s: the zero-rate update is applied only while |gyro - b_g| is below
    /// this (a "stationary" foot or hand may still roll).
    double zaru_max_rate = 0.05;
    double init_velocity_std = 1e-3;        ///< m/s
    double init_tilt_std = 0.1 * 3.14159265358979323846 / 180.0;  ///< rad, roll and pitch
    double init_yaw_std = 1e-4;             ///< rad: yaw is relative to the attitude source's
    double init_acc_bias_std = 0.02;        ///< m/s^2
    double init_gyro_bias_std = 0.002;      ///< rad/s
    /// Initial b_g = the mean rate over the levelling interval. Off: a
    /// detector's "stationary" start often includes the first motion (on the
    /// PyShoe trials it costs 3 cm of median error), and the filter
    /// estimates b_g anyway.
    bool seed_gyro_bias_at_rest = false;
    double init_time_s = 0.5;               ///< longest levelling interval, s
    double max_gap_s = 0.1;                 ///< longer steps are not integrated (see gaps())
    double gravity = kStandardGravity;      ///< m/s^2
  };

  ZuptEkf() : ZuptEkf(Params{}) {}
  /// Parameters as given; the filter levels itself from the first stationary interval.
  explicit ZuptEkf(const Params& p);

  void reset() noexcept override;

  const InertialState& update(const InertialInput& in) noexcept override;

  const InertialState& state() const noexcept override { return s_; }
  long gaps() const noexcept override { return gaps_; }
  std::string_view name() const noexcept override { return "ekf"; }

  /// One strapdown step and covariance propagation.
  void predict(double dt, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro) noexcept;

  /// The zero-velocity pseudo-measurement v = 0, at angular rate |w| rad/s.
  void zero_velocity_update(double rate = 0.0) noexcept;

  /// The zero-angular-rate pseudo-measurement gyro - b_g = 0.
  void zero_rate_update(const Eigen::Vector3d& gyro) noexcept;

  /// Of the error state [dp, dv, dtheta, db_a, db_g] (offsets kP .. kBg).
  const Matrix15& covariance() const noexcept { return P_; }
  const Eigen::Vector3d& acc_bias() const noexcept { return b_a_; }   ///< m/s^2, body frame
  const Eigen::Vector3d& gyro_bias() const noexcept { return b_g_; }  ///< rad/s, body frame
  /// false until the start-up levelling is done (or initialise() is called).
  bool initialised() const noexcept { return initialised_; }
  const Params& params() const noexcept { return p_; }  ///< as constructed

  /// Sets the nominal state and a diagonal covariance from the initial
  /// standard deviations (tests and users with a known start).
  void initialise(const Quatd& nav_q_body, const Eigen::Vector3d& acc_bias = Eigen::Vector3d::Zero(),
                  const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero()) noexcept;

 private:
  void accumulate_levelling(const InertialInput& in) noexcept;

  // The yaw of the attitude source: the twist about z of source * level^-1.
  static double yaw_of(const Quatd& source, const Eigen::Vector3d& f) noexcept;

  // Kalman update with a measurement of one 3-block of the error state:
  // z = H dx + noise, H selecting block `b`, R = std^2 I.
  void update_block(int b, const Eigen::Vector3d& innovation, double std) noexcept;

  void inject(const Vector15& dx) noexcept;

  Params p_;
  InertialState s_;
  Eigen::Vector3d b_a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero();
  Matrix15 P_ = Matrix15::Zero();
  bool initialised_ = false;
  long init_samples_ = 0;
  double init_elapsed_ = 0.0;
  Eigen::Vector3d init_f_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d init_w_ = Eigen::Vector3d::Zero();
  Quatd yaw_source_;
  long gaps_ = 0;
};

}  // namespace midhmi
