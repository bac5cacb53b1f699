// The classical stationarity detectors: window lengths, hand-computed
// statistics, and decisions on rest and motion.
#include <gtest/gtest.h>

#include "midhmi/pose/ared_detector.hpp"
#include "midhmi/pose/label_detector.hpp"
#include "midhmi/pose/mav_detector.hpp"
#include "midhmi/pose/pose_factory.hpp"
#include "midhmi/pose/shoe_detector.hpp"

namespace midhmi {
namespace {

using V = Eigen::Vector3d;

ImuSample sample(V acc, V gyro, std::int8_t label = -1) {
  ImuSample s;
  s.acc = acc;
  s.gyro = gyro;
  s.stationary_label = label;
  return s;
}

TEST(Detectors, WindowsAreGivenInSeconds) {
  EXPECT_EQ(window_length(0.025, 200), 5u);
  EXPECT_EQ(window_length(0.025, 400), 10u);
  EXPECT_EQ(window_length(0.0, 400), 1u);
  EXPECT_THROW(window_length(0.025, 0), ConfigError);
  EXPECT_THROW(window_length(-1, 400), ConfigError);
  EXPECT_EQ(ShoeDetector({}, 400).window_samples(), 10u);
  EXPECT_EQ(AredDetector({.window_s = 0.05}, 200).window_samples(), 10u);
}

TEST(Detectors, ShoeStatisticByHand) {
  ShoeDetector::Params p;
  p.window_s = 0.01;  // 2 samples at 200 Hz
  p.sigma_acc = 0.01;
  p.sigma_gyro = 0.002;
  p.gravity = 9.8;
  ShoeDetector d(p, 200);
  ImuHistory h(8);
  h.push_back(sample(V(0, 0, 9.9), V(0.001, 0, 0)));
  h.push_back(sample(V(0, 0, 9.7), V(0, 0, 0)));
  // mean a = (0, 0, 9.8), so g a_mean/|a_mean| = (0, 0, 9.8): acc terms 0.1^2 / 1e-4 = 100 each;
  // gyro term 1e-6 / 4e-6 = 0.25 for the first sample. T = (100 + 0.25 + 100) / 2.
  EXPECT_NEAR(d.statistic(h), 100.125, 1e-9);
  p.threshold = 100.2;
  EXPECT_TRUE(ShoeDetector(p, 200).is_stationary(h));
  p.threshold = 100.0;
  EXPECT_FALSE(ShoeDetector(p, 200).is_stationary(h));
}

TEST(Detectors, AredAndMavStatisticsByHand) {
  ImuHistory h(8);
  h.push_back(sample(V(0, 0, 10), V(0.3, 0, 0)));
  h.push_back(sample(V(0, 0, 9), V(0, 0.4, 0)));
  h.push_back(sample(V(0, 0, 11), V(0, 0, 0)));  // only the newest two are in a 2-sample window
  AredDetector ared({.window_s = 0.01, .max_rate_rms = 0.3}, 200);
  EXPECT_NEAR(ared.statistic(h), (0.16 + 0.0) / 2, 1e-15);
  EXPECT_TRUE(ared.is_stationary(h));  // rms 0.283 < 0.3
  MavDetector mav({.window_s = 0.01, .max_acc_std = 1.0}, 200);
  EXPECT_NEAR(mav.statistic(h), 1.0, 1e-12);  // values 9 and 11 about mean 10
  EXPECT_FALSE(mav.is_stationary(h));          // variance 1 is not below 1^2
}

TEST(Detectors, RestIsStationaryAndMotionIsNot) {
  DetectorConfig config;
  for (const std::string name : {"shoe", "ared", "mav"}) {
    config.kind = parse_detector_kind(name);
    auto d = make_detector(config, 400);
    ImuHistory rest(32), moving(32);
    for (int k = 0; k < 20; ++k) {
      rest.push_back(sample(V(0.001 * (k % 3), 0, 9.80665), V(0, 0.0005, 0)));
      moving.push_back(sample(V(3.0 * std::sin(0.5 * k), 1.0, 9.0), V(1.5, 0.2, -0.7)));
    }
    EXPECT_TRUE(d->is_stationary(rest)) << name;
    EXPECT_FALSE(d->is_stationary(moving)) << name;
    EXPECT_EQ(d->name(), name);
  }
  EXPECT_THROW(parse_detector_kind("kalman"), ConfigError);
  config.kind = DetectorKind::mlp;  // made elsewhere: without a maker it cannot be
  EXPECT_THROW(make_detector(config, 400), ConfigError);
}

TEST(Detectors, LabelsComeFromTheNewestSample) {
  LabelDetector d;
  ImuHistory h(4);
  h.push_back(sample(V::Zero(), V::Zero(), 1));
  EXPECT_TRUE(d.is_stationary(h));
  h.push_back(sample(V::Zero(), V::Zero(), 0));
  EXPECT_FALSE(d.is_stationary(h));
  h.push_back(sample(V::Zero(), V::Zero(), -1));
  EXPECT_FALSE(d.is_stationary(h));
}

TEST(ImuHistory, RingBufferKeepsTheNewestFirst) {
  ImuHistory h(3);
  for (int k = 0; k < 5; ++k) {
    ImuSample s;
    s.t = k;
    h.push_back(s);
  }
  EXPECT_EQ(h.size(), 3u);
  EXPECT_EQ(h.from_back(0).t, 4.0);
  EXPECT_EQ(h.from_back(1).t, 3.0);
  EXPECT_EQ(h.from_back(2).t, 2.0);
}

}  // namespace
}  // namespace midhmi
