// The whole calibration on synthetic streams with known answers.
#include "midhmi/calib/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "synthetic_streams.hpp"

namespace midhmi::calib {
namespace {

using test::error_deg;
using test::kDeg;
using test::make_streams;
using test::StreamSpec;
using test::Truth;

// 30 deg about z, then 10 deg about x: an offset with every component non-zero.
Truth offset_only() {
  Truth t;
  t.q_offset = so3::exp(Eigen::Vector3d(0, 0, 30 * kDeg)) * so3::exp(Eigen::Vector3d(10 * kDeg, 0, 0));
  return t;
}

std::string degenerate_message(const OrientationSeries& imu, const OrientationSeries& mocap,
                               const CalibrationOptions& options) {
  return test::degenerate_message([&] { calibrate(imu, mocap, options); });
}

TEST(Calibration, RecoversOffsetExactlyFromNoiseFreeData) {
  const Truth truth = offset_only();
  const auto s = make_streams(truth, StreamSpec{});
  const CalibrationReport r = calibrate(s.imu, s.mocap);
  EXPECT_LT(error_deg(r.q_offset, truth.q_offset), 1e-6);
  EXPECT_LT(error_deg(r.q_offset_closed_form, truth.q_offset), 1e-6);
  EXPECT_LT(r.rms_deg, 1e-6);
  EXPECT_EQ(r.samples, 1000u);
  EXPECT_DOUBLE_EQ(r.inlier_fraction, 1.0);
  EXPECT_FALSE(r.q_mount);
  EXPECT_FALSE(r.time_offset_s);
}

TEST(Calibration, AgreesWithClosedFormOnCleanData) {
  // Small noise, no outliers: every residual stays inside the Huber scale,
  // the fit is plain least squares, and the chordal mean agrees with it to
  // second order in the noise.
  const Truth truth = offset_only();
  StreamSpec spec;
  spec.imu_noise_deg = 0.3;
  spec.mocap_noise_deg = 0.2;
  const auto s = make_streams(truth, spec);
  const CalibrationReport r = calibrate(s.imu, s.mocap);
  const double sigma = std::hypot(r.sigma_deg[0], r.sigma_deg[1], r.sigma_deg[2]);
  EXPECT_LT(error_deg(r.q_offset, r.q_offset_closed_form), 0.05 * sigma);
  EXPECT_LT(error_deg(r.q_offset, truth.q_offset), 3 * sigma);
  EXPECT_DOUBLE_EQ(r.inlier_fraction, 1.0);
  // The residual angle of two 3-axis noises: sqrt(3 (0.3^2 + 0.2^2)) deg rms.
  EXPECT_NEAR(r.rms_deg, std::sqrt(3 * (0.09 + 0.04)), 0.03);
  EXPECT_TRUE(r.converged);
}

TEST(Calibration, RobustFitRejectsGrossOutliersThatShiftTheClosedForm) {
  const Truth truth = offset_only();
  StreamSpec spec;
  spec.duration_s = 20;
  spec.imu_noise_deg = 0.5;
  spec.mocap_noise_deg = 0.3;
  spec.outlier_fraction = 0.10;  // arbitrary rotations: marker swaps
  spec.seed = 7;
  const auto s = make_streams(truth, spec);
  const CalibrationReport r = calibrate(s.imu, s.mocap);
  const double sigma = std::hypot(r.sigma_deg[0], r.sigma_deg[1], r.sigma_deg[2]);
  const double fit_error = error_deg(r.q_offset, truth.q_offset);
  const double closed_error = error_deg(r.q_offset_closed_form, truth.q_offset);
  RecordProperty("fit_error_deg", std::to_string(fit_error));
  RecordProperty("closed_form_error_deg", std::to_string(closed_error));
  EXPECT_LT(fit_error, 3 * sigma);      // within the noise level
  EXPECT_GT(closed_error, 10 * sigma);  // the closed form is measurably off
  EXPECT_GT(closed_error, 4 * fit_error);
  EXPECT_NEAR(r.inlier_fraction, 0.90, 0.02);
  EXPECT_GT(r.max_deg, 30.0);
}

TEST(Calibration, ConsistentOutliersBiasTheFitByAtMostTheHuberBound) {
  // Outliers that all pull one way (the IMU heading 20-40 deg off about
  // world z) shift the closed form by about 10% of 30 deg. Huber bounds each
  // one's pull at the scale a, so the fit moves by at most about
  // eps a / ((1 - eps) E[rho']) = 0.1 * 2 / (0.9 * 0.8) ~ 0.28 deg.
  const Truth truth = offset_only();
  StreamSpec spec;
  spec.duration_s = 20;
  spec.imu_noise_deg = 0.5;
  spec.mocap_noise_deg = 0.3;
  spec.outlier_fraction = 0.10;
  spec.outliers = test::Outliers::heading_jump;
  spec.seed = 11;
  const auto s = make_streams(truth, spec);
  const CalibrationReport r = calibrate(s.imu, s.mocap);
  const double closed_error = error_deg(r.q_offset_closed_form, truth.q_offset);
  const double fit_error = error_deg(r.q_offset, truth.q_offset);
  EXPECT_NEAR(closed_error, 3.0, 0.6);
  EXPECT_LT(fit_error, 0.3);
  // The bias is about world z, the axis the outliers share.
  const Eigen::Vector3d e = test::left_error(r.q_offset, truth.q_offset) / kDeg;
  EXPECT_GT(std::abs(e.z()), 2 * std::hypot(e.x(), e.y()));
}

TEST(Calibration, RecoversMountAndOffset) {
  Truth truth = offset_only();
  // A quarter turn about the IMU x axis: q_mount = (cos 45, sin 45, 0, 0).
  truth.q_mount = Quatd::from_axis_angle(Eigen::Vector3d::UnitX(), 90 * kDeg);
  StreamSpec spec;
  spec.imu_noise_deg = 0.5;
  spec.mocap_noise_deg = 0.3;
  spec.outlier_fraction = 0.05;
  spec.seed = 3;
  const auto s = make_streams(truth, spec);
  CalibrationOptions options;
  options.estimate_mount = true;
  const CalibrationReport r = calibrate(s.imu, s.mocap, options);
  ASSERT_TRUE(r.q_mount);
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(r.q_mount->w(), h, 2e-3);
  EXPECT_NEAR(r.q_mount->x(), h, 2e-3);
  EXPECT_NEAR(r.q_mount->y(), 0.0, 2e-3);
  EXPECT_NEAR(r.q_mount->z(), 0.0, 2e-3);
  EXPECT_LT(error_deg(r.q_offset, truth.q_offset), 0.15);
  ASSERT_TRUE(r.sigma_mount_deg);
  const Eigen::Vector3d mount_error = test::left_error(*r.q_mount, truth.q_mount) / kDeg;  // IMU body axes
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT((*r.sigma_mount_deg)[k], 0.0);
    EXPECT_LT((*r.sigma_mount_deg)[k], 0.1);
    EXPECT_LT(std::abs(mount_error[k]), 4 * (*r.sigma_mount_deg)[k]) << "axis " << k;
  }
  ASSERT_TRUE(r.axis_spread_deg);
  EXPECT_GT(*r.axis_spread_deg, 20.0);
  // The hand-eye closed form alone is already close (a few tenths of a degree).
  EXPECT_LT(error_deg(*r.q_mount_closed_form, truth.q_mount), 1.0);
}

TEST(Calibration, SigmasAreAboutWorldAxesForTheOffsetAndImuBodyAxesForTheMount) {
  // Motion mostly about the motion-capture body's z, a little about its x.
  // The mount's rotation about that axis is weakly determined; in IMU body
  // axes the axis is q_mount * z = -y for a quarter turn about x. Through the
  // coupling q_offset * imuworld_q_imubody * q_mount the offset is then weakly
  // determined about the world direction of that axis, d = world_q_mocapbody * z,
  // nearly constant here.
  Truth truth = offset_only();
  truth.q_mount = Quatd::from_axis_angle(Eigen::Vector3d::UnitX(), 90 * kDeg);
  StreamSpec spec;
  spec.motion = test::Motion::mostly_z;
  spec.duration_s = 20;
  spec.imu_noise_deg = 0.5;
  spec.mocap_noise_deg = 0.3;
  const auto s = make_streams(truth, spec);
  CalibrationOptions options;
  options.estimate_mount = true;
  const CalibrationReport r = calibrate(s.imu, s.mocap, options);
  ASSERT_TRUE(r.sigma_mount_deg);
  const auto& m = *r.sigma_mount_deg;
  EXPECT_GT(m[1], 3 * m[0]);
  EXPECT_GT(m[1], 3 * m[2]);
  const Eigen::Vector3d d = test::true_motion(0, test::Motion::mostly_z) * Eigen::Vector3d::UnitZ();
  // |d| = (0.53, 0.32, 0.79) by component: the sigmas rank the same way.
  EXPECT_NEAR(std::abs(d.x()), 0.53, 0.01);
  EXPECT_NEAR(std::abs(d.y()), 0.32, 0.01);
  EXPECT_NEAR(std::abs(d.z()), 0.79, 0.01);
  EXPECT_GT(r.sigma_deg[2], r.sigma_deg[0]);
  EXPECT_GT(r.sigma_deg[0], r.sigma_deg[1]);
  // And the errors stay within them.
  const Eigen::Vector3d e = test::left_error(r.q_offset, truth.q_offset) / kDeg;
  const Eigen::Vector3d em = test::left_error(*r.q_mount, truth.q_mount) / kDeg;
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(e[k]), 4 * r.sigma_deg[k]) << "axis " << k;
    EXPECT_LT(std::abs(em[k]), 4 * m[k]) << "axis " << k;
  }
}

