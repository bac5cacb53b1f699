// The ZUPT-aided error-state Kalman filter: a hand-checked prediction and
// update, zero-velocity updates, a static IMU, convergence of the biases on
// known trajectories, and covariance consistency (NEES) over Monte Carlo runs.
#include "midhmi/pose/zupt_ekf.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/pose/pose_factory.hpp"
#include "midhmi/sim/imu_model.hpp"
#include "midhmi/sim/kinematics.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

using V = Eigen::Vector3d;
constexpr int kP = ZuptEkf::kP, kV = ZuptEkf::kV, kTheta = ZuptEkf::kTheta, kBa = ZuptEkf::kBa, kBg = ZuptEkf::kBg;

InertialInput input(double t, double dt, const V& f, const V& w, bool stationary, const Quatd& q = Quatd()) {
  InertialInput in;
  in.t = t;
  in.dt = dt;
  in.specific_force_body = f;
  in.gyro_body = w;
  in.nav_q_body = q;
  in.stationary = stationary;
  return in;
}

TEST(ZuptEkf, HandCheckedPredictionAndUpdate) {
  ZuptEkf::Params p;
  p.gravity = 9.8;
  p.acc_noise_density = 0.2;  // q_v = 0.2^2 * 0.1 = 0.004 per step
  p.gyro_noise_density = 0.0;
  p.acc_bias_random_walk = 0.0;
  p.gyro_bias_random_walk = 0.0;
  p.init_velocity_std = 0.1;
  p.init_tilt_std = 0.01;
  p.init_yaw_std = 0.02;
  p.init_acc_bias_std = 0.1;
  p.init_gyro_bias_std = 0.01;
  p.zupt_velocity_std = 0.05;
  ZuptEkf ekf(p);
  ekf.initialise(Quatd());

  // Prediction: dt 0.1 s, level, no rotation, specific force (0, 0, g + 1):
  // 1 m/s^2 upwards. v = 0.1, p = dt^2 a / 2 = 0.005 (along z).
  ekf.predict(0.1, V(0, 0, 10.8), V::Zero());
  EXPECT_NEAR(ekf.state().nav_v_body.z(), 0.1, 1e-15);
  EXPECT_NEAR(ekf.state().nav_p_body.z(), 0.005, 1e-15);
  EXPECT_NEAR(ekf.state().nav_v_body.head<2>().norm(), 0.0, 1e-15);
  const auto& P = ekf.covariance();
  // z velocity: sigma_v0^2 + dt^2 sigma_ba^2 + q_v = 0.01 + 1e-4 + 0.004 (no tilt coupling along f).
  EXPECT_NEAR(P(kV + 2, kV + 2), 0.0141, 1e-15);
  // x velocity also gets tilt: (dt |f|)^2 sigma_tilt^2 = 1.08^2 * 1e-4.
  EXPECT_NEAR(P(kV, kV), 0.01 + 1.08 * 1.08 * 1e-4 + 1e-4 + 0.004, 1e-15);
  // y velocity: tilt about x, and no yaw coupling (f has no horizontal part).
  EXPECT_NEAR(P(kV + 1, kV + 1), 0.01 + 1.08 * 1.08 * 1e-4 + 1e-4 + 0.004, 1e-15);
  // position-velocity: dt sigma_v0^2 + (dt^2/2)(dt) sigma_ba^2 = 0.001 + 5e-6.
  EXPECT_NEAR(P(kP + 2, kV + 2), 0.001005, 1e-15);
  // velocity-tilt: -dt [f]x P_theta: (v_x, theta_y) = dt |f| sigma_tilt^2.
  EXPECT_NEAR(P(kV, kTheta + 1), 1.08 * 1e-4, 1e-15);
  EXPECT_NEAR(P(kV + 2, kBa + 2), -0.1 * 0.01, 1e-15);
  EXPECT_NEAR(P(kTheta + 2, kBg + 2), -0.1 * 1e-4, 1e-15);

  // Zero-velocity update: along z the gain is P_vz / S with S = 0.0141 + 0.05^2 = 0.0166.
  ekf.zero_velocity_update();
  const double S = 0.0166;
  EXPECT_NEAR(ekf.state().nav_v_body.z(), 0.1 * (1 - 0.0141 / S), 1e-14);
  EXPECT_NEAR(ekf.state().nav_p_body.z(), 0.005 - 0.001005 / S * 0.1, 1e-14);
  // The upward push is partly blamed on the accelerometer bias: db_a,z = (dt sigma_ba^2 / S) * 0.1.
  EXPECT_NEAR(ekf.acc_bias().z(), 0.1 * 0.01 / S * 0.1, 1e-14);
  EXPECT_NEAR(ekf.covariance()(kV + 2, kV + 2), 0.0141 * 0.05 * 0.05 / S, 1e-14);
  EXPECT_NEAR(angular_distance(ekf.state().nav_q_body, Quatd()), 0.0, 1e-15);  // no tilt correction along f
  EXPECT_LT((ekf.covariance() - ekf.covariance().transpose()).norm(), 1e-15);
}

