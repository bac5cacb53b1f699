#include "midhmi/core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace midhmi {
namespace {

// Reference values: numpy.percentile(v, 100 * q) with its default linear method.
TEST(Percentile, InterpolatesBetweenTheClosestRanksAsNumPy) {
  const std::vector<double> v{7, 1, 3, 5};  // sorted: 1 3 5 7
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 7.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 4.0);       // numpy: 4.0
  EXPECT_DOUBLE_EQ(percentile(v, 0.25), 2.5);      // numpy: 2.5
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 6.94);     // numpy: 6.94
  EXPECT_DOUBLE_EQ(percentile(v, 1.0 / 3.0), 3.0); // numpy: 3.0
}

TEST(Percentile, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(median(std::vector<double>{5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median(std::vector<double>{4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median(std::vector<double>{42}), 42.0);
}

TEST(Percentile, LeavesTheInputInOrderAndSaysNaNForNothing) {
  const std::vector<double> v{3, 2, 1};
  (void)percentile(v, 0.5);
  EXPECT_EQ(v, (std::vector<double>{3, 2, 1}));
  EXPECT_TRUE(std::isnan(percentile(std::vector<double>{}, 0.5)));
  EXPECT_TRUE(std::isnan(percentile(v, 1.5)));
  EXPECT_TRUE(std::isnan(percentile(v, -0.1)));
}

TEST(Percentile, InPlaceAgreesWithSortingOnManyValues) {
  std::vector<double> v;
  for (int k = 0; k < 1001; ++k) v.push_back(std::fmod(k * 7919.0, 1009.0));
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (double q : {0.0, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    const double pos = q * 1000.0;
    const auto lo = std::size_t(std::floor(pos));
    const double want = lo + 1 < sorted.size() ? sorted[lo] + (pos - double(lo)) * (sorted[lo + 1] - sorted[lo]) : sorted[lo];
    std::vector<double> copy = v;
    EXPECT_DOUBLE_EQ(percentile_in_place(copy, q), want) << "q " << q;
  }
}

TEST(MeanSd, SampleStandardDeviationAsPythonsStatistics) {
  // statistics.mean and statistics.stdev of these: 5 and 2.138089935299395.
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  const MeanSd s = mean_sd(v);
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, 2.138089935299395, 1e-15);
  EXPECT_EQ(s.text(2), "5.00 ± 2.14");
  // Scaled: a fraction as percent.
  EXPECT_EQ(mean_sd(std::vector<double>{0.9, 0.95}).text(1, 100), "92.5 ± 3.5");
}

TEST(MeanSd, OneValueHasNoSpreadAndNoneSaysSo) {
  const MeanSd one = mean_sd(std::vector<double>{0.25});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 0.25);
  EXPECT_EQ(one.sd, 0.0);
  const MeanSd none = mean_sd(std::vector<double>{});
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.text(3), "-");
}

}  // namespace
}  // namespace midhmi
