// The decoder's parts: debounce, force policy, probability average.
#include <gtest/gtest.h>

#include "midhmi/decoder/debouncer.hpp"
#include "midhmi/decoder/force_policy.hpp"
#include "midhmi/decoder/probability_average.hpp"

namespace midhmi::decoder {
namespace {

TEST(Debouncer, ChangesOnlyAfterThreeEqualPredictions) {
  Debouncer d({.change = 3});
  const std::vector<int> in = {0, 2, 2, 1, 2, 2, 2, 2, 3, 3, 2, 3, 3, 3};
  const std::vector<int> want = {0, 0, 0, 0, 0, 0, 2, 2, 2, 2, 2, 2, 2, 3};
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(d.update(in[i]), want[i]) << "window " << i;
  d.reset();
  EXPECT_EQ(d.current(), 0);
  Debouncer immediate({.change = 1});
  EXPECT_EQ(immediate.update(5), 5);
}

TEST(Debouncer, AChangeFromOneGraspToAnotherNeedsTheRegraspCount) {
  Debouncer d({.change = 2, .regrasp = 4});
  // Rest -> 1 after 2 windows; 1 -> 2 only after 4; a flicker of 3 windows of 2 is ignored;
  // 2 -> rest after 2 again.
  const std::vector<int> in = {1, 1, 2, 2, 2, 1, 2, 2, 2, 2, 0, 0};
  const std::vector<int> want = {0, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 0};
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(d.update(in[i]), want[i]) << "window " << i;
  // A regrasp count below the change count is the change count (the paper's debounce).
  Debouncer paper({.change = 3, .regrasp = 0});
  for (int p : {1, 1, 1, 2, 2}) paper.update(p);
  EXPECT_EQ(paper.update(2), 2);
  // In the onset windows after a change from rest a correction takes the change count:
  // rest -> 1 (2 windows), 1 -> 2 within the first 3 windows of the grasp after 2; once the grasp is
  // held (3 windows after its onset), 2 -> 3 needs 4 again.
  Debouncer onset({.change = 2, .regrasp = 4, .onset = 3});
  const std::vector<int> in2 = {1, 1, 2, 2, 3, 3, 3, 3};
  const std::vector<int> want2 = {0, 1, 1, 2, 2, 2, 2, 3};
  for (std::size_t i = 0; i < in2.size(); ++i) EXPECT_EQ(onset.update(in2[i]), want2[i]) << "onset window " << i;
  // The onset windows begin again at each grasp, and after reset.
  for (int p : {0, 0, 1, 1}) onset.update(p);
  EXPECT_EQ(onset.current(), 1);
  onset.update(2);
  EXPECT_EQ(onset.update(2), 2);
  onset.reset();
  for (int p : {1, 1, 1, 1}) onset.update(p);
  onset.update(2);
  EXPECT_EQ(onset.update(2), 1) << "held past the onset windows: 4 windows needed";
  // Rest as another class index.
  Debouncer rest7({.change = 1, .regrasp = 3}, 7);
  EXPECT_EQ(rest7.update(1), 1);
  EXPECT_EQ(rest7.update(2), 1);
  EXPECT_EQ(rest7.update(7), 7);
}

TEST(Debouncer, AfterAGapAChangeToAnotherGraspNeedsOnlyTheChangeCount) {
  const DebounceWindows w{.change = 2, .regrasp = 4, .onset = 3};
  Debouncer held(w), gap(w);
  for (int i = 0; i < 6; ++i) {  // grasp 1, held past its onset windows
    held.update(1);
    gap.update(1);
  }
  gap.interrupt();
  EXPECT_EQ(gap.current(), 1) << "the gesture stays through the gap";
  const std::vector<int> want_held = {1, 1, 1, 2}, want_gap = {1, 2, 2, 2};
  for (std::size_t i = 0; i < want_held.size(); ++i) {
    EXPECT_EQ(held.update(2), want_held[i]) << "window " << i << " without a gap";
    EXPECT_EQ(gap.update(2), want_gap[i]) << "window " << i << " after a gap";
  }
}

TEST(ForceCommand, TheLatchAveragesTheFirstWindowsThenHolds) {
  ForceCommand latch({.policy = ForcePolicy::latch, .latch_windows = 3});
  latch.transition();
  EXPECT_DOUBLE_EQ(latch.update(10), 10);
  EXPECT_DOUBLE_EQ(latch.update(20), 15);
  EXPECT_DOUBLE_EQ(latch.update(30), 20);
  EXPECT_TRUE(latch.latched());
  EXPECT_DOUBLE_EQ(latch.update(90), 20);  // held
  latch.transition();
  EXPECT_DOUBLE_EQ(latch.update(4), 4);
  ForceCommand cont({.policy = ForcePolicy::continuous});
  EXPECT_DOUBLE_EQ(cont.update(7), 7);
  EXPECT_DOUBLE_EQ(cont.update(9), 9);
  EXPECT_EQ(parse_force_policy("continuous"), ForcePolicy::continuous);
  EXPECT_EQ(parse_force_policy("settled"), ForcePolicy::settled);
  EXPECT_EQ(to_string(ForcePolicy::smoothed), "smoothed");
  EXPECT_THROW(parse_force_policy("pid"), ConfigError);
}

TEST(ForceCommand, SettledFollowsTheRiseThenHoldsThePlateausMean) {
  ForceCommand c({.policy = ForcePolicy::settled, .settle_windows = 3, .settle_band_n = 1.0, .settle_max_windows = 20});
  c.transition();
  // A rise 2, 6, 10, 13, then a plateau 14.0, 14.5, 14.2: settled once the
  // last three lie within 1 N, holding their mean.
  for (double v : {2.0, 6.0, 10.0, 13.0, 14.0}) {
    EXPECT_DOUBLE_EQ(c.update(v), v) << "follows the estimate until it settles";
    EXPECT_FALSE(c.latched());
  }
  EXPECT_DOUBLE_EQ(c.update(14.5), 14.5);  // 13, 14, 14.5: 1.5 N apart, not yet
  EXPECT_DOUBLE_EQ(c.update(14.2), (14.0 + 14.5 + 14.2) / 3);
  EXPECT_TRUE(c.latched());
  EXPECT_DOUBLE_EQ(c.update(3), (14.0 + 14.5 + 14.2) / 3) << "held until the next transition";
  c.transition();
  EXPECT_FALSE(c.latched());
  EXPECT_DOUBLE_EQ(c.update(5), 5);
}

TEST(ForceCommand, SettledWaitsNoLongerThanItsBound) {
  ForceCommand c({.policy = ForcePolicy::settled, .settle_windows = 2, .settle_band_n = 0.1, .settle_max_windows = 5});
  c.transition();
  // Never settles (steps of 3 N): at the fifth window it holds the mean of the last two.
  for (int k = 1; k <= 4; ++k) EXPECT_DOUBLE_EQ(c.update(3.0 * k), 3.0 * k);
  EXPECT_DOUBLE_EQ(c.update(15), (12.0 + 15.0) / 2);
  EXPECT_TRUE(c.latched());
}

TEST(ForceCommand, SmoothedIsAMovingAverageRestartedAtTransitions) {
  ForceCommand c({.policy = ForcePolicy::smoothed, .smoothing_windows = 4});
  c.transition();
  EXPECT_DOUBLE_EQ(c.update(8), 8);                // the first estimate starts it
  EXPECT_DOUBLE_EQ(c.update(12), 8 + (12 - 8) / 4.0);
  EXPECT_DOUBLE_EQ(c.update(12), 9 + (12 - 9) / 4.0);
  EXPECT_FALSE(c.latched());
  c.transition();
  EXPECT_DOUBLE_EQ(c.update(2), 2);
}

TEST(ProbabilityAverage, MeansTheLastWindowsAndStartsAfresh) {
  ProbabilityAverage avg(2, 3);
  Eigen::VectorXf a(2), b(2);
  a << 1.0f, 0.0f;
  b << 0.0f, 1.0f;
  EXPECT_FLOAT_EQ(avg.update(a)[0], 1.0f);                // one window so far
  EXPECT_FLOAT_EQ(avg.update(b)[0], 0.5f);                // (1 + 0) / 2
  EXPECT_FLOAT_EQ(avg.update(b)[0], 1.0f / 3.0f);         // (1 + 0 + 0) / 3
  EXPECT_FLOAT_EQ(avg.update(b)[0], 0.0f);                // the first has left the three
  EXPECT_FLOAT_EQ(avg.update(a)[1], 2.0f / 3.0f);
  avg.reset();
  EXPECT_FLOAT_EQ(avg.update(b)[1], 1.0f);
  ProbabilityAverage own(2, 1);  // one window: its own probabilities
  EXPECT_FLOAT_EQ(own.update(a)[0], 1.0f);
  EXPECT_FLOAT_EQ(own.update(b)[0], 0.0f);
}

}  // namespace
}  // namespace midhmi::decoder