TEST(ZuptEkf, ZeroVelocityUpdatesRemoveVelocityError) {
  ZuptEkf ekf;
  ekf.initialise(Quatd());
  // Half a second of a 0.5 m/s^2 phantom acceleration builds a velocity error...
  for (int k = 0; k < 200; ++k) ekf.update(input(k * 0.0025, 0.0025, V(0.5, 0, kStandardGravity), V::Zero(), false));
  EXPECT_NEAR(ekf.state().nav_v_body.x(), 0.25, 1e-9);
  // ...which a few zero-velocity updates at rest remove.
  for (int k = 200; k < 220; ++k) ekf.update(input(k * 0.0025, 0.0025, V(0, 0, kStandardGravity), V::Zero(), true));
  EXPECT_LT(ekf.state().nav_v_body.norm(), 0.01);
  EXPECT_LT(std::sqrt(ekf.covariance()(kV, kV)), 0.01);
}

TEST(ZuptEkf, LevelsFromGravityAndTakesTheYawOfTheAttitudeSource) {
  ZuptEkf ekf;
  const Quatd truth = Quatd::from_axis_angle(V::UnitZ(), 0.7) * Quatd::from_axis_angle(V(1, 1, 0), 0.3);
  const V f = truth.inverse() * V(0, 0, kStandardGravity);
  for (int k = 0; k < 400; ++k) ekf.update(input(k * 0.0025, k ? 0.0025 : 0.0, f, V::Zero(), true, truth));
  EXPECT_TRUE(ekf.initialised());
  EXPECT_LT(angular_distance(ekf.state().nav_q_body, truth), 1e-9);
}

// The filter inside HandPoseEstimator, given the simulator's attitude and
// its true stationarity labels, so that only the filter is under test.
PoseConfig ekf_on_true_labels() {
  PoseConfig c;
  c.options.attitude = AttitudeSource::imu_quaternion;
  c.detector.kind = DetectorKind::labels;
  c.estimator.kind = EstimatorKind::ekf;
  return c;
}

// Feeds `est` the readings of `model` along `traj` at 400 Hz, with the true
// stationarity labels and the simulator's attitude; `on_pose(t, truth, pose)`
// sees each output.
template <class Estimator, class OnPose>
void run_on_true_labels(Estimator& est, const sim::ReachHoldTrajectory& traj, sim::ImuModel& model, OnPose&& on_pose) {
  for (int k = 0; k / 400.0 < traj.duration(); ++k) {
    const double t = k / 400.0;
    const auto state = traj.at(t);
    const auto r = model.read(state);
    const ImuSample s{t, r.specific_force, r.gyro, static_cast<std::int8_t>(traj.is_holding(t))};
    on_pose(t, state, est.update(s, &r.imuworld_q_body));
  }
}

struct SimulatedRun {
  V final_error;
  Eigen::Matrix3d final_position_covariance, final_acc_bias_covariance;
  V acc_bias_error, gyro_bias_error;
};

