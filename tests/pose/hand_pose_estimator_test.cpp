// The composed hand pose pipeline on simulated IMUs with known truth.
#include "midhmi/pose/hand_pose_estimator.hpp"

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/pose/pose_factory.hpp"
#include "midhmi/sim/imu_model.hpp"
#include "midhmi/sim/kinematics.hpp"

MIDHMI_DEFINE_ALLOCATION_COUNTER

namespace midhmi {
namespace {

using V = Eigen::Vector3d;

ImuSample to_sample(const sim::ImuReading& r, std::int8_t label = -1) {
  ImuSample s;
  s.t = r.t;
  s.acc = r.specific_force;
  s.gyro = r.gyro;
  s.stationary_label = label;
  return s;
}

HandPoseEstimator make(const std::string& detector, const std::string& estimator, HandPoseOptions o = {},
                       double rate = 400) {
  DetectorConfig d;
  d.kind = parse_detector_kind(detector);
  EstimatorConfig e;
  e.kind = parse_estimator_kind(estimator);
  return HandPoseEstimator(o, make_detector(d, rate), make_position_estimator(e));
}

TEST(HandPoseEstimator, AStaticImuStaysPut) {
  sim::ImuModelParams imu;
  imu.acc_noise_std = 0.02;
  imu.gyro_noise_std = 0.002;
  imu.acc_bias = V(0.03, -0.02, 0.04);
  sim::ImuModel model(imu, 7);
  auto soft = make("shoe", "soft-zupt");
  auto naive = make("shoe", "naive");
  sim::KinematicState still;
  still.world_q_body = Quatd::from_axis_angle(V(0, 1, 0), 0.3);
  int stationary = 0;
  const int n = 400 * 30;
  for (int k = 0; k < n; ++k) {
    still.t = k / 400.0;
    const auto s = to_sample(model.read(still));
    stationary += soft.update(s).stationary;
    naive.update(s);
  }
  EXPECT_GT(stationary, n * 99 / 100);
  EXPECT_LT(soft.pose().world_p_hand.norm(), 0.01);
  EXPECT_GT(naive.pose().world_p_hand.norm(), 1.0);  // residual bias integrated twice over 30 s
}

sim::ReachHoldTrajectory reaches() {
  return sim::ReachHoldTrajectory({
      {V::Zero(), V::Zero(), 0.0, 1.0},
      {V(0.3, 0.0, 0.1), V(0, 0, 0.5), 0.8, 0.6},
      {V(0.3, 0.25, 0.0), V(0.3, 0, 0.2), 0.8, 0.6},
      {V(0.0, 0.1, 0.2), V(0, -0.3, -0.4), 1.0, 0.6},
      {V::Zero(), V::Zero(), 0.8, 1.0},
  });
}

TEST(HandPoseEstimator, ReachesWithTrueLabelsEndNearTheTruth) {
  const auto traj = reaches();
  sim::ImuModelParams imu;
  imu.acc_noise_std = 0.01;
  imu.gyro_noise_std = 0.001;
  sim::ImuModel model(imu, 3);
  HandPoseOptions o;
  o.attitude = AttitudeSource::imu_quaternion;
  auto est = make("labels", "soft-zupt", o);
  V sum_delta = V::Zero();
  double worst_hold_error = 0;
  for (int k = 0; k / 400.0 < traj.duration(); ++k) {
    const double t = k / 400.0;
    const auto state = traj.at(t);
    const auto r = model.read(state);
    const auto& pose = est.update(to_sample(r, traj.is_holding(t) ? 1 : 0), &r.imuworld_q_body);
    ASSERT_TRUE(pose.valid);
    sum_delta += pose.delta_p;
    if (traj.is_holding(t) && t > 1.0)
      worst_hold_error = std::max(worst_hold_error, (pose.world_p_hand - state.world_p_body).norm());
  }
  // Soft-ZUPT damps the start of each move (alpha needs a few samples to fall),
  // so it undershoots; it stays within a few centimetres over these 0.3 m reaches.
  EXPECT_LT(worst_hold_error, 0.06);
  EXPECT_LT((sum_delta - est.pose().world_p_hand).norm(), 1e-12);  // increments add up to the pose
}

TEST(HandPoseEstimator, LinearAccelerationWithTheImuQuaternionMatchesSpecificForce) {
  const auto traj = reaches();
  sim::ImuModel model({}, 1);
  HandPoseOptions included, removed;
  included.attitude = removed.attitude = AttitudeSource::imu_quaternion;
  removed.gravity_mode = GravityMode::removed;
  auto a = make("labels", "soft-zupt", included);
  auto b = make("labels", "soft-zupt", removed);
  for (int k = 0; k < 1600; ++k) {
    const double t = k / 400.0;
    const auto r = model.read(traj.at(t));
    ImuSample s = to_sample(r, traj.is_holding(t));
    a.update(s, &r.imuworld_q_body);
    s.acc = r.specific_force - r.imuworld_q_body.inverse() * V(0, 0, kStandardGravity);  // gravity removed
    b.update(s, &r.imuworld_q_body);
    ASSERT_LT((a.pose().world_p_hand - b.pose().world_p_hand).norm(), 1e-9);
  }
}

TEST(HandPoseEstimator, OffsetRotatesPoseIntoTheWorld) {
  const auto traj = reaches();
  sim::ImuModel model({}, 1);
  HandPoseOptions plain, offset;
  plain.attitude = offset.attitude = AttitudeSource::imu_quaternion;
  offset.q_offset = Quatd::from_axis_angle(V::UnitZ(), 0.7);
  auto a = make("labels", "soft-zupt", plain);
  auto b = make("labels", "soft-zupt", offset);
  for (int k = 0; k < 1200; ++k) {
    const double t = k / 400.0;
    const auto r = model.read(traj.at(t));
    a.update(to_sample(r, traj.is_holding(t)), &r.imuworld_q_body);
    b.update(to_sample(r, traj.is_holding(t)), &r.imuworld_q_body);
  }
  EXPECT_LT((offset.q_offset * a.pose().world_p_hand - b.pose().world_p_hand).norm(), 1e-12);
  EXPECT_NEAR(angular_distance(offset.q_offset * a.pose().world_q_hand, b.pose().world_q_hand), 0.0, 1e-7);
}

TEST(HandPoseEstimator, RejectsFilterAttitudeWithoutGravityAndMissingQuaternions) {
  HandPoseOptions o;
  o.gravity_mode = GravityMode::removed;
  o.attitude = AttitudeSource::filter;
  EXPECT_THROW(make("shoe", "soft-zupt", o), ConfigError);
  o.attitude = AttitudeSource::imu_quaternion;
  auto est = make("shoe", "soft-zupt", o);
  EXPECT_FALSE(est.update(ImuSample{}).valid);  // no quaternion given
}

TEST(HandPoseEstimator, UpdateAllocatesNothing) {
  const auto traj = reaches();
  sim::ImuModelParams noisy;
  noisy.acc_noise_std = 0.01;
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "malloc is owned by the sanitizer in this build";
  sim::ImuModel model(noisy, 2);
  for (const std::string detector : {"shoe", "ared", "mav", "labels", "shoe+ekf"}) {
    const bool ekf = detector == "shoe+ekf";
    auto est = make(ekf ? "shoe" : detector, ekf ? "ekf" : "soft-zupt");
    std::vector<sim::ImuReading> readings;
    for (int k = 0; k < 2000; ++k) readings.push_back(model.read(traj.at(k / 400.0)));
    for (int k = 0; k < 100; ++k) est.update(to_sample(readings[k]));  // warm-up
    test::AllocationCounter counter;
    for (int k = 100; k < 2000; ++k) est.update(to_sample(readings[k]));
    EXPECT_EQ(counter.count(), 0) << detector;
  }
}

}  // namespace
}  // namespace midhmi
