#pragma once
// A strapdown IMU model: what a gyroscope and an accelerometer on a moving
// body report, with white noise and constant biases, and the on-board
// orientation an IMU with fusion would report in its own world frame.
#include <Eigen/Core>
#include <cstdint>

#include "midhmi/core/random.hpp"
#include "midhmi/geometry/quaternion.hpp"
#include "midhmi/sim/kinematics.hpp"

namespace midhmi::sim {

struct ImuReading {
  double t = 0.0;
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();  ///< m/s^2, body, gravity included
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();            ///< rad/s, body
  Quatd imuworld_q_body;                                     ///< on-board orientation
};

struct ImuModelParams {
  double acc_noise_std = 0.0;   ///< m/s^2 per sample
  double gyro_noise_std = 0.0;  ///< rad/s per sample
  Eigen::Vector3d acc_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  double quat_noise_std = 0.0;  ///< rad, on-board orientation error per sample
  Quatd imuworld_q_world;       ///< how the IMU's world differs from the true world (q_offset^-1)
  double gravity = 9.80665;
};

class ImuModel {
 public:
  ImuModel(const ImuModelParams& p, std::uint64_t seed) : p_(p), rng_(seed) {}

  ImuReading read(const KinematicState& k) {
    ImuReading r;
    r.t = k.t;
    const Eigen::Vector3d f_world = k.world_a_body + Eigen::Vector3d(0, 0, p_.gravity);
    r.specific_force = k.world_q_body.inverse() * f_world + p_.acc_bias + noise(p_.acc_noise_std);
    r.gyro = k.body_w + p_.gyro_bias + noise(p_.gyro_noise_std);
    r.imuworld_q_body = p_.imuworld_q_world * k.world_q_body * so3::exp(noise(p_.quat_noise_std));
    return r;
  }

 private:
  Eigen::Vector3d noise(double std) {
    if (std <= 0.0) return Eigen::Vector3d::Zero();
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = rng_.normal(0.0, std);  // in a fixed order, unlike constructor arguments
    return v;
  }

  ImuModelParams p_;
  Rng rng_;
};

}  // namespace midhmi::sim