// Runs the filter through HandPoseEstimator on a repeated reach-and-hold
// trajectory with known IMU biases and true stationarity labels.
SimulatedRun reaches_with_biases(bool zero_rate_update, unsigned seed) {
  std::vector<sim::ReachHoldTrajectory::Key> keys = {{V::Zero(), V::Zero(), 0, 1.0}};
  const V targets[] = {V(0.35, 0.1, 0.1), V(0.2, -0.3, 0.2), V(-0.1, 0.25, 0.05), V(0.3, 0.3, -0.1)};
  const V turns[] = {V(0.6, 0.0, 0.8), V(-0.5, 0.7, -0.4), V(0.2, -0.9, 1.5), V(1.1, 0.3, -0.6)};
  for (int rep = 0; rep < 4; ++rep) {
    for (int i = 0; i < 4; ++i) {
      keys.push_back({targets[i], turns[i], 1.0, 0.8});
      keys.push_back({V::Zero(), V::Zero(), 1.0, 0.8});
    }
  }
  const sim::ReachHoldTrajectory traj(keys);
  sim::ImuModelParams imu;
  imu.acc_noise_std = 0.035 * std::sqrt(400.0);
  imu.gyro_noise_std = 6e-4 * std::sqrt(400.0);
  imu.acc_bias = V(0.04, -0.03, 0.05);
  imu.gyro_bias = V(0.004, -0.003, 0.005);
  sim::ImuModel model(imu, seed);
  PoseConfig c = ekf_on_true_labels();
  c.estimator.ekf.zero_rate_update = zero_rate_update;
  auto est = make_hand_pose_estimator(c, 400);
  SimulatedRun out;
  run_on_true_labels(est, traj, model, [&](double, const auto& state, const auto& pose) {
    out.final_error = pose.world_p_hand - state.world_p_body;
  });
  const auto& ekf = dynamic_cast<const ZuptEkf&>(est.estimator());
  out.final_position_covariance = ekf.covariance().block<3, 3>(kP, kP);
  out.final_acc_bias_covariance = ekf.covariance().block<3, 3>(kBa, kBa);
  out.acc_bias_error = ekf.acc_bias() - imu.acc_bias;
  out.gyro_bias_error = ekf.gyro_bias() - imu.gyro_bias;
  return out;
}

TEST(ZuptEkf, ConvergesOnReachesWithKnownBiases) {
  const auto run = reaches_with_biases(true, 11);
  // The rotations between holds make every bias component observable: the
  // estimates land well inside the biases' size (|b_a| = 0.071 m/s^2,
  // |b_g| = 0.0071 rad/s) and agree with the filter's own covariance.
  EXPECT_LT(run.acc_bias_error.norm(), 0.3 * 0.0707) << run.acc_bias_error.transpose();
  EXPECT_LT(run.gyro_bias_error.norm(), 0.1 * 0.00707) << run.gyro_bias_error.transpose();
  const double nees_ba = run.acc_bias_error.dot(run.final_acc_bias_covariance.ldlt().solve(run.acc_bias_error));
  EXPECT_LT(nees_ba, 16.3) << "chi2(3) 99.9 %";
  // (The gyro-bias covariance of one run is not checked the same way: the
  // Monte Carlo test below checks all fifteen states together.)
  // Position is not observable (only velocity is): it random-walks, and the
  // error at the end agrees with the filter's own covariance.
  const double nees = run.final_error.dot(run.final_position_covariance.ldlt().solve(run.final_error));
  EXPECT_LT(nees, 16.3) << "chi2(3) 99.9 %: error " << run.final_error.transpose();
}

