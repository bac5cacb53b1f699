#pragma once
// Synthetic IMU and motion-capture streams with known q_offset, q_mount
// and clock offset, for the calib tests.
#include <cmath>
#include <random>
#include <string>

#include "midhmi/calib/degenerate_data.hpp"
#include "midhmi/calib/orientation_series.hpp"
#include "midhmi/geometry/so3.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

namespace midhmi::calib::test {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kTwoPi = 6.283185307179586;

/// The message of the DegenerateData that `fit` throws, for the tests of
/// what a fit refuses and why.
template <class Fit>
std::string degenerate_message(Fit&& fit) {
  return midhmi::test::thrown_message<DegenerateData>(fit, "(no DegenerateData thrown)");
}

struct Truth {
  Quatd q_offset = Quatd::identity();  // world_q_imuworld
  Quatd q_mount = Quatd::identity();   // imubody_q_mocapbody
  double time_offset_s = 0.0;          // t_mocap = t_imu + time_offset_s
};

enum class Motion { three_axes, one_axis, mostly_z };
enum class Outliers {
  random_rotation,  // a motion-capture sample replaced by an arbitrary rotation (a marker swap)
  heading_jump,     // the IMU heading off by 20-40 deg about world z, one way (a magnetic disturbance)
};

struct StreamSpec {
  double duration_s = 10.0;
  double imu_rate_hz = 100.0;
  double mocap_rate_hz = 100.0;
  double mocap_start_s = 0.0;
  double imu_noise_deg = 0.0;    // per axis, 1 sigma, body frame
  double mocap_noise_deg = 0.0;  // per axis, 1 sigma, body frame
  double outlier_fraction = 0.0;
  Outliers outliers = Outliers::random_rotation;
  Motion motion = Motion::three_axes;
  unsigned seed = 1;
};

/// world_q_mocapbody at motion-capture time t: smooth, non-periodic
/// swinging (incommensurate frequencies, about 60 deg amplitude) about three
/// body axes, about the body z axis only, or about z with a little about x.
inline Quatd true_motion(double t, Motion motion) {
  const Quatd base = Quatd::from_wxyz(0.9, 0.1, -0.3, 0.2);
  if (motion == Motion::mostly_z) {
    return base * so3::exp(Eigen::Vector3d(0.25 * std::sin(kTwoPi * 0.29 * t), 0,
                                           1.2 * std::sin(kTwoPi * 0.4 * t) + 0.5 * std::sin(kTwoPi * 0.67 * t)));
  }
  if (motion == Motion::one_axis) {
    return base * so3::exp(Eigen::Vector3d(0, 0, 1.2 * std::sin(kTwoPi * 0.4 * t) + 0.5 * std::sin(kTwoPi * 0.67 * t)));
  }
  const Eigen::Vector3d phi(1.0 * std::sin(kTwoPi * 0.31 * t + 0.3), 0.8 * std::sin(kTwoPi * 0.53 * t + 1.1),
                            1.1 * std::sin(kTwoPi * 0.87 * t + 2.0) + 0.3 * std::sin(kTwoPi * 1.7 * t));
  return base * so3::exp(phi);
}

struct Streams {
  OrientationSeries imu;    // imuworld_q_imubody on the IMU clock
  OrientationSeries mocap;  // world_q_mocapbody on the motion-capture clock
};

inline Streams make_streams(const Truth& truth, const StreamSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto noise = [&](double sigma_deg) {
    return so3::exp(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * (sigma_deg * kDeg));
  };
  Streams s;
  const auto n_mocap = static_cast<std::size_t>(spec.duration_s * spec.mocap_rate_hz);
  for (std::size_t j = 0; j < n_mocap; ++j) {
    const double t = spec.mocap_start_s + static_cast<double>(j) / spec.mocap_rate_hz;
    Quatd m = true_motion(t, spec.motion) * noise(spec.mocap_noise_deg);
    if (spec.outliers == Outliers::random_rotation && uniform(rng) < spec.outlier_fraction)
      m = midhmi::test::random_rotation(rng);
    s.mocap.t.push_back(t);
    s.mocap.q.push_back(m);
  }
  const auto n_imu = static_cast<std::size_t>(spec.duration_s * spec.imu_rate_hz);
  const Quatd imuworld_q_world = truth.q_offset.inverse(), mocapbody_q_imubody = truth.q_mount.inverse();
  for (std::size_t k = 0; k < n_imu; ++k) {
    const double t_imu = spec.mocap_start_s + static_cast<double>(k) / spec.imu_rate_hz;
    // The IMU sample stamped t_imu shows the body at motion-capture time t_imu + offset.
    Quatd q = imuworld_q_world * true_motion(t_imu + truth.time_offset_s, spec.motion) * mocapbody_q_imubody *
              noise(spec.imu_noise_deg);
    if (spec.outliers == Outliers::heading_jump && uniform(rng) < spec.outlier_fraction)
      q = imuworld_q_world * so3::exp(Eigen::Vector3d(0, 0, (20 + 20 * uniform(rng)) * kDeg)) * truth.q_offset * q;
    s.imu.t.push_back(t_imu);
    s.imu.q.push_back(q);
  }
  return s;
}

/// The rotation vector phi with estimate = exp(phi) * truth: the error
/// about the axes of the frame the rotation maps into.
inline Eigen::Vector3d left_error(const Quatd& estimate, const Quatd& truth) {
  return so3::log(estimate * truth.inverse());
}

inline double error_deg(const Quatd& estimate, const Quatd& truth) { return left_error(estimate, truth).norm() / kDeg; }

}  // namespace midhmi::calib::test
