// Time-domain features against values worked out by hand on small windows,
// the thresholds of ZC and SSC at, just below and just above the values
// they compare with, and the layout and names of feature vectors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/features.hpp"
#include "thrown_message.hpp"

namespace midhmi::signal {
namespace {

// Two channels, five samples (C x T, column t = both channels at time t).
//   ch0: 1 -2  3 -4  5   steps 3 5 7 9, four sign changes
//   ch1: 0  0  2  2 -1   one sign change (2 -> -1, step 3); 0 has no sign
Eigen::MatrixXd small_window() {
  Eigen::MatrixXd w(2, 5);
  w << 1, -2, 3, -4, 5,  //
      0, 0, 2, 2, -1;
  return w;
}

double above(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
double below(double x) { return std::nextafter(x, 0.0); }

TEST(Features, MeanAbsoluteValue) {
  const Eigen::VectorXd v = mav(small_window());
  ASSERT_EQ(v.size(), 2);
  EXPECT_DOUBLE_EQ(v[0], 15.0 / 5);  // (1 + 2 + 3 + 4 + 5) / 5
  EXPECT_DOUBLE_EQ(v[1], 5.0 / 5);   // (0 + 0 + 2 + 2 + 1) / 5
}

TEST(Features, RootMeanSquare) {
  const Eigen::VectorXd v = rms(small_window());
  EXPECT_DOUBLE_EQ(v[0], std::sqrt(55.0 / 5));  // 1 + 4 + 9 + 16 + 25 = 55
  EXPECT_DOUBLE_EQ(v[1], std::sqrt(9.0 / 5));   // 4 + 4 + 1
}

TEST(Features, WaveformLength) {
  const Eigen::VectorXd v = wl(small_window());
  EXPECT_DOUBLE_EQ(v[0], 3 + 5 + 7 + 9);
  EXPECT_DOUBLE_EQ(v[1], 0 + 2 + 0 + 3);
}

TEST(Features, VarianceIsTheSampleVarianceAboutTheWindowMean) {
  const Eigen::VectorXd v = var(small_window());
  // ch0: mean 0.6, sum (x - 0.6)^2 = 55 - 5 * 0.36 = 53.2, / (5 - 1).
  EXPECT_NEAR(v[0], 53.2 / 4, 1e-12);
  // ch1: mean 0.6, 9 - 1.8 = 7.2, / 4.
  EXPECT_NEAR(v[1], 7.2 / 4, 1e-12);
  // A constant channel far from zero has no variance (no E[x^2] - E[x]^2).
  const Eigen::MatrixXd flat = Eigen::MatrixXd::Constant(1, 4, 1e8);
  EXPECT_EQ(var(flat)[0], 0.0);
}

TEST(Features, ZeroCrossingsCountStrictSignChangesWithLargeEnoughSteps) {
  const Eigen::MatrixXd w = small_window();
  auto count = [&](double threshold) {
    const Eigen::VectorXd v = zc(w, threshold);
    return std::pair<double, double>(v[0], v[1]);
  };
  // Threshold 0: every strict sign change; ch1's 0 -> 2 is not one.
  EXPECT_EQ(count(0.0), std::pair(4.0, 1.0));
  // ch1's only crossing and ch0's first both have a step of exactly 3:
  // counted at the threshold (>=), not above it.
  EXPECT_EQ(count(below(3.0)), std::pair(4.0, 1.0));
  EXPECT_EQ(count(3.0), std::pair(4.0, 1.0));
  EXPECT_EQ(count(above(3.0)), std::pair(3.0, 0.0));
  // ch0's steps 5, 7, 9 around 5.
  EXPECT_EQ(count(below(5.0)), std::pair(3.0, 0.0));
  EXPECT_EQ(count(5.0), std::pair(3.0, 0.0));
  EXPECT_EQ(count(above(5.0)), std::pair(2.0, 0.0));
  EXPECT_EQ(count(9.0), std::pair(1.0, 0.0));
  EXPECT_EQ(count(above(9.0)), std::pair(0.0, 0.0));
}

TEST(Features, ZeroCrossingsOfTinyValuesAreNotLostToUnderflow) {
  Eigen::MatrixXd w(1, 3);
  w << 1e-200, -1e-200, 1e-200;  // the product of neighbours underflows to -0
  EXPECT_EQ(zc(w, 0.0)[0], 2.0);
}

TEST(Features, SlopeSignChangesCompareTheProductOfNeighbourDifferences) {
  const Eigen::MatrixXd w = small_window();
  // ch0's interior samples: -2: (-3)(-5) = 15; 3: (5)(7) = 35; -4: (-7)(-9) = 63.
  // ch1's: every product is 0 (flat neighbours).
  auto count = [&](double threshold) {
    const Eigen::VectorXd v = ssc(w, threshold);
    return std::pair<double, double>(v[0], v[1]);
  };
  // At threshold 0 a flat stretch counts at every sample (0 >= 0).
  EXPECT_EQ(count(0.0), std::pair(3.0, 3.0));
  EXPECT_EQ(count(std::numeric_limits<double>::denorm_min()), std::pair(3.0, 0.0));
  EXPECT_EQ(count(15.0), std::pair(3.0, 0.0));
  EXPECT_EQ(count(above(15.0)), std::pair(2.0, 0.0));
  EXPECT_EQ(count(below(35.0)), std::pair(2.0, 0.0));
  EXPECT_EQ(count(35.0), std::pair(2.0, 0.0));
  EXPECT_EQ(count(above(35.0)), std::pair(1.0, 0.0));
  EXPECT_EQ(count(63.0), std::pair(1.0, 0.0));
  EXPECT_EQ(count(above(63.0)), std::pair(0.0, 0.0));
}

TEST(Features, SlopeSignChangesIgnoreMonotoneStretches) {
  Eigen::MatrixXd ramp(1, 6);
  ramp << 0, 1, 2, 3, 5, 8;  // every product is negative
  EXPECT_EQ(ssc(ramp, 0.0)[0], 0.0);
  EXPECT_EQ(zc(ramp, 0.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(wl(ramp)[0], 8.0);
}

TEST(Features, ShortWindows) {
  Eigen::MatrixXd one(2, 1);
  one << -3, 4;
  EXPECT_EQ(mav(one), Eigen::Vector2d(3, 4));
  EXPECT_EQ(rms(one), Eigen::Vector2d(3, 4));
  EXPECT_EQ(wl(one), Eigen::Vector2d(0, 0));
  EXPECT_EQ(zc(one, 0.0), Eigen::Vector2d(0, 0));
  EXPECT_EQ(ssc(one, 0.0), Eigen::Vector2d(0, 0));
  EXPECT_THROW(var(one), InputError);  // needs two samples
  Eigen::MatrixXd two(1, 2);
  two << 1, 3;
  EXPECT_DOUBLE_EQ(var(two)[0], 2.0);  // (1 + 1) / 1
}

TEST(Features, TakeBlocksFloatsAndIntegers) {
  const Eigen::MatrixXd w = small_window();
  // The first three samples of the window, as a block and as a copy.
  const Eigen::MatrixXd head = w.leftCols(3);
  EXPECT_EQ(wl(w.leftCols(3)), wl(head));
  EXPECT_DOUBLE_EQ(wl(head)[0], 3 + 5);
  // A T x C recording, read through its transpose.
  const Eigen::MatrixXd recording = w.transpose();
  EXPECT_EQ(mav(recording.transpose()), mav(w));
  // float windows (the networks' type) and raw integer units (the MYO).
  EXPECT_EQ(zc(w.cast<float>(), 5.0), zc(w, 5.0));
  EXPECT_EQ(ssc(w.cast<int>(), 35.0), ssc(w, 35.0));
  EXPECT_DOUBLE_EQ(mav(w.cast<int>())[0], 3.0);
}

TEST(Features, AgreeWithEachOtherOnRandomWindows) {
  // RMS^2 = mean^2 + (T-1)/T VAR and MAV <= RMS, channel by channel.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(2.0, 30.0);
  Eigen::MatrixXd w(8, 200);
  for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = noise(rng);
  const Eigen::VectorXd r = rms(w), v = var(w), m = mav(w), mean = w.rowwise().mean();
  for (Eigen::Index c = 0; c < w.rows(); ++c) {
    EXPECT_NEAR(r[c] * r[c], mean[c] * mean[c] + 199.0 / 200.0 * v[c], 1e-9 * r[c] * r[c]);
    EXPECT_LE(m[c], r[c]);
  }
  // ZC without a threshold never counts more than T - 1 crossings, and a
  // huge threshold none.
  EXPECT_LE(zc(w, 0.0).maxCoeff(), 199.0);
  EXPECT_EQ(zc(w, 1e9).maxCoeff(), 0.0);
}

TEST(Features, RejectBadWindowsAndThresholds) {
  EXPECT_THROW(mav(Eigen::MatrixXd(2, 0)), InputError);
  EXPECT_THROW(rms(Eigen::MatrixXd(0, 5)), InputError);
  Eigen::MatrixXd w = small_window();
  w(1, 3) = std::numeric_limits<double>::quiet_NaN();
  std::string message = test::thrown_message([&] { wl(w); });
  EXPECT_NE(message.find("channel 1, sample 3"), std::string::npos) << message;
  EXPECT_THROW(zc(small_window(), -1.0), ConfigError);
  EXPECT_THROW(ssc(small_window(), std::numeric_limits<double>::infinity()), ConfigError);
}

TEST(FeatureGroups, NamesAndGroups) {
  EXPECT_EQ(feature_group("HTD"), (std::vector{Feature::mav, Feature::zc, Feature::ssc, Feature::wl}));
  EXPECT_EQ(feature_group("RMS"), std::vector{Feature::rms});
  for (const Feature f : {Feature::mav, Feature::rms, Feature::wl, Feature::zc, Feature::ssc, Feature::var})
    EXPECT_EQ(feature_from_name(feature_name(f)), f);
  EXPECT_EQ(feature_name(Feature::ssc), "SSC");
  EXPECT_THROW(feature_group("TDPSD"), ConfigError);
  EXPECT_THROW(feature_from_name("mav"), ConfigError);  // names are upper case, as LibEMG's
}

TEST(FeatureExtractor, HudginsVectorIsFeatureMajorWithNamedEntries) {
  const FeatureExtractor htd("HTD", FeatureThresholds(3.5, 20.0));
  EXPECT_EQ(htd.size(2), 8);
  EXPECT_EQ(htd.names(2), (std::vector<std::string>{"MAV_ch0", "MAV_ch1", "ZC_ch0", "ZC_ch1", "SSC_ch0", "SSC_ch1",
                                                    "WL_ch0", "WL_ch1"}));
  Eigen::VectorXd expected(8);
  // MAV 3, 1; ZC steps >= 3.5: 5, 7, 9 on ch0, none on ch1; SSC products
  // >= 20: 35, 63 on ch0, none on ch1; WL 24, 5.
  expected << 3, 1, 3, 0, 2, 0, 24, 5;
  EXPECT_EQ(htd.extract(small_window()), expected);
}

TEST(FeatureExtractor, ExtractsAnyListInItsOrderAndStacksWindows) {
  const FeatureExtractor fx({Feature::var, Feature::mav}, FeatureThresholds(0, 0));
  EXPECT_EQ(fx.names(3), (std::vector<std::string>{"VAR_ch0", "VAR_ch1", "VAR_ch2", "MAV_ch0", "MAV_ch1", "MAV_ch2"}));
  const Eigen::MatrixXd a = small_window(), b = -2.0 * small_window();
  const Eigen::MatrixXd X = fx.extract_all(std::vector{a, b});
  ASSERT_EQ(X.rows(), 2);
  ASSERT_EQ(X.cols(), 4);
  EXPECT_NEAR(X(0, 0), 13.3, 1e-12);
  EXPECT_NEAR(X(1, 0), 4 * 13.3, 1e-12);  // VAR scales with the square
  EXPECT_DOUBLE_EQ(X(0, 3), 1.0);
  EXPECT_DOUBLE_EQ(X(1, 3), 2.0);
  EXPECT_THROW(fx.extract_all(std::vector{a, Eigen::MatrixXd(a.topRows(1))}), InputError);
  EXPECT_EQ(fx.extract_all(std::vector<Eigen::MatrixXd>{}).size(), 0);
}

TEST(FeatureExtractor, RejectsBadConfigurations) {
  EXPECT_THROW(FeatureExtractor(std::vector<Feature>{}, FeatureThresholds(0, 0)), ConfigError);
  EXPECT_THROW(FeatureExtractor({Feature::mav, Feature::wl, Feature::mav}, FeatureThresholds(0, 0)), ConfigError);
  EXPECT_THROW(FeatureExtractor("HTD", FeatureThresholds(-1, 0)), ConfigError);
  EXPECT_THROW(FeatureExtractor("HTD", FeatureThresholds(0, std::nan(""))), ConfigError);
  EXPECT_THROW(FeatureExtractor("LS4", FeatureThresholds(0, 0)), ConfigError);
}

}  // namespace
}  // namespace midhmi::signal
