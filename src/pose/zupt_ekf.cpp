#include "midhmi/pose/zupt_ekf.hpp"

#include <Eigen/LU>
#include <cmath>

#include "midhmi/geometry/so3.hpp"
#include "midhmi/pose/attitude_filter.hpp"

namespace midhmi {

ZuptEkf::ZuptEkf(const Params& p) : p_(p) { reset(); }

void ZuptEkf::reset() noexcept {
  s_ = InertialState{};
  b_a_.setZero();
  b_g_.setZero();
  P_.setZero();
  initialised_ = false;
  init_samples_ = 0;
  init_elapsed_ = 0.0;
  init_f_.setZero();
  init_w_.setZero();
  gaps_ = 0;
}

const InertialState& ZuptEkf::update(const InertialInput& in) noexcept {
  s_.t = in.t;
  s_.stationary = in.stationary;
  if (!initialised_) {
    accumulate_levelling(in);
    return s_;
  }
  if (!(in.dt > 0.0)) return s_;
  if (in.dt > p_.max_gap_s) {
    // No honest integration over a gap: stop, hold the position, and let
    // the covariance say that velocity is unknown until the next update.
    s_.nav_v_body.setZero();
    P_.block<3, 3>(kV, kV) += Eigen::Matrix3d::Identity();
    ++gaps_;
    return s_;
  }
  predict(in.dt, in.specific_force_body, in.gyro_body);
  const double rate = (in.gyro_body - b_g_).norm();
  if (in.stationary && rate <= p_.zupt_max_rate) {
    zero_velocity_update(rate);
    if (p_.zero_rate_update && (in.gyro_body - b_g_).norm() < p_.zaru_max_rate) zero_rate_update(in.gyro_body);
  }
  return s_;
}

void ZuptEkf::predict(double dt, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro) noexcept {
  const Eigen::Vector3d w = gyro - b_g_;
  const Eigen::Vector3d f = acc - b_a_;
  const Quatd q_mid = (s_.nav_q_body * so3::exp(Eigen::Vector3d(0.5 * dt * w))).renormalized();
  const Eigen::Matrix3d r_mid = q_mid.matrix();
  const Eigen::Vector3d f_nav = r_mid * f;
  const Eigen::Vector3d a = f_nav - level_specific_force_at_rest(p_.gravity);
  s_.nav_p_body += dt * s_.nav_v_body + 0.5 * dt * dt * a;
  s_.nav_v_body += dt * a;
  s_.nav_q_body = (s_.nav_q_body * so3::exp(Eigen::Vector3d(dt * w))).renormalized();

  // F = I + A dt, exploiting its sparsity: P = F P F^T + Q.
  const Eigen::Matrix3d f_skew_dt = so3::hat(f_nav) * dt;
  const Eigen::Matrix3d r_dt = r_mid * dt;
  Matrix15 F = Matrix15::Identity();
  F.block<3, 3>(kP, kV) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(kP, kTheta) = -0.5 * dt * f_skew_dt;
  F.block<3, 3>(kV, kTheta) = -f_skew_dt;
  if (p_.estimate_biases) {
    F.block<3, 3>(kP, kBa) = -0.5 * dt * r_dt;
    F.block<3, 3>(kV, kBa) = -r_dt;
    F.block<3, 3>(kTheta, kBg) = -r_dt;
  }
  P_ = F * P_ * F.transpose();
  const double qa = p_.acc_noise_density * p_.acc_noise_density * dt;
  const double qg = p_.gyro_noise_density * p_.gyro_noise_density * dt;
  for (int i = 0; i < 3; ++i) {
    P_(kV + i, kV + i) += qa;
    P_(kTheta + i, kTheta + i) += qg;
    if (p_.estimate_biases) {
      P_(kBa + i, kBa + i) += p_.acc_bias_random_walk * p_.acc_bias_random_walk * dt;
      P_(kBg + i, kBg + i) += p_.gyro_bias_random_walk * p_.gyro_bias_random_walk * dt;
    }
  }
}

void ZuptEkf::zero_velocity_update(double rate) noexcept {
  update_block(kV, -s_.nav_v_body, std::hypot(p_.zupt_velocity_std, p_.zupt_lever_arm * rate));
}

void ZuptEkf::zero_rate_update(const Eigen::Vector3d& gyro) noexcept {
  if (!p_.estimate_biases) return;
  update_block(kBg, gyro - b_g_, p_.zaru_rate_std);
}

void ZuptEkf::initialise(const Quatd& nav_q_body, const Eigen::Vector3d& acc_bias,
                         const Eigen::Vector3d& gyro_bias) noexcept {
  s_.nav_p_body.setZero();
  s_.nav_v_body.setZero();
  s_.nav_q_body = nav_q_body;
  b_a_ = acc_bias;
  b_g_ = gyro_bias;
  P_.setZero();
  const double t2 = p_.init_tilt_std * p_.init_tilt_std;
  P_.block<3, 3>(kV, kV).diagonal().setConstant(p_.init_velocity_std * p_.init_velocity_std);
  P_(kTheta, kTheta) = P_(kTheta + 1, kTheta + 1) = t2;
  P_(kTheta + 2, kTheta + 2) = p_.init_yaw_std * p_.init_yaw_std;
  if (p_.estimate_biases) {
    P_.block<3, 3>(kBa, kBa).diagonal().setConstant(p_.init_acc_bias_std * p_.init_acc_bias_std);
    P_.block<3, 3>(kBg, kBg).diagonal().setConstant(p_.init_gyro_bias_std * p_.init_gyro_bias_std);
  }
  initialised_ = true;
}

void ZuptEkf::accumulate_levelling(const InertialInput& in) noexcept {
  if (init_samples_ > 0 && in.dt > 0.0 && in.dt <= p_.max_gap_s) init_elapsed_ += in.dt;
  if (in.stationary || init_samples_ == 0) {
    ++init_samples_;
    init_f_ += (in.specific_force_body - init_f_) / double(init_samples_);
    init_w_ += (in.gyro_body - init_w_) / double(init_samples_);
    yaw_source_ = in.nav_q_body;
  }
  if (!in.stationary || init_elapsed_ >= p_.init_time_s) {
    const Quatd level = AttitudeFilter::level_from_gravity(init_f_, yaw_of(yaw_source_, init_f_));
    initialise(level, Eigen::Vector3d::Zero(), p_.seed_gyro_bias_at_rest ? init_w_ : Eigen::Vector3d::Zero());
    s_.nav_q_body = level;
  }
}

double ZuptEkf::yaw_of(const Quatd& source, const Eigen::Vector3d& f) noexcept {
  const Quatd d = source * AttitudeFilter::level_from_gravity(f, 0.0).inverse();
  return 2.0 * std::atan2(d.z(), d.w());
}

void ZuptEkf::update_block(int b, const Eigen::Vector3d& innovation, double std) noexcept {
  const Eigen::Matrix3d S = P_.block<3, 3>(b, b) + std * std * Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, kN, 3> K = P_.block<kN, 3>(0, b) * S.inverse();
  const Vector15 dx = K * innovation;
  // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T.
  Matrix15 ikh = Matrix15::Identity();
  ikh.block<kN, 3>(0, b) -= K;
  P_ = ikh * P_ * ikh.transpose() + (std * std) * K * K.transpose();
  inject(dx);
}

void ZuptEkf::inject(const Vector15& dx) noexcept {
  s_.nav_p_body += dx.segment<3>(kP);
  s_.nav_v_body += dx.segment<3>(kV);
  const Eigen::Vector3d dtheta = dx.segment<3>(kTheta);
  s_.nav_q_body = (so3::exp(dtheta) * s_.nav_q_body).renormalized();
  if (p_.estimate_biases) {
    b_a_ += dx.segment<3>(kBa);
    b_g_ += dx.segment<3>(kBg);
  }
  // Reset: the error is now about the corrected attitude.
  Matrix15 G = Matrix15::Identity();
  G.block<3, 3>(kTheta, kTheta) -= 0.5 * so3::hat(dtheta);
  P_ = G * P_ * G.transpose();
}

}  // namespace midhmi
