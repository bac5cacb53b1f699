#include "midhmi/pose/attitude_filter.hpp"

#include <cmath>

#include "midhmi/geometry/so3.hpp"

namespace midhmi {

void AttitudeFilter::reset() noexcept {
  q_ = Quatd();
  bias_.setZero();
  mean_f_.setZero();
  mean_w_.setZero();
  samples_ = 0;
  elapsed_ = 0.0;
  levelled_ = false;
}

const Quatd& AttitudeFilter::update(double dt, const Eigen::Vector3d& gyro,
                                    const Eigen::Vector3d& specific_force) noexcept {
  if (!levelled_) {
    if (samples_ > 0 && dt > 0.0 && dt <= p_.max_dt) elapsed_ += dt;
    ++samples_;
    mean_f_ += (specific_force - mean_f_) / double(samples_);
    mean_w_ += (gyro - mean_w_) / double(samples_);
    q_ = level_from_gravity(mean_f_);
    if (elapsed_ >= p_.level_time_s) {
      levelled_ = true;
      if (p_.seed_bias_at_rest) bias_ = clamp_bias(mean_w_);
    }
    return q_;
  }
  if (!(dt > 0.0) || dt > p_.max_dt) return q_;
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  const double f_norm = specific_force.norm();
  if (std::abs(f_norm - p_.gravity) < p_.accel_gate && f_norm > 0.0) {
    const Eigen::Vector3d up_body = q_.inverse() * Eigen::Vector3d::UnitZ();
    e = (specific_force / f_norm).cross(up_body);
  }
  bias_ = clamp_bias(bias_ - p_.ki * e * dt);
  const Eigen::Vector3d w = gyro - bias_ + p_.kp * e;
  q_ = (q_ * so3::exp(Eigen::Vector3d(w * dt))).renormalized();
  return q_;
}

Quatd AttitudeFilter::level_from_gravity(const Eigen::Vector3d& specific_force, double yaw) noexcept {
  const double roll = std::atan2(specific_force.y(), specific_force.z());
  const double pitch = std::atan2(-specific_force.x(), std::hypot(specific_force.y(), specific_force.z()));
  // Z-Y-X (yaw, pitch, roll): q = qz(yaw) qy(pitch) qx(roll).
  return Quatd::from_axis_angle(Eigen::Vector3d::UnitZ(), yaw) *
         Quatd::from_axis_angle(Eigen::Vector3d::UnitY(), pitch) *
         Quatd::from_axis_angle(Eigen::Vector3d::UnitX(), roll);
}

Eigen::Vector3d AttitudeFilter::clamp_bias(const Eigen::Vector3d& b) const noexcept {
  return b.cwiseMax(-p_.max_bias).cwiseMin(p_.max_bias);
}

}  // namespace midhmi