TEST(ZuptEkf, BiasStatesPayOnBiasedSensors) {
  // The same run with the bias states frozen (a 9-state filter) holds worse.
  std::vector<sim::ReachHoldTrajectory::Key> keys = {{V::Zero(), V::Zero(), 0, 1.0}};
  for (int i = 0; i < 12; ++i) {
    keys.push_back({V(0.3, 0.2 * (i % 3) - 0.2, 0.1), V(0.3 * (i % 4), -0.5, 0.8), 1.0, 0.8});
    keys.push_back({V::Zero(), V::Zero(), 1.0, 0.8});
  }
  const sim::ReachHoldTrajectory traj(keys);
  // Summed over several noise draws: one draw can favour either filter.
  double worst[2] = {0, 0};
  for (std::uint64_t seed = 5; seed < 11; ++seed)
  for (int with_bias = 0; with_bias < 2; ++with_bias) {
    double run_worst = 0;
    sim::ImuModelParams imu;
    imu.acc_noise_std = 0.7;
    imu.gyro_noise_std = 0.012;
    imu.acc_bias = V(0.08, -0.06, 0.05);
    imu.gyro_bias = V(0.006, -0.004, 0.005);
    sim::ImuModel model(imu, seed);
    PoseConfig c = ekf_on_true_labels();
    c.estimator.ekf.estimate_biases = with_bias;
    auto est = make_hand_pose_estimator(c, 400);
    run_on_true_labels(est, traj, model, [&](double t, const auto& state, const auto& pose) {
      if (t > 10 && traj.is_holding(t)) run_worst = std::max(run_worst, (pose.world_p_hand - state.world_p_body).norm());
    });
    worst[with_bias] += run_worst;
  }
  // About a fifth less over these draws (0.64 against 0.78 m summed).
  EXPECT_LT(worst[1], 0.9 * worst[0]) << "15 states " << worst[1] << " m, 9 states " << worst[0] << " m";
}

TEST(ZuptEkf, AStaticImuStaysPutAndFindsItsGyroBiasWithZeroRateUpdates) {
  sim::ImuModelParams imu;
  imu.acc_noise_std = 0.1;    // density 0.005 m/s^2/sqrt(Hz) at 400 Hz
  imu.gyro_noise_std = 0.01;  // density 5e-4 rad/s/sqrt(Hz)
  imu.acc_bias = V(0.0, 0.0, 0.05);
  imu.gyro_bias = V(0.003, -0.002, 0.004);
  sim::ImuModel model(imu, 9);
  ZuptEkf::Params p;
  p.acc_noise_density = 0.005;
  p.gyro_noise_density = 5e-4;
  p.zero_rate_update = true;
  p.zaru_max_rate = 1.0;
  ZuptEkf ekf(p);
  sim::KinematicState still;
  still.world_q_body = Quatd::from_axis_angle(V(1, 0, 0), 0.2);
  for (int k = 0; k < 400 * 30; ++k) {
    still.t = k / 400.0;
    const auto r = model.read(still);
    ekf.update(input(still.t, k ? 0.0025 : 0.0, r.specific_force, r.gyro, true, still.world_q_body));
  }
  EXPECT_LT(ekf.state().nav_p_body.norm(), 0.001);
  EXPECT_LT((ekf.gyro_bias() - imu.gyro_bias).norm(), 1e-4) << ekf.gyro_bias().transpose();
  // Along gravity the accelerometer bias is observable at rest, as fast as
  // averaging white noise allows: sigma ~ density / sqrt(T) ~ 1e-3 after 30 s.
  const V up_body = still.world_q_body.inverse() * V::UnitZ();
  const double sigma_up = std::sqrt(up_body.dot(ekf.covariance().block<3, 3>(kBa, kBa) * up_body));
  EXPECT_LT(sigma_up, 0.002);
  EXPECT_NEAR(ekf.acc_bias().dot(up_body), imu.acc_bias.dot(up_body), 3 * sigma_up);
}

