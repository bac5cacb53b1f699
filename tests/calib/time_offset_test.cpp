// The clock offset from cross-correlated angular rates.
#include "midhmi/calib/time_offset.hpp"

#include <gtest/gtest.h>

#include <string>

#include "midhmi/calib/degenerate_data.hpp"
#include "synthetic_streams.hpp"

namespace midhmi::calib {
namespace {

test::Streams streams_with_offset(double offset_s, unsigned seed) {
  test::Truth truth;
  truth.q_offset = so3::exp(Eigen::Vector3d(0.2, 0.1, -0.7));
  truth.q_mount = so3::exp(Eigen::Vector3d(0.3, 0.0, 0.4));  // |omega| does not see it
  truth.time_offset_s = offset_s;
  test::StreamSpec spec;
  spec.duration_s = 15;
  spec.imu_rate_hz = 100;
  spec.mocap_rate_hz = 120;
  spec.imu_noise_deg = 0.3;
  spec.mocap_noise_deg = 0.2;
  spec.seed = seed;
  return test::make_streams(truth, spec);
}

TEST(TimeOffset, RecoversOffsetsOfEitherSignToAFractionOfASample) {
  // The grid step is the finer stream's, 1/120 s = 8.3 ms; the parabola
  // refines to well under it.
  for (const double offset : {0.037, -0.023, 0.0, 0.180}) {
    const auto s = streams_with_offset(offset, 3);
    const TimeOffsetEstimate e = estimate_time_offset(s.imu, s.mocap);
    EXPECT_NEAR(e.offset_s, offset, 0.0015) << "true offset " << offset;
    EXPECT_NEAR(e.grid_step_s, 1.0 / 120, 1e-9);
    EXPECT_GT(e.correlation, 0.95);
  }
}

TEST(TimeOffset, ToleratesAFewWildSamples) {
  // 3% of the motion-capture samples replaced by arbitrary rotations: each
  // makes two rate spikes, which the running median removes.
  test::Truth truth;
  truth.time_offset_s = 0.042;
  test::StreamSpec spec;
  spec.duration_s = 20;
  spec.mocap_rate_hz = 120;
  spec.imu_noise_deg = 0.5;
  spec.mocap_noise_deg = 0.3;
  spec.outlier_fraction = 0.03;
  spec.seed = 8;
  const auto s = test::make_streams(truth, spec);
  const TimeOffsetEstimate e = estimate_time_offset(s.imu, s.mocap);
  EXPECT_NEAR(e.offset_s, 0.042, 0.002);
  EXPECT_GT(e.correlation, 0.8);
}

TEST(TimeOffset, SignConventionOnAHandMadeExample) {
  // The motion capture stamps events 0.05 s later than the IMU does: the IMU
  // sample stamped t shows what the motion capture stamps t + 0.05, so the
  // offset to add to IMU times is +0.05.
  const auto s = streams_with_offset(0.0, 4);
  OrientationSeries mocap_late = s.mocap;
  for (double& t : mocap_late.t) t += 0.05;
  EXPECT_NEAR(estimate_time_offset(s.imu, mocap_late).offset_s, 0.05, 0.0015);
}

std::string degenerate_message(const OrientationSeries& imu, const OrientationSeries& mocap,
                               const TimeOffsetOptions& options = {}) {
  return test::degenerate_message([&] { estimate_time_offset(imu, mocap, options); });
}

TEST(TimeOffset, RefusesStillStreams) {
  OrientationSeries still;
  for (int k = 0; k < 500; ++k) {
    still.t.push_back(k * 0.01);
    still.q.push_back(Quatd::identity());
  }
  const std::string m = degenerate_message(still, still);
  EXPECT_NE(m.find("angular rate hardly changes"), std::string::npos) << m;
  EXPECT_NE(m.find("rotate the body back and forth"), std::string::npos) << m;
}

TEST(TimeOffset, RefusesAPeakAtTheEdgeOfTheSearchRange) {
  const auto s = streams_with_offset(0.3, 5);
  TimeOffsetOptions options;
  options.max_offset_s = 0.2;
  const std::string m = degenerate_message(s.imu, s.mocap, options);
  EXPECT_NE(m.find("peaks at the edge of the search range (+-0.2 s)"), std::string::npos) << m;
}

TEST(TimeOffset, RefusesUnrelatedStreams) {
  const auto a = streams_with_offset(0.0, 6);
  // A different motion: the same kind of swinging, 1.37 times faster and
  // from another starting point.
  OrientationSeries other = a.mocap;
  for (std::size_t j = 0; j < other.size(); ++j)
    other.q[j] = test::true_motion(1.37 * other.t[j] + 5, test::Motion::three_axes);
  const std::string m = degenerate_message(a.imu, other);
  EXPECT_NE(m.find("correlate at best"), std::string::npos) << m;
}

TEST(TimeOffset, RefusesTooShortAnOverlap) {
  const auto s = streams_with_offset(0.0, 7);
  OrientationSeries later = s.mocap;
  for (double& t : later.t) t += 14;  // leaves one second in common
  const std::string m = degenerate_message(s.imu, later);
  EXPECT_NE(m.find("overlap for less than 2 s"), std::string::npos) << m;
}

}  // namespace
}  // namespace midhmi::calib