TEST(Calibration, RecoversTimeOffsetBetweenStreamsOfDifferentRates) {
  Truth truth = offset_only();
  truth.time_offset_s = 0.042;  // the IMU clock is 42 ms behind
  StreamSpec spec;
  spec.duration_s = 20;
  spec.imu_rate_hz = 100;
  spec.mocap_rate_hz = 120;
  spec.imu_noise_deg = 0.3;
  spec.mocap_noise_deg = 0.2;
  spec.seed = 5;
  const auto s = make_streams(truth, spec);

  // Ignoring the offset pairs each IMU sample with the body 42 ms later: at
  // a few hundred deg/s that is several degrees of residual.
  const CalibrationReport unaligned = calibrate(s.imu, s.mocap);
  EXPECT_GT(unaligned.rms_deg, 2.0);

  CalibrationOptions options;
  options.estimate_time_offset = true;
  const CalibrationReport r = calibrate(s.imu, s.mocap, options);
  ASSERT_TRUE(r.time_offset_s);
  EXPECT_NEAR(*r.time_offset_s, 0.042, 0.002);
  EXPECT_GT(*r.time_offset_correlation, 0.9);
  EXPECT_LT(error_deg(r.q_offset, truth.q_offset), 0.1);
  EXPECT_LT(r.rms_deg, 0.8);
}

