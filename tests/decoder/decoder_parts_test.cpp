// The decoder's parts: debounce, force policy, clock mapping.
#include <gtest/gtest.h>

#include <random>

#include "midhmi/decoder/clock_map.hpp"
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

TEST(ClockMap, LearnsOffsetAndDriftThroughJitteredDelays) {
  // A device clock 5 s behind the host, running 100 ppm fast; packets arrive
  // after 2 ms plus exponential jitter of 3 ms mean, one in 20 delayed by 50 ms.
  std::mt19937 rng(4);
  std::exponential_distribution<double> jitter(1 / 0.003);
  std::uniform_real_distribution<double> u(0, 1);
  ClockMap map;
  double worst_late = 0;
  for (int k = 0; k < 60 * 100; ++k) {
    const double host_true = 100.0 + k / 100.0;
    const double device = (host_true - 5.0) * (1 + 100e-6);
    const double received = host_true + 0.002 + jitter(rng) + (u(rng) < 0.05 ? 0.05 : 0.0);
    map.observe(device, received);
    if (k > 30 * 100) worst_late = std::max(worst_late, std::abs(map.to_session(device) - host_true));
  }
  EXPECT_NEAR(map.drift(), 1 / (1 + 100e-6) - 1, 5e-6);
  // The map follows the delivery delay's lower part: within a few ms of the true time.
  EXPECT_LT(worst_late, 0.006);
  EXPECT_GT(map.outliers(), 200);
  ClockMap fresh;
  EXPECT_EQ(fresh.to_session(3.5), 3.5);
}

TEST(ClockMap, ABurstOfDelayedArrivalsAtTheStartDoesNotSqueezeTime) {
  // A sender descheduled at the start: its first 200 ms of frames arrive at
  // once, 200 ms late, then every frame on time (2 ms delay) for 3 s.
  ClockMap map;
  for (int k = 0; k < 50; ++k) map.observe(k * 0.004, 10.2 + 0.002);
  double worst = 0;
  for (int k = 50; k < 800; ++k) {
    const double device = k * 0.004;
    map.observe(device, 10.0 + device + 0.002);
    if (k > 500) worst = std::max(worst, std::abs(map.to_session(device) - (10.0 + device)));
  }
  EXPECT_LE(std::abs(map.drift()), 1e-3 + 1e-12);  // the rate stays a clock's
  EXPECT_LT(worst, 0.02);                  // and the times are the true ones within 20 ms after 2 s
  // Session time runs at the device's rate: 1 s of device time is 1 s here.
  EXPECT_NEAR(map.to_session(3.0) - map.to_session(2.0), 1.0, 2e-3);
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