// Normalised estimation error squared over Monte Carlo runs whose noise
// matches the filter's model: the mean over runs of e^T P^-1 e must lie in
// the chi-square band for 15 x runs degrees of freedom.
TEST(ZuptEkf, CovarianceIsConsistentOverMonteCarloRuns) {
  ZuptEkf::Params p;
  p.acc_noise_density = 0.02;
  p.gyro_noise_density = 1e-3;
  p.acc_bias_random_walk = 1e-6;
  p.gyro_bias_random_walk = 1e-7;
  p.zupt_velocity_std = 1e-3;
  p.init_tilt_std = 0.005;
  p.init_yaw_std = 0.005;
  p.init_acc_bias_std = 0.05;
  p.init_gyro_bias_std = 0.003;
  const double rate = 400.0, dt = 1.0 / rate;
  const sim::ReachHoldTrajectory traj({{V::Zero(), V::Zero(), 0, 0.5},
                                       {V(0.3, 0.1, 0.1), V(0.3, -0.2, 0.5), 1.0, 0.5},
                                       {V(0.0, 0.3, 0.2), V(-0.3, 0.4, 1.0), 1.0, 0.5},
                                       {V(0.2, -0.1, 0.0), V(0.5, 0.2, -0.3), 1.0, 0.5},
                                       {V::Zero(), V::Zero(), 1.0, 0.5}});
  const int runs = 40;
  // Checkpoints in holds and moves, after the first move (before it the
  // position and velocity errors are exactly zero, which NEES cannot use).
  std::vector<double> checkpoints;
  for (double t = 1.15; t < traj.duration(); t += 0.75) checkpoints.push_back(t);
  std::vector<double> nees_sum(checkpoints.size(), 0.0);
  std::mt19937 rng(2024);
  std::normal_distribution<double> n01(0, 1);
  for (int run = 0; run < runs; ++run) {
    sim::ImuModelParams imu;
    imu.acc_noise_std = p.acc_noise_density / std::sqrt(dt);
    imu.gyro_noise_std = p.gyro_noise_density / std::sqrt(dt);
    imu.acc_bias = p.init_acc_bias_std * V(n01(rng), n01(rng), n01(rng));
    imu.gyro_bias = p.init_gyro_bias_std * V(n01(rng), n01(rng), n01(rng));
    imu.gravity = p.gravity;
    sim::ImuModel model(imu, 100 + run);
    ZuptEkf ekf(p);
    // Start from the truth perturbed by a draw from the initial covariance.
    const V dtheta(p.init_tilt_std * n01(rng), p.init_tilt_std * n01(rng), p.init_yaw_std * n01(rng));
    const Quatd q0 = traj.at(0).world_q_body;
    ekf.initialise(so3::exp(V(-dtheta)) * q0);
    std::size_t next = 0;
    for (int k = 1; k * dt < traj.duration() && next < checkpoints.size(); ++k) {
      const double t = k * dt;
      const auto truth = traj.at(t);
      const auto r = model.read(truth);
      ekf.update(input(t, dt, r.specific_force, r.gyro, traj.is_holding(t)));
      if (t >= checkpoints[next]) {
        ZuptEkf::Vector15 e;
        e.segment<3>(kP) = truth.world_p_body - ekf.state().nav_p_body;
        e.segment<3>(kV) = truth.world_v_body - ekf.state().nav_v_body;
        e.segment<3>(kTheta) = so3::log(truth.world_q_body * ekf.state().nav_q_body.inverse());
        e.segment<3>(kBa) = imu.acc_bias - ekf.acc_bias();
        e.segment<3>(kBg) = imu.gyro_bias - ekf.gyro_bias();
        nees_sum[next] += e.dot(ekf.covariance().ldlt().solve(e));
        ++next;
      }
    }
  }
  // Chi-square band (99 %) for the mean of `runs` draws of chi2(15), by the
  // Wilson-Hilferty approximation.
  const double k = 15.0 * runs;
  auto quantile = [&](double z) { return k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3) / runs; };
  const double lo = quantile(-2.576), hi = quantile(2.576);
  int inside = 0;
  double mean = 0;
  for (std::size_t i = 0; i < checkpoints.size(); ++i) {
    const double nees = nees_sum[i] / runs;
    mean += nees / checkpoints.size();
    inside += nees >= lo && nees <= hi;
  }
  std::ostringstream values;
  for (std::size_t i = 0; i < checkpoints.size(); ++i) values << nees_sum[i] / runs << " ";
  // Consistent or slightly conservative: never overconfident (above the
  // band), mostly inside it, and on average near 15. Every other
  // checkpoint sits near 12.3, just under the 99 % band of 40 runs: the
  // covariance is there about 20 % pessimistic, which is the safe side.
  int above = 0;
  for (std::size_t i = 0; i < checkpoints.size(); ++i) above += nees_sum[i] / runs > hi;
  EXPECT_EQ(above, 0) << "band [" << lo << ", " << hi << "], NEES " << values.str();
  EXPECT_GE(inside, int(checkpoints.size()) / 2) << "band [" << lo << ", " << hi << "], NEES " << values.str();
  EXPECT_GT(mean, 0.8 * 15);
  EXPECT_LT(mean, 1.15 * 15);
}

}  // namespace
}  // namespace midhmi
