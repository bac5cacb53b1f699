// The library's seeded stream: SplitMix64's published outputs, and our own
// distributions (the same numbers on every standard library) against their
// defining properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "midhmi/core/random.hpp"

namespace midhmi {
namespace {

TEST(Rng, SplitMix64ReferenceOutputs) {
  // The first outputs of SplitMix64 from state 0 (Vigna's reference code).
  Rng r(0);
  EXPECT_EQ(r.next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(r.next(), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(r.next(), 0x06C45D188009454Full);
  // The finaliser alone is one step from the state before it.
  EXPECT_EQ(mix_seed(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(mix_seed(7, 3), mix_seed(7 + 3 * kGoldenGamma));
}

TEST(Rng, SameSeedSameStreamOtherSeedOtherStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Rng, UniformIsInItsIntervalWithTheRightMoments) {
  Rng r(1);
  const int n = 200000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sq += u * u;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 0.002);
  for (int i = 0; i < 1000; ++i) {
    const double v = r.uniform(-3.0, 5.0);
    ASSERT_GE(v, -3.0);
    ASSERT_LT(v, 5.0);
  }
}

TEST(Rng, BelowIsUniformOverItsRange) {
  // Chi-square over 7 bins: 6 degrees of freedom, 99.9 % quantile 22.46.
  Rng r(2);
  const int n = 70000;
  std::vector<int> count(7, 0);
  for (int i = 0; i < n; ++i) {
    const auto k = r.below(7);
    ASSERT_LT(k, 7u);
    ++count[k];
  }
  double chi2 = 0;
  for (const int c : count) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 22.46);
  EXPECT_EQ(Rng(5).below(1), 0u);
}

TEST(Rng, NormalHasMeanZeroVarianceOneAndNormalTails) {
  Rng r(3);
  const int n = 200000;
  double sum = 0, sq = 0, fourth = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    sum += z;
    sq += z * z;
    fourth += z * z * z * z;
    beyond2 += std::abs(z) > 2.0;
  }
  EXPECT_NEAR(sum / n, 0.0, 4 / std::sqrt(double(n)));
  EXPECT_NEAR(sq / n, 1.0, 0.015);
  EXPECT_NEAR(fourth / n, 3.0, 0.1);                  // kurtosis of a normal
  EXPECT_NEAR(double(beyond2) / n, 0.0455, 0.003);    // P(|z| > 2)
  Rng s(4);
  EXPECT_EQ(s.normal(5.0, 0.0), 5.0);                 // sd 0 draws nothing ...
  Rng t(4);
  EXPECT_EQ(s.next(), t.next());                      // ... so the stream is untouched
}

TEST(Shuffle, IsADeterministicPermutation) {
  std::vector<int> a(50), b;
  std::iota(a.begin(), a.end(), 0);
  b = a;
  Rng r1(9), r2(9);
  shuffle(a, r1);
  shuffle(b, r2);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> expected(50);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(sorted, expected);
  std::vector<int> identity(50);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_NE(a, identity);
}

}  // namespace
}  // namespace midhmi
