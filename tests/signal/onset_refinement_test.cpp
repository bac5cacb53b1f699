// Label onsets from the sEMG energy: holds that start a reaction time after
// their cue are found where they start, the rests follow, and a hold that
// does not stand out keeps its cue times.
#include <gtest/gtest.h>

#include <cmath>

#include "midhmi/core/random.hpp"
#include "midhmi/signal/onset_refinement.hpp"

namespace midhmi::signal {
namespace {

// 10 s at 1 kHz, 4 channels of noise (sd 1); the muscles work (sd `gain`)
// from 0.3 s after each hold's cue to 0.2 s after its end.
io::EmgStream session(double gain_second_hold) {
  io::EmgStream e;
  e.rate_hz = 1000;
  const int n = 10000;
  e.data.resize(n, 4);
  Rng rng(5);
  for (int i = 0; i < n; ++i) {
    const double t = i / 1000.0;
    e.t.push_back(t);
    const bool first = t >= 2.3 && t < 4.2, second = t >= 6.3 && t < 8.2;
    const double sd = first ? 10.0 : second ? gain_second_hold : 1.0;
    for (int c = 0; c < 4; ++c) e.data(i, c) = float(sd * rng.normal() + 50.0);  // an electrode offset of 50
  }
  return e;
}

io::LabelStream cues() {
  io::LabelStream l;
  l.names = {"Re", "CG", "SG"};
  l.t_start = {0, 2, 4, 6, 8};
  l.t_end = {2, 4, 6, 8, 10};
  l.gesture = {0, 1, 0, 2, 0};
  return l;
}

TEST(OnsetRefinement, FindsWhereTheMusclesStartAndStop) {
  io::LabelStream l = cues();
  const auto changes = refine_onsets(session(10.0), l);
  ASSERT_EQ(changes.size(), 2u);
  for (const auto& c : changes) {
    EXPECT_TRUE(c.refined) << c.reason;
    EXPECT_NEAR(c.start_shift_s, 0.3, 0.03);
    EXPECT_NEAR(c.end_shift_s, 0.2, 0.03);
  }
  EXPECT_NEAR(l.t_start[1], 2.3, 0.03);
  EXPECT_NEAR(l.t_end[1], 4.2, 0.03);
  EXPECT_NEAR(l.t_start[3], 6.3, 0.03);
  for (std::size_t i = 1; i < l.size(); ++i) EXPECT_EQ(l.t_start[i], l.t_end[i - 1]) << "contiguous, " << i;
  EXPECT_EQ(l.t_start[0], 0.0);
  EXPECT_EQ(l.t_end[4], 10.0);
  EXPECT_EQ(l.gesture, (std::vector<int>{0, 1, 0, 2, 0}));
}

TEST(OnsetRefinement, AHoldThatDoesNotStandOutKeepsItsCueTimes) {
  io::LabelStream l = cues();
  const auto changes = refine_onsets(session(1.2), l);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_TRUE(changes[0].refined);
  EXPECT_FALSE(changes[1].refined);
  EXPECT_STREQ(changes[1].reason, "the hold's sEMG does not stand out from the rest");
  EXPECT_EQ(l.t_start[3], 6.0);
  EXPECT_EQ(l.t_end[3], 8.0);
}

}  // namespace
}  // namespace midhmi::signal
