// The hand pose pipeline on a simulated teleoperation session: reaches and
// holds of a hand IMU at 400 Hz with noise and bias, decoded sample by
// sample with the IMU's quaternion, SHOE and Soft-ZUPT, against the truth.
#include <cstdio>
#include <vector>

#include "midhmi/geometry/frames.hpp"
#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/pose/pose_factory.hpp"
#include "midhmi/sim/imu_model.hpp"
#include "midhmi/sim/kinematics.hpp"

int main() {
  using namespace midhmi;
  using V = Eigen::Vector3d;
  // Reach to five targets and back, holding each for a second.
  std::vector<sim::ReachHoldTrajectory::Key> keys = {{V::Zero(), V::Zero(), 0, 1.0}};
  const V targets[] = {V(0.35, 0.0, 0.10), V(0.30, 0.25, 0.0), V(0.10, -0.20, 0.15), V(0.40, 0.10, -0.05), V(0.2, 0.3, 0.2)};
  for (const V& t : targets) {
    keys.push_back({t, V(0.2 * t.y(), -0.3 * t.x(), 1.5 * t.y()), 0.9, 1.0});
    keys.push_back({V::Zero(), V::Zero(), 0.9, 1.0});
  }
  const sim::ReachHoldTrajectory traj(keys);
  sim::ImuModelParams imu;
  imu.acc_noise_std = 0.02;
  imu.gyro_noise_std = 0.003;
  imu.acc_bias = V(0.02, -0.01, 0.015);
  imu.quat_noise_std = 0.002;
  imu.imuworld_q_world = Quatd::from_axis_angle(V::UnitZ(), -0.6);  // the IMU's world is turned
  sim::ImuModel model(imu, 2026);

  PoseConfig config;
  config.options.attitude = AttitudeSource::imu_quaternion;
  config.options.q_offset = imu.imuworld_q_world.inverse();  // as `midhmi calibrate` would find
  config.detector.kind = DetectorKind::shoe;
  auto estimator = make_hand_pose_estimator(config, 400.0);
  PoseConfig naive_config = config;
  naive_config.estimator.kind = EstimatorKind::naive;
  auto naive = make_hand_pose_estimator(naive_config, 400.0);

  double sum_sq = 0, sum_sq_naive = 0, max_angle = 0, end_error = 0;
  long n = 0, agree = 0;
  for (int k = 0; k / 400.0 < traj.duration(); ++k) {
    const double t = k / 400.0;
    const auto truth = traj.at(t);
    const auto r = model.read(truth);
    ImuSample s{t, r.specific_force, r.gyro};
    const HandPose& pose = estimator.update(s, &r.imuworld_q_body);
    const HandPose& pn = naive.update(s, &r.imuworld_q_body);
    sum_sq += (pose.world_p_hand - truth.world_p_body).squaredNorm();
    sum_sq_naive += (pn.world_p_hand - truth.world_p_body).squaredNorm();
    max_angle = std::max(max_angle, angular_distance(pose.world_q_hand, truth.world_q_body));
    agree += pose.stationary == traj.is_holding(t);
    end_error = (pose.world_p_hand - truth.world_p_body).norm();
    ++n;
  }
  std::printf("midhmi pose demo: %.0f s of reaches and holds, hand IMU at 400 Hz (simulated)\n", traj.duration());
  std::printf("  SHOE agrees with the true rest/move phases on %.1f %% of samples\n", 100.0 * agree / n);
  std::printf("  position RMSE, Soft-ZUPT:          %6.1f cm (end point %.1f cm)\n", 100 * std::sqrt(sum_sq / n),
              100 * end_error);
  std::printf("  position RMSE, naive integration:  %6.1f cm\n", 100 * std::sqrt(sum_sq_naive / n));
  std::printf("  worst orientation error:           %6.2f deg\n", max_angle * 180 / M_PI);
  return 0;
}
