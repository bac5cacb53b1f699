// The session simulator: determinism, and ground truth that agrees with
// what the simulated sensors report.
#include "midhmi/sim/session_simulator.hpp"

#include <gtest/gtest.h>

#include <complex>

#include "midhmi/geometry/frames.hpp"
#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/sim/gestures.hpp"

namespace midhmi::sim {
namespace {

SimulationOptions short_sessions(DeviceProfile device = midhmi_profile()) {
  SimulationOptions o;
  o.device = device;
  o.plan.grasp_s = 5.0;
  o.plan.rest_s = 1.5;
  return o;
}

const io::Recording& session_s1() {
  static const io::Recording r = simulate_session(short_sessions(), study_subject(7, 1), 1);
  return r;
}

TEST(Simulator, SameSeedSameSessionDifferentSeedDifferent) {
  const auto o = short_sessions();
  const auto again = simulate_session(o, study_subject(7, 1), 1);
  EXPECT_EQ(again.emg->data, session_s1().emg->data);
  EXPECT_EQ(again.hand_imu->acc, session_s1().hand_imu->acc);
  EXPECT_EQ(again.force->value, session_s1().force->value);
  EXPECT_EQ(again.labels->gesture, session_s1().labels->gesture);
  const auto other = simulate_session(o, study_subject(7, 1), 2);
  EXPECT_NE(other.emg->data.topRows(100), session_s1().emg->data.topRows(100));
  EXPECT_NE(other.truth->constants.at("armband_rotation_deg"), session_s1().truth->constants.at("armband_rotation_deg"));
}

TEST(Simulator, StreamsHaveTheProfilesShapesAndRates) {
  const auto& r = session_s1();
  EXPECT_EQ(r.subject, "S01");
  EXPECT_EQ(r.session, "session1");
  const double duration = 7 * (5.0 + 1.5) + 1.5;
  EXPECT_EQ(r.emg->channels(), 64);
  EXPECT_EQ(r.emg->layout, "4x16");
  EXPECT_EQ(r.emg->pitch_mm, 12.0);
  EXPECT_EQ(r.emg->size(), std::size_t(duration * 2000));
  EXPECT_EQ(r.hand_imu->size(), std::size_t(duration * 400));
  EXPECT_EQ(r.mocap->size(), std::size_t(duration * 100));
  EXPECT_EQ(r.force->size(), std::size_t(duration * 10));
  EXPECT_DOUBLE_EQ(r.emg->t[1] - r.emg->t[0], 1 / 2000.0);
  // Labels tile the session: rest, grasp, rest, ..., each grasp once.
  const auto& l = *r.labels;
  ASSERT_EQ(l.size(), 15u);
  EXPECT_EQ(l.t_start.front(), 0.0);
  EXPECT_DOUBLE_EQ(l.t_end.back(), duration);
  std::vector<int> seen;
  for (std::size_t i = 0; i < l.size(); ++i) {
    if (i) {
      EXPECT_EQ(l.t_start[i], l.t_end[i - 1]);
    }
    EXPECT_EQ(l.gesture[i] == 0, i % 2 == 0);
    if (l.gesture[i]) seen.push_back(l.gesture[i]);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(l.names, gesture_names());
}

TEST(Simulator, SensorsAgreeWithTheGroundTruth) {
  const auto& r = session_s1();
  const auto& truth = *r.truth;
  const auto& c = truth.constants.at("q_offset");
  const Quatd q_offset = Quatd::from_wxyz(c[0], c[1], c[2], c[3]);
  const auto& still = truth.series.at("hand_stationary");
  const auto& wrist = truth.series.at("wrist_quat");
  double worst_gravity = 0, worst_attitude = 0, worst_wrist = 0;
  WristOrientation<double> relative(WristForm::relative);
  for (std::size_t k = 0; k < r.hand_imu->size(); k += 7) {
    const Eigen::Index i = Eigen::Index(k);
    // At rest the accelerometer reads gravity (noise 0.02, bias ~0.03 per axis).
    if (still(i, 0) > 0) worst_gravity = std::max(worst_gravity, std::abs(r.hand_imu->acc.row(i).norm() - 9.80665));
    // q_offset maps the IMU's orientation onto the motion capture's (same clock every 4th sample).
    const auto& q = r.hand_imu->quat;
    const Quatd imu = Quatd::from_wxyz(q(i, 0), q(i, 1), q(i, 2), q(i, 3));
    if (k % 4 == 0 && k / 4 < r.mocap->size()) {
      const auto& m = r.mocap->quat;
      const Eigen::Index j = Eigen::Index(k / 4);
      const Quatd mocap = Quatd::from_wxyz(m(j, 0), m(j, 1), m(j, 2), m(j, 3));
      worst_attitude = std::max(worst_attitude, angular_distance(apply_offset(q_offset, imu), mocap));
    }
    // The relative wrist form of the two IMUs recovers the true wrist rotation.
    const auto& fq = r.forearm_imu->quat;
    const Quatd fore = Quatd::from_wxyz(fq(i, 0), fq(i, 1), fq(i, 2), fq(i, 3));
    const Quatd got = relative(fore, imu);
    worst_wrist = std::max(worst_wrist, angular_distance(got, Quatd::from_wxyz(wrist(i, 0), wrist(i, 1), wrist(i, 2), wrist(i, 3))));
  }
  EXPECT_LT(worst_gravity, 0.3);
  EXPECT_LT(worst_attitude * 180 / M_PI, 2.0);  // IMU 0.2 deg and mocap 0.2 deg noise per axis
  EXPECT_LT(worst_wrist * 180 / M_PI, 2.0);
  // Stationary truth: no motion capture motion over it.
  const auto& hp = truth.series.at("world_p_hand_imu");
  for (std::size_t k = 1; k < r.hand_imu->size(); ++k) {
    if (still(Eigen::Index(k), 0) > 0 && still(Eigen::Index(k - 1), 0) > 0) {
      ASSERT_LT((hp.row(Eigen::Index(k)) - hp.row(Eigen::Index(k - 1))).norm(), 0.005 / 400 * 1.01);
    }
  }
}

TEST(Simulator, ForceAndEmgFollowTheGrasps) {
  const auto& r = session_s1();
  // No force at rest; grasps reach a large part of their nominal force.
  double rest_force = 0, rms_rest = 0, rms_grasp = 0;
  long n_rest = 0, n_grasp = 0;
  for (std::size_t k = 0; k < r.force->size(); ++k) {
    if (r.labels->at(r.force->t[k]) == 0) rest_force = std::max(rest_force, r.force->value[k]);
  }
  EXPECT_LT(rest_force, 0.5);
  for (std::size_t k = 0; k < r.emg->size(); k += 3) {
    const double e = r.emg->data.row(Eigen::Index(k)).cast<double>().squaredNorm() / 64;
    if (r.labels->at(r.emg->t[k]) == 0) {
      rms_rest += e;
      ++n_rest;
    } else {
      rms_grasp += e;
      ++n_grasp;
    }
  }
  EXPECT_GT(std::sqrt(rms_grasp / n_grasp), 4 * std::sqrt(rms_rest / n_rest));
}

TEST(Simulator, WristRotationMovesTheMusclesUnderTheElectrodes) {
  const DeviceProfile dev = midhmi_profile();
  Rng rng(3);
  const Subject s = draw_subject(1, rng);
  const Donning d = draw_donning(dev, rng);
  const Eigen::MatrixXd neutral = electrode_gains(dev, s, d, 0.0), pronated = electrode_gains(dev, s, d, 45 * M_PI / 180);
  // Each muscle's footprint on the first ring turns by 0.35 of the rotation
  // (15.75 deg): its circular centroid moves by that much.
  auto centroid_deg = [](const Eigen::VectorXd& g) {
    std::complex<double> c = 0;
    for (int k = 0; k < 16; ++k) c += g[k] * std::polar(1.0, 2 * M_PI * k / 16);
    return std::arg(c) * 180 / M_PI;
  };
  for (int m = 0; m < 10; ++m) {
    const double moved = std::remainder(centroid_deg(pronated.col(m).head(16)) - centroid_deg(neutral.col(m).head(16)), 360.0);
    EXPECT_NEAR(moved, 15.75, 3.0) << "muscle " << m;
  }
  EXPECT_GT((neutral - pronated).norm(), 0.2 * neutral.norm());
}

TEST(Simulator, MyoProfileGivesEightRawChannelsAt200Hz) {
  const auto r = simulate_session(short_sessions(myo_profile()), study_subject(7, 2), 1);
  EXPECT_EQ(r.emg->channels(), 8);
  EXPECT_EQ(r.emg->rate_hz, 200.0);
  EXPECT_EQ(r.hand_imu->rate_hz, 50.0);
  EXPECT_LE(r.emg->data.maxCoeff(), 127.0f);
  EXPECT_GE(r.emg->data.minCoeff(), -128.0f);
  EXPECT_EQ(r.emg->data, r.emg->data.array().round().matrix());  // integer units
  EXPECT_GT(r.emg->data.cwiseAbs().maxCoeff(), 10.0f);
}

}  // namespace
}  // namespace midhmi::sim
