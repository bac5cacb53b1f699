// The clock map of a live device stream: offset and drift learnt through
// jittered, delayed arrivals, and a rate that stays a clock's.
#include <gtest/gtest.h>

#include <random>

#include "midhmi/online/clock_map.hpp"

namespace midhmi::online {
namespace {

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

}  // namespace
}  // namespace midhmi::online
