// Augmentation of the training windows: each kind does what it says on the
// window it changes, the draws are the same for a seed (and another seed
// draws others), training with it is deterministic for a seed and thread
// count, and with every kind off nothing changes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "midhmi/core/error.hpp"
#include "midhmi/train/augmentation.hpp"
#include "midhmi/train/trainer.hpp"
#include "synthetic_recordings.hpp"

namespace midhmi::train {
namespace {

using synthetic::active_channel_recording;
using synthetic::ramp_recording;
using synthetic::Segment;

using synthetic::kNames;
const std::vector<Segment> kSegments = {{0, 2}, {1, 2}, {0, 2}, {2, 2}};

Dataset dataset_of(const io::Recording& r, double tail = 0.0) {
  DatasetOptions o;
  o.align.need_wrist = false;
  o.timing = {0.2, 0.1};
  return build_dataset({&r}, {}, {}, {"r.h5"}, o, tail);
}

struct Batch {
  nn::Mat<float> emg, quat;
};

Batch fill(Augmenter& a, const std::vector<WindowRef>& w, const nn::train::BatchLayout& l, std::size_t begin = 0) {
  Batch b;
  a.fill_batch(w, begin, begin + std::size_t(l.n), l, b.emg, b.quat);
  return b;
}

// Every training window of `d` in one batch, augmented and as recorded.
struct AugmentedAndRaw {
  int n = 0;
  nn::train::BatchLayout l;
  Batch aug, raw;
};
AugmentedAndRaw augment_all(const Dataset& d, const AugmentOptions& o, std::uint64_t seed) {
  const auto w = all_windows(d.train);
  AugmentedAndRaw r{int(w.size()), nn::train::BatchLayout::make(int(w.size()), 20, 2), {}, {}};
  Augmenter a(o, seed, 100.0);
  r.aug = fill(a, w, r.l);
  fill_batch(w, 0, w.size(), r.l, r.raw.emg, r.raw.quat);
  return r;
}

TEST(Augmentation, OffChangesNothing) {
  const io::Recording r = active_channel_recording(kSegments, kNames, 8, 100.0, 1);
  const Dataset d = dataset_of(r);
  const auto w = all_windows(d.train);
  const auto l = nn::train::BatchLayout::make(16, 20, 2);
  Augmenter off(AugmentOptions{}, 1, 100.0);
  EXPECT_FALSE(off.active());
  const Batch a = fill(off, w, l);
  Batch b;
  fill_batch(w, 0, 16, l, b.emg, b.quat);
  EXPECT_EQ(a.emg, b.emg);
  EXPECT_EQ(a.quat, b.quat);
}

TEST(Augmentation, GainScalesEachChannelOfAWindowByOnePositiveFactor) {
  io::Recording r = ramp_recording(kSegments, kNames, 4, 100.0);
  const Dataset d = dataset_of(r);
  const auto w = all_windows(d.train);
  const auto l = nn::train::BatchLayout::make(8, 20, 2);
  AugmentOptions o;
  o.gain_sd = 0.3;
  Augmenter a(o, 5, 100.0);
  const Batch aug = fill(a, w, l);
  Batch raw;
  fill_batch(w, 0, 8, l, raw.emg, raw.quat);
  std::vector<double> log_gains;
  for (int n = 0; n < 8; ++n)
    for (int c = 0; c < 4; ++c) {
      const double g = aug.emg(c, l.first(n)) / raw.emg(c, l.first(n));
      EXPECT_GT(g, 0);
      for (int t = 1; t < 20; ++t) EXPECT_NEAR(aug.emg(c, l.first(n) + t) / raw.emg(c, l.first(n) + t), g, 1e-5 * g);
      log_gains.push_back(std::log(g));
    }
  double mean = 0, sq = 0;
  for (double x : log_gains) mean += x / double(log_gains.size());
  for (double x : log_gains) sq += (x - mean) * (x - mean) / double(log_gains.size() - 1);
  EXPECT_NEAR(std::sqrt(sq), 0.3, 0.1);  // 32 draws of N(0, 0.3)
}

TEST(Augmentation, NoiseHasTheAskedSignalToNoiseRatio) {
  const io::Recording r = active_channel_recording(kSegments, kNames, 3, 100.0, 2);
  AugmentOptions o;
  o.noise_snr_db = 10.0;
  const auto [n, l, aug, raw] = augment_all(dataset_of(r), o, 6);
  double signal = 0, noise = 0;
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) {
      const Eigen::RowVectorXd s = raw.emg.block(c, l.first(k), 1, 20).cast<double>();
      const Eigen::RowVectorXd e = aug.emg.block(c, l.first(k), 1, 20).cast<double>() - s;
      signal += (s.array() - s.mean()).square().sum();
      noise += e.squaredNorm();
    }
  EXPECT_NEAR(10.0 * std::log10(signal / noise), 10.0, 0.3);
}

TEST(Augmentation, TimeShiftsMoveTheWindowWithinItsLabel) {
  const io::Recording r = ramp_recording(kSegments, kNames, 2, 100.0);
  const Dataset d = dataset_of(r);
  const auto w = all_windows(d.train);
  const int n = int(w.size());
  const auto l = nn::train::BatchLayout::make(n, 20, 2);
  AugmentOptions o;
  o.shift_s = 0.05;  // up to 5 samples
  Augmenter a(o, 7, 100.0);
  const Batch aug = fill(a, w, l);
  int moved = 0;
  for (int k = 0; k < n; ++k) {
    // The ramp's value names its sample: channel 0 holds k + 1.
    const long first = std::lround(aug.emg(0, l.first(k))) - 1;
    const signal::Window& win = w[std::size_t(k)].session->windows[w[std::size_t(k)].window];
    const long delta = first - long(win.first);
    EXPECT_LE(std::abs(delta), 5);
    moved += delta != 0;
    for (int t = 0; t < 20; ++t) {
      EXPECT_EQ(aug.emg(0, l.first(k) + t), float(first + t + 1));
      EXPECT_EQ(r.labels->at(r.emg->t[std::size_t(first + t)]), win.gesture);  // never across a label change
    }
  }
  EXPECT_GT(moved, n / 2);
}

TEST(Augmentation, ElectrodeShiftRotatesEachRingByInterpolation) {
  nn::Mat<float> x(8, 3), y;
  for (int c = 0; c < 8; ++c) x.row(c).setConstant(float(c));
  rotate_rings(x, {1, 8}, 1.0, y);  // column j takes column j - 1
  for (int c = 0; c < 8; ++c) EXPECT_EQ(y(c, 0), float((c + 7) % 8));
  rotate_rings(x, {1, 8}, -2.0, y);
  for (int c = 0; c < 8; ++c) EXPECT_EQ(y(c, 2), float((c + 2) % 8));
  rotate_rings(x, {1, 8}, 0.25, y);  // between column j and j - 1
  EXPECT_FLOAT_EQ(y(3, 0), 0.75f * 3 + 0.25f * 2);
  EXPECT_FLOAT_EQ(y(0, 0), 0.75f * 0 + 0.25f * 7);  // around the ring
  // A 2 x 4 grid: each ring of 4 turns on its own.
  rotate_rings(x, {2, 4}, 1.0, y);
  EXPECT_EQ(y(0, 0), 3.f);
  EXPECT_EQ(y(4, 0), 7.f);
  EXPECT_EQ(y(5, 0), 4.f);
  EXPECT_EQ(ring_layout("4x16", 64, "r.h5").columns, 16);
  EXPECT_THROW(ring_layout("", 8, "r.h5"), InputError);
  EXPECT_THROW(ring_layout("4by16", 64, "r.h5"), InputError);
  EXPECT_THROW(ring_layout("1x8", 64, "r.h5"), InputError);
  try {
    ring_layout("", 8, "r.h5");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r.h5: the sEMG stream has no electrode 'layout'"), std::string::npos) << e.what();
  }
}

TEST(Augmentation, GainFieldIsOneSmoothGainAroundTheArmSharedByTheRings) {
  // The field itself: one harmonic at a time is that harmonic.
  const double cos1[6] = {1, 0, 0, 0, 0, 0}, sin3[6] = {0, 0, 0, 0, 0, 2};
  double f[8];
  gain_field(cos1, 8, f);
  EXPECT_NEAR(f[0], 1.0, 1e-12);
  EXPECT_NEAR(f[2], 0.0, 1e-12);
  EXPECT_NEAR(f[4], -1.0, 1e-12);
  EXPECT_NEAR(f[1], std::sqrt(0.5), 1e-12);
  gain_field(sin3, 8, f);
  EXPECT_NEAR(f[1], 2.0 * std::sin(3.0 * std::numbers::pi / 4.0), 1e-12);

  io::Recording r = ramp_recording(kSegments, kNames, 16, 100.0);
  r.emg->layout = "2x8";
  AugmentOptions o;
  o.gain_field_sd = 0.3;
  const auto [n, l, aug, raw] = augment_all(dataset_of(r), o, 7);
  std::vector<double> log_gains;
  for (int k = 0; k < n; ++k) {
    double g[16];
    for (int c = 0; c < 16; ++c) {
      g[c] = aug.emg(c, l.first(k)) / raw.emg(c, l.first(k));
      ASSERT_GT(g[c], 0);
      for (int t = 1; t < 20; ++t) EXPECT_NEAR(aug.emg(c, l.first(k) + t) / raw.emg(c, l.first(k) + t), g[c], 1e-5 * g[c]);
    }
    double mean = 0, nyquist = 0;
    for (int j = 0; j < 8; ++j) {
      EXPECT_NEAR(g[8 + j], g[j], 1e-5 * g[j]) << "window " << k << ": the two rings differ at column " << j;
      mean += std::log(g[j]) / 8;
      nyquist += (j % 2 ? -1 : 1) * std::log(g[j]) / 8;
      log_gains.push_back(std::log(g[j]));
    }
    // Harmonics 1..3 only: no common gain (harmonic 0) and nothing at 4.
    EXPECT_NEAR(mean, 0.0, 1e-5) << "window " << k;
    EXPECT_NEAR(nyquist, 0.0, 1e-5) << "window " << k;
  }
  double sq = 0;
  for (double x : log_gains) sq += x * x / double(log_gains.size());
  EXPECT_NEAR(std::sqrt(sq), 0.3, 0.08) << n << " windows";

  r.emg->layout.clear();  // the field needs to know where the columns are
  const Dataset no_layout = dataset_of(r);
  Augmenter b(o, 7, 100.0);
  const auto wb = all_windows(no_layout.train);
  EXPECT_THROW(fill(b, wb, l), InputError);
}

TEST(Augmentation, TheSameSeedDrawsTheSameWindowsAnotherSeedOthers) {
  io::Recording r = active_channel_recording(kSegments, kNames, 8, 100.0, 3);
  r.emg->layout = "1x8";
  const Dataset d = dataset_of(r);
  const auto w = all_windows(d.train);
  const auto l = nn::train::BatchLayout::make(16, 20, 2);
  AugmentOptions o;
  o.gain_sd = 0.2;
  o.noise_snr_db = 20;
  o.shift_s = 0.03;
  o.electrode_shift = 0.5;
  o.gain_field_sd = 0.2;
  Augmenter a(o, 9, 100.0), b(o, 9, 100.0), c(o, 10, 100.0);
  EXPECT_EQ(fill(a, w, l).emg, fill(b, w, l).emg);
  EXPECT_EQ(fill(a, w, l, 16).emg, fill(b, w, l, 16).emg);  // and the next batch too
  EXPECT_NE(fill(a, w, l).emg, fill(c, w, l).emg);
}

TEST(Augmentation, TrainingWithItIsDeterministicForASeedAndChangesTheNetwork) {
  io::Recording r = active_channel_recording(kSegments, kNames, 8, 100.0, 4);
  r.emg->layout = "1x8";
  const Dataset d = dataset_of(r, 0.2);
  models::AdfConfig c;
  c.emg_channels = 8;
  c.classes = kNames;
  c.kernel = 3;
  c.fe_blocks = 1;
  c.hidden = 16;
  c.fusion = models::AdfFusion::emg_only;
  auto run = [&](const AugmentOptions& aug) {
    AdfNetTrain<float> net(c, 3);
    AdfTrainOptions o;
    o.optimiser.epochs = 2;
    o.optimiser.batch = 16;
    o.augment = aug;
    ThreadPool pool(2);
    train_adf(net, d, o, pool, 4);
    std::vector<float> v;
    for (const auto& e : net.state_dict().entries())
      if (e.tensor) v.insert(v.end(), e.tensor->value.data(), e.tensor->value.data() + e.tensor->value.size());
    return v;
  };
  AugmentOptions all;
  all.gain_sd = 0.2;
  all.noise_snr_db = 20;
  all.shift_s = 0.03;
  all.electrode_shift = 0.5;
  const auto a = run(all), b = run(all), off = run({}), off_again = run({});
  EXPECT_EQ(a, b);
  EXPECT_NE(a, off);
  EXPECT_EQ(off, off_again);
  io::Recording no_layout = r;
  no_layout.emg->layout.clear();
  const Dataset bad = dataset_of(no_layout, 0.2);
  AdfNetTrain<float> net(c, 3);
  AdfTrainOptions o;
  o.augment.electrode_shift = 1;
  EXPECT_THROW(train_adf(net, bad, o, serial_pool(), 1), InputError);
}

}  // namespace
}  // namespace midhmi::train