TEST(Calibration, RefusesTooFewSamples) {
  const Truth truth = offset_only();
  StreamSpec spec;
  spec.duration_s = 0.09;  // 9 samples at 100 Hz
  const auto s = make_streams(truth, spec);
  const std::string m = degenerate_message(s.imu, s.mocap, {});
  EXPECT_NE(m.find("only 9 IMU samples"), std::string::npos) << m;
  EXPECT_NE(m.find("at least 10 are needed"), std::string::npos) << m;
  EXPECT_NE(m.find("record both streams together for longer"), std::string::npos) << m;
}

TEST(Calibration, RefusesStreamsThatDoNotOverlap) {
  const Truth truth = offset_only();
  auto s = make_streams(truth, StreamSpec{});
  for (double& t : s.mocap.t) t += 100;
  const std::string m = degenerate_message(s.imu, s.mocap, {});
  EXPECT_NE(m.find("only 0 IMU samples"), std::string::npos) << m;
  EXPECT_NE(m.find("1000 outside the common time range"), std::string::npos) << m;
}

TEST(Calibration, RefusesMountFromRotationAboutOneAxis) {
  const Truth truth = offset_only();
  StreamSpec spec;
  spec.motion = test::Motion::one_axis;
  spec.imu_noise_deg = 0.5;
  spec.mocap_noise_deg = 0.3;
  const auto s = make_streams(truth, spec);
  CalibrationOptions options;
  options.estimate_mount = true;
  const std::string m = degenerate_message(s.imu, s.mocap, options);
  EXPECT_NE(m.find("rotates about one axis only"), std::string::npos) << m;
  EXPECT_NE(m.find("record rotations about at least two different axes"), std::string::npos) << m;
  // Without the mount, one axis is enough: every sample gives q_offset.
  const CalibrationReport r = calibrate(s.imu, s.mocap);
  EXPECT_LT(error_deg(r.q_offset, truth.q_offset), 0.1);
}

