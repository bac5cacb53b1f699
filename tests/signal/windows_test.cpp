// Windows, labels and splits on hand-made sessions, and a hand-made
// recording aligned to the sEMG clock.
#include "midhmi/signal/windows.hpp"

#include <gtest/gtest.h>

#include "midhmi/geometry/so3.hpp"
#include "midhmi/signal/aligned_session.hpp"
#include "midhmi/signal/dataset_split.hpp"
#include "midhmi/signal/emg_range.hpp"

namespace midhmi::signal {
namespace {

TEST(Windows, SecondsBecomeSamplesAtEachRate) {
  const WindowTiming paper;  // 75 ms, 37.5 ms
  EXPECT_EQ(window_samples(paper, 2000).length, 150);
  EXPECT_EQ(window_samples(paper, 2000).step, 75);
  EXPECT_EQ(window_samples(paper, 200).length, 15);
  EXPECT_EQ(window_samples(paper, 200).step, 8);  // 7.5 rounds up
  EXPECT_EQ(window_samples({0.26, 0.05}, 200).length, 52);
  EXPECT_THROW(window_samples({0.001, 0.001}, 200), ConfigError);
}

AlignedSession hand_made(std::size_t n) {
  AlignedSession s;
  s.rate_hz = 1000;
  for (std::size_t k = 0; k < n; ++k) s.t.push_back(k / 1000.0);
  s.emg = io::Rows<float>::Zero(Eigen::Index(n), 2);
  s.wrist = io::Rows<float>::Zero(Eigen::Index(n), 4);
  s.valid.assign(n, 1);
  s.gesture.assign(n, 0);
  s.force.assign(n, 0.0f);
  for (std::size_t k = 500; k < n; ++k) {
    s.gesture[k] = 2;
    s.force[k] = float(k);  // a ramp, so that window means are easy to check
  }
  return s;
}

TEST(Windows, CountsLabelsForcesAndExclusions) {
  AlignedSession s = hand_made(1000);
  WindowOptions o;
  o.samples = {100, 50};
  auto w = make_windows(s, o);
  ASSERT_EQ(w.size(), 19u);  // (1000 - 100) / 50 + 1
  EXPECT_EQ(w[0].first, 0u);
  EXPECT_EQ(w[18].first, 900u);
  EXPECT_DOUBLE_EQ(w[18].t_end, 0.999);
  // Window 9 covers 450..549: centre 500 has label 2, it straddles, mean force of 500..549 over 100 samples.
  EXPECT_EQ(w[9].gesture, 2);
  EXPECT_TRUE(w[9].straddles);
  EXPECT_NEAR(w[9].force, (500 + 549) / 2.0 * 50 / 100, 1e-9);
  EXPECT_EQ(w[8].gesture, 0);  // 400..499, centre 450
  EXPECT_FALSE(w[8].straddles);
  EXPECT_NEAR(w[12].force, (600 + 699) / 2.0, 1e-9);
  o.exclude_straddling = true;
  EXPECT_EQ(make_windows(s, o).size(), 18u);  // only 450..549 straddles
  // An invalid sample (a gap) removes the windows that contain it.
  s.valid[725] = 0;
  o.exclude_straddling = false;
  auto v = make_windows(s, o);
  EXPECT_EQ(v.size(), 17u);  // 650..749 and 700..799
  o.exclude_invalid = false;
  v = make_windows(s, o);
  EXPECT_FALSE(v[13].valid);
  EXPECT_FALSE(v[14].valid);
  EXPECT_TRUE(v[15].valid);
  // Unlabelled centres are left out unless asked for.
  s.gesture.assign(1000, -1);
  o.exclude_invalid = true;
  EXPECT_TRUE(make_windows(s, o).empty());
  EXPECT_TRUE(make_windows(hand_made(99), o).empty());
}

TEST(DatasetSplit, ThreeToOneToOneBySession) {
  auto sizes = [](std::size_t n) {
    const auto s = split_sessions(std::vector<std::string>(n, "x"));
    return std::vector<std::size_t>{s.train.size(), s.validation.size(), s.test.size()};
  };
  EXPECT_EQ(sizes(5), (std::vector<std::size_t>{3, 1, 1}));
  EXPECT_EQ(sizes(10), (std::vector<std::size_t>{6, 2, 2}));
  EXPECT_EQ(sizes(3), (std::vector<std::size_t>{1, 1, 1}));
  EXPECT_EQ(sizes(4), (std::vector<std::size_t>{2, 1, 1}));
  const auto s = split_sessions({"a", "b", "c", "d", "e"});
  EXPECT_EQ(s.train, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(s.validation, (std::vector<std::size_t>{3}));
  EXPECT_EQ(s.test, (std::vector<std::size_t>{4}));
  try {
    split_sessions({"a", "b"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 sessions"), std::string::npos);
  }
}

// A recording at 2 kHz sEMG, IMUs at 400 Hz turning at known rates, force at 10 Hz.
io::Recording recording() {
  io::Recording r;
  r.session = "s1";
  io::EmgStream e;
  e.rate_hz = 2000;
  for (int k = 0; k < 4000; ++k) e.t.push_back(k / 2000.0);
  e.data = io::Rows<float>::Zero(4000, 3);
  for (int k = 0; k < 4000; ++k) e.data.row(k) << float(k % 7), -float(k % 5), 2.0f;
  r.emg = e;
  for (auto* s : {&r.hand_imu, &r.forearm_imu}) {
    io::ImuStream imu;
    imu.rate_hz = 400;
    for (int k = 0; k < 800; ++k) imu.t.push_back(k / 400.0);
    imu.quat.resize(800, 4);
    *s = imu;
  }
  const Eigen::Vector3d w_fore(0, 0, 0.5), w_wrist(0.8, 0, 0);  // the forearm yaws, the wrist pronates
  const Quatd mount = Quatd::from_axis_angle(Eigen::Vector3d::UnitY(), 0.3);  // the hand IMU sits differently
  for (int k = 0; k < 800; ++k) {
    const double t = k / 400.0;
    const Quatd f = so3::exp(Eigen::Vector3d(w_fore * t));
    const Quatd h = f * so3::exp(Eigen::Vector3d(w_wrist * t)) * mount;
    r.forearm_imu->quat.row(k) << f.w(), f.x(), f.y(), f.z();
    r.hand_imu->quat.row(k) << h.w(), h.x(), h.y(), h.z();
  }
  io::ForceStream force;
  for (int k = 0; k <= 20; ++k) {
    force.t.push_back(k / 10.0);
    force.value.push_back(10.0 * k / 10.0);  // 10 N/s
  }
  r.force = force;
  io::LabelStream labels;
  labels.names = {"Re", "CG"};
  labels.t_start = {0.0, 1.0};
  labels.t_end = {1.0, 2.0};
  labels.gesture = {0, 1};
  r.labels = labels;
  return r;
}

TEST(AlignSession, ResamplesEveryStreamOntoTheEmgClock) {
  const auto s = align_session(recording(), {}, "rec.h5");
  ASSERT_EQ(s.size(), 4000u);
  EXPECT_EQ(s.emg(3, 0), 3.0f);
  // The relative wrist form sees only the wrist's rotation: 0.8 rad/s about the
  // forearm axis (the hand IMU's mounting is taken out by the neutral pose at t0).
  for (int k : {0, 1000, 3001}) {
    const double t = k / 2000.0;
    const Quatd got = Quatd::from_wxyz(s.wrist(k, 0), s.wrist(k, 1), s.wrist(k, 2), s.wrist(k, 3));
    EXPECT_NEAR(so3::angle(got), 0.8 * t, 2e-6) << t;
    EXPECT_GE(s.wrist(k, 0), 0.0f);
  }
  EXPECT_NEAR(s.force[1500], 7.5, 1e-5);  // 0.75 s at 10 N/s
  EXPECT_EQ(s.gesture[1999], 0);
  EXPECT_EQ(s.gesture[2000], 1);
  // Past the last IMU sample (1.9975 s) the wrist is unknown: those samples are invalid.
  EXPECT_TRUE(s.valid[3995]);
  EXPECT_FALSE(s.valid[3996]);
  EXPECT_TRUE(s.gaps.empty());
}

TEST(AlignSession, GapsInvalidateAndMissingStreamsAreNamed) {
  auto r = recording();
  // Drop 40 ms of forearm IMU samples (16 samples) around 1 s.
  io::ImuStream& f = *r.forearm_imu;
  f.t.erase(f.t.begin() + 392, f.t.begin() + 408);
  io::Rows<double> q(f.quat.rows() - 16, 4);
  q << f.quat.topRows(392), f.quat.bottomRows(f.quat.rows() - 408);
  f.quat = q;
  AlignOptions o;
  o.max_gap_s = 0.02;
  const auto s = align_session(r, o, "rec.h5");
  ASSERT_EQ(s.gaps.size(), 1u);
  EXPECT_EQ(s.gaps[0].stream, "forearm_imu");
  EXPECT_FALSE(s.valid[2000]);
  EXPECT_TRUE(s.valid[1900]);
  r.forearm_imu.reset();
  try {
    align_session(r, {}, "rec.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "rec.h5: no orientation stream 'forearm_imu/quat' (needed for the wrist quaternion) "
                           "(the recording has emg, hand_imu, force, labels)");
  }
  o.need_wrist = false;
  EXPECT_EQ(align_session(r, o).wrist(100, 0), 1.0f);  // identity without IMUs
}

TEST(EmgRange, FitsOnValidSamplesOnly) {
  AlignedSession a = hand_made(10), b = hand_made(10);
  for (int k = 0; k < 10; ++k) {
    a.emg.row(k) << float(k), 5.0f;
    b.emg.row(k) << float(-k), 5.0f;
  }
  b.valid[9] = 0;  // -9 is not counted
  const auto r = fit_emg_range({&a, &b});
  EXPECT_EQ(r.min[0], -8.0);
  EXPECT_EQ(r.max[0], 9.0);
  EXPECT_EQ(r.min[1], 5.0);
  EXPECT_EQ(r.max[1], 6.0);  // a constant channel gets a unit range
}

TEST(EmgRange, PercentilesAreNotSetByOneArtefact) {
  // 0 .. 999 on channel 0, and one artefact of 1e6 on channel 1's zeros.
  AlignedSession a = hand_made(1000);
  for (int k = 0; k < 1000; ++k) a.emg.row(k) << float(k), k == 500 ? 1e6f : float(k % 10);
  EmgRangeOptions o;
  o.low_quantile = 0.01;
  o.high_quantile = 0.99;
  const auto r = fit_emg_range({&a}, o);
  // Linear between closest ranks (core/statistics.hpp): 0.01 x 999 = 9.99.
  EXPECT_NEAR(r.min[0], 9.99, 1e-9);
  EXPECT_NEAR(r.max[0], 989.01, 1e-9);
  EXPECT_EQ(r.min[1], 0.0);
  EXPECT_EQ(r.max[1], 9.0);
  EXPECT_EQ(fit_emg_range({&a}).max[1], 1e6);  // the plain maximum is the artefact
  o.low_quantile = 0.5;
  o.high_quantile = 0.5;
  EXPECT_THROW(fit_emg_range({&a}, o), ConfigError);
}

TEST(EmgRange, TheFiltersSettlingIsLeftOut) {
  AlignedSession a = hand_made(100);
  for (int k = 0; k < 100; ++k) a.emg.row(k) << (k < 10 ? -1000.0f : float(k)), 1.0f;
  EmgRangeOptions o;
  o.skip_samples = 10;
  const auto r = fit_emg_range({&a}, o);
  EXPECT_EQ(r.min[0], 10.0);
  EXPECT_EQ(r.max[0], 99.0);
  o.skip_samples = 1000;  // at most half of a session is skipped
  EXPECT_EQ(fit_emg_range({&a}, o).min[0], 50.0);
}

}  // namespace
}  // namespace midhmi::signal
