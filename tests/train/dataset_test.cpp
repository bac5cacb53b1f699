// The dataset builder: windows and their labels, the validation tails held
// out of every labelled segment, the normalisation range fitted on the
// training split alone, the batches filled from the sessions' samples, and
// recordings that cannot train refused by name.
#include <gtest/gtest.h>

#include "midhmi/core/error.hpp"
#include "midhmi/train/dataset.hpp"
#include "synthetic_recordings.hpp"

namespace midhmi::train {
namespace {

using synthetic::ramp_recording;
using synthetic::kNames;
using synthetic::Segment;

DatasetOptions options(double length_s, double step_s) {
  DatasetOptions o;
  o.align.need_wrist = false;
  o.timing = {length_s, step_s};
  return o;
}

TEST(Dataset, WindowsCarryTheLabelOfTheirCentreAndNeverStraddle) {
  // 100 Hz: windows of 20 samples every 10; segments of 2 s.
  const io::Recording r = ramp_recording({{0, 2}, {1, 2}, {0, 2}, {2, 2}}, kNames, 2, 100.0);
  const Dataset d = build_dataset({&r}, {}, {}, {"r.h5"}, options(0.2, 0.1));
  EXPECT_EQ(d.channels, 2);
  EXPECT_EQ(d.rate_hz, 100.0);
  EXPECT_EQ(d.classes, kNames);
  EXPECT_EQ(d.samples.length, 20);
  EXPECT_EQ(d.samples.step, 10);
  ASSERT_EQ(d.train.size(), 1u);
  // 8 s = 800 samples: starts 0, 10, ..., 780 (79 windows), less the one
  // window that straddles each of the 3 label changes (starts 190, 390, 590).
  const auto& w = d.train[0].windows;
  for (const auto& x : w) {
    EXPECT_FALSE(x.straddles);
    const int centre = r.labels->at(r.emg->t[x.first + 10]);
    EXPECT_EQ(x.gesture, centre);
  }
  EXPECT_EQ(w.size(), 79u - 3u);
  const auto counts = class_counts(all_windows(d.train), 3);
  EXPECT_EQ(counts[0] + counts[1] + counts[2], long(w.size()));
  EXPECT_EQ(counts[1], counts[2]);
}

TEST(Dataset, ValidationTailsAreTheLastWindowsOfEverySegmentAndShareNoSample) {
  const io::Recording r = ramp_recording({{0, 2}, {1, 2}, {0, 2}, {2, 2}}, kNames, 2, 100.0);
  const Dataset all = build_dataset({&r}, {}, {}, {"r.h5"}, options(0.2, 0.1));
  const Dataset d = build_dataset({&r}, {}, {}, {"r.h5"}, options(0.2, 0.1), 0.2);
  ASSERT_EQ(d.validation.size(), 1u);
  EXPECT_EQ(d.validation[0].source, "r.h5 (tails)");
  EXPECT_EQ(d.validation[0].aligned.get(), d.train[0].aligned.get());  // one aligned session, shared
  // Each of the 4 segments has 19 windows (starts base, base + 10, ...,
  // base + 180): the last round(0.2 x 19) = 4 validate, and training keeps
  // the 14 that end before the first of those begins (base + 150).
  EXPECT_EQ(d.validation[0].windows.size(), 16u);
  EXPECT_EQ(d.train[0].windows.size(), 56u);
  std::vector<int> per_gesture(3, 0);
  for (const auto& w : d.validation[0].windows) ++per_gesture[std::size_t(w.gesture)];
  for (int g = 0; g < 3; ++g) EXPECT_GT(per_gesture[std::size_t(g)], 0) << "gesture " << g;
  // No training window overlaps a validation window.
  for (const auto& t : d.train[0].windows)
    for (const auto& v : d.validation[0].windows) {
      const bool overlap = t.first < v.first + 20 && v.first < t.first + 20;
      EXPECT_FALSE(overlap) << "train window at " << t.first << ", validation window at " << v.first;
    }
  EXPECT_EQ(all.train[0].windows.size(), 76u);
}

TEST(Dataset, TheNormalisationRangeComesFromTheTrainingSplitOnly) {
  const io::Recording train = ramp_recording({{0, 1}, {1, 1}}, kNames, 2, 100.0, 1.0, "s1");
  const io::Recording test = ramp_recording({{0, 1}, {1, 1}}, kNames, 2, 100.0, 1000.0, "s2");
  const Dataset d = build_dataset({&train}, {}, {&test}, {"a.h5", "b.h5"}, options(0.2, 0.1));
  ASSERT_EQ(d.range.min.size(), 2);
  // Channel c holds (c + 1) (k + 1) for k = 0 .. 199.
  EXPECT_DOUBLE_EQ(d.range.min[0], 1.0);
  EXPECT_DOUBLE_EQ(d.range.max[0], 200.0);
  EXPECT_DOUBLE_EQ(d.range.min[1], 2.0);
  EXPECT_DOUBLE_EQ(d.range.max[1], 400.0);
  EXPECT_EQ(d.test.size(), 1u);
  EXPECT_EQ(d.test[0].source, "b.h5");
}

TEST(Dataset, FillBatchCopiesTheWindowsSamplesIntoTheLayout) {
  const io::Recording r = ramp_recording({{0, 1}, {1, 1}}, kNames, 3, 100.0);
  const Dataset d = build_dataset({&r}, {}, {}, {"r.h5"}, options(0.2, 0.1));
  const auto windows = all_windows(d.train);
  ASSERT_GE(windows.size(), 4u);
  const auto l = nn::train::BatchLayout::make(3, 20, 2);
  nn::Mat<float> emg, quat;
  fill_batch(windows, 1, 4, l, emg, quat);
  ASSERT_EQ(emg.rows(), 3);
  ASSERT_EQ(emg.cols(), l.cols());
  for (int n = 0; n < 3; ++n) {
    const std::size_t first = windows[std::size_t(1 + n)].session->windows[windows[std::size_t(1 + n)].window].first;
    for (Eigen::Index j = 0; j < 20; ++j)
      for (Eigen::Index c = 0; c < 3; ++c)
        EXPECT_EQ(emg(c, l.first(n) + j), float((c + 1) * double(first + std::size_t(j) + 1))) << "window " << n;
    // The padding is zero, and without a wrist stream the quaternion is the identity.
    for (int p = 1; p <= 2; ++p) EXPECT_EQ(emg.col(l.first(n) - p).norm(), 0.f);
    EXPECT_EQ(quat(0, l.first(n)), 1.f);
    EXPECT_EQ(quat.col(l.first(n)).tail(3).norm(), 0.f);
  }
}

TEST(Dataset, RecordingsThatCannotTrainAreRefusedByName) {
  const io::Recording two = ramp_recording({{0, 1}, {1, 1}}, kNames, 2, 100.0);
  const io::Recording three = ramp_recording({{0, 1}, {1, 1}}, kNames, 3, 100.0);
  try {
    build_dataset({&two, &three}, {}, {}, {"two.h5", "three.h5"}, options(0.2, 0.1));
    ADD_FAILURE() << "channel counts that differ were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("three.h5: 3 sEMG channels, two.h5 has 2"), std::string::npos) << e.what();
  }
  io::Recording unlabelled = two;
  unlabelled.labels.reset();
  try {
    build_dataset({&unlabelled}, {}, {}, {"u.h5"}, options(0.2, 0.1));
    ADD_FAILURE() << "a recording without labels was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("u.h5: no labels"), std::string::npos) << e.what();
  }
  io::Recording other_names = two;
  other_names.labels->names = {"Re", "X", "Y"};
  EXPECT_THROW(build_dataset({&two, &other_names}, {}, {}, {"a.h5", "b.h5"}, options(0.2, 0.1)), InputError);
  const io::Recording short_one = ramp_recording({{0, 0.1}}, kNames, 2, 100.0);
  EXPECT_THROW(build_dataset({&short_one}, {}, {}, {"s.h5"}, options(0.2, 0.1)), InputError);
}

}  // namespace
}  // namespace midhmi::train