TEST(Calibration, DegenerateDataIsAnInputError) {
  const Truth truth = offset_only();
  StreamSpec spec;
  spec.duration_s = 0.05;
  const auto s = make_streams(truth, spec);
  EXPECT_THROW(calibrate(s.imu, s.mocap), InputError);
}

TEST(Calibration, SigmaMatchesMonteCarloError) {
  // Over independent noise draws the error about each world axis, divided
  // by its reported sigma, should be a unit normal: |z| < 4 always and
  // mean z^2 near 1 (chi-square with 60 degrees of freedom / 60: 1 +- 0.18;
  // the bounds are the 3-sigma band). With 5% outliers, so that the Huber
  // (sandwich) scaling of the covariance is exercised.
  const Truth truth = offset_only();
  double sum_z2 = 0, max_z = 0;
  int count = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    StreamSpec spec;
    spec.imu_noise_deg = 1.0;
    spec.mocap_noise_deg = 0.5;
    spec.outlier_fraction = 0.05;
    spec.seed = 100 + seed;
    const auto s = make_streams(truth, spec);
    const CalibrationReport r = calibrate(s.imu, s.mocap);
    const Eigen::Vector3d e = test::left_error(r.q_offset, truth.q_offset) / kDeg;
    for (int k = 0; k < 3; ++k) {
      const double z = e[k] / r.sigma_deg[k];
      sum_z2 += z * z;
      max_z = std::max(max_z, std::abs(z));
      ++count;
    }
  }
  RecordProperty("mean_z2", std::to_string(sum_z2 / count));
  EXPECT_LT(max_z, 4.0);
  EXPECT_GT(sum_z2 / count, 0.45);
  EXPECT_LT(sum_z2 / count, 1.55);
}

TEST(Calibration, SigmaShrinksAsOneOverSqrtN) {
  const Truth truth = offset_only();
  StreamSpec spec;
  spec.imu_noise_deg = 1.0;
  spec.mocap_noise_deg = 0.5;
  spec.duration_s = 5;
  const auto short_run = make_streams(truth, spec);
  spec.duration_s = 20;
  const auto long_run = make_streams(truth, spec);
  const CalibrationReport a = calibrate(short_run.imu, short_run.mocap);
  const CalibrationReport b = calibrate(long_run.imu, long_run.mocap);
  for (int k = 0; k < 3; ++k) {
    // Four times the samples: half the sigma.
    EXPECT_NEAR(b.sigma_deg[k] / a.sigma_deg[k], 0.5, 0.05) << "axis " << k;
    // One sample's residual noise is sqrt(1 + 0.25) deg per axis; the mean of
    // n such has sigma sqrt(1.25 / n).
    EXPECT_NEAR(b.sigma_deg[k], std::sqrt(1.25 / 2000.0), 0.2 * std::sqrt(1.25 / 2000.0)) << "axis " << k;
  }
}

TEST(Calibration, WarnsWhenTheModelDoesNotFit) {
  // A quarter-turn mount left unestimated: every residual is tens of degrees.
  Truth truth = offset_only();
  truth.q_mount = Quatd::from_axis_angle(Eigen::Vector3d::UnitX(), 90 * kDeg);
  const auto s = make_streams(truth, StreamSpec{});
  const CalibrationReport bad = calibrate(s.imu, s.mocap);
  EXPECT_LT(bad.inlier_fraction, 0.5);
  ASSERT_EQ(bad.warnings.size(), 1u);
  EXPECT_NE(bad.warnings[0].find("the model does not describe the data"), std::string::npos) << bad.warnings[0];
  EXPECT_NE(bad.warnings[0].find("estimate the mount"), std::string::npos) << bad.warnings[0];
  CalibrationOptions options;
  options.estimate_mount = true;
  const CalibrationReport good = calibrate(s.imu, s.mocap, options);
  EXPECT_TRUE(good.warnings.empty());
  EXPECT_DOUBLE_EQ(good.inlier_fraction, 1.0);
}

TEST(Calibration, RejectsInvalidOptions) {
  const auto s = make_streams(offset_only(), StreamSpec{});
  CalibrationOptions o;
  o.huber_deg = 0;
  EXPECT_THROW(calibrate(s.imu, s.mocap, o), ConfigError);
  o = {};
  o.min_samples = 2;
  EXPECT_THROW(calibrate(s.imu, s.mocap, o), ConfigError);
}

}  // namespace
}  // namespace midhmi::calib
