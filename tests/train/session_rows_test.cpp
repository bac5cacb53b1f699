// Sessions spilled to a scratch file: the rows read back are the rows in
// memory, the range fitted from the file is signal::fit_emg_range's to the
// bit (quantiles included), and a dataset built with a scratch file gives
// the very batches of one built in memory.
#include "midhmi/train/session_rows.hpp"

#include <gtest/gtest.h>

#include "midhmi/core/random.hpp"
#include "midhmi/signal/aligned_session.hpp"
#include "midhmi/train/augmentation.hpp"
#include "midhmi/train/dataset.hpp"
#include "midhmi/train/session_range.hpp"
#include "midhmi_test.hpp"
#include "synthetic_recordings.hpp"

namespace midhmi::train {
namespace {

using synthetic::kNames;
using synthetic::kSegments;

TEST(ScratchFile, ReadsBackWhatWasWrittenAndLeavesNoFileBehind) {
  test::TempDir dir("scratch");
  ScratchFile f(dir.path());
  const std::vector<float> a{1, 2, 3}, b{4, 5};
  EXPECT_EQ(f.append(a.data(), a.size()), 0u);
  EXPECT_EQ(f.append(b.data(), b.size()), 12u);
  const float nine = 9;
  f.write(4, &nine, 1);
  std::vector<float> got(5);
  f.read(0, got.data(), got.size());
  EXPECT_EQ(got, (std::vector<float>{1, 9, 3, 4, 5}));
  EXPECT_EQ(f.size(), 20u);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "unlinked from the start";
  EXPECT_THROW(f.read(16, got.data(), 2), Error) << "past the end";
  EXPECT_THROW(ScratchFile(dir.path() / "missing"), Error);
}

// An aligned session of random sEMG with ties, a gap and a wrist stream.
signal::AlignedSession random_session(unsigned seed, std::size_t n, int channels) {
  Rng rng(seed);
  signal::AlignedSession s;
  s.session = "s" + std::to_string(seed);
  s.rate_hz = 1000;
  s.t.resize(n);
  s.emg.resize(Eigen::Index(n), channels);
  s.wrist.resize(Eigen::Index(n), 4);
  for (std::size_t k = 0; k < n; ++k) {
    s.t[k] = double(k) / 1000;
    for (int c = 0; c < channels; ++c)  // a few repeated values, negatives, zeros
      s.emg(Eigen::Index(k), c) = k % 7 == 0 ? float(c) : float(std::round(rng.normal() * 40.0 * (c + 1)) / 4.0);
    s.wrist.row(Eigen::Index(k)) << float(rng.normal()), 0.5f, -0.5f, float(k);
    s.gesture.push_back(int(k / 100) % 3 - (k % 250 == 0 ? 1 : 0));
    s.valid.push_back(k % 97 < 90 ? 1 : 0);
  }
  return s;
}

TEST(SessionRows, TheScratchFileHoldsTheRowsOfMemory) {
  test::TempDir dir("scratch-rows");
  auto file = std::make_shared<ScratchFile>(dir.path());
  const auto a = random_session(1, 5000, 5), b = random_session(2, 3000, 5);
  const SpilledRows ra = spill_rows(a, file), rb = spill_rows(b, file);
  EXPECT_EQ(rb.offset, 5000u * 11 * sizeof(float));
  io::Rows<float> mem, disk;
  for (auto [s, r] : {std::pair{&a, &ra}, std::pair{&b, &rb}}) {
    for (std::size_t first : {std::size_t(0), std::size_t(1234), s->size() - 77}) {
      copy_rows(*s, first, 77, mem);
      read_rows(*r, first, 77, disk);
      ASSERT_EQ(mem.cols(), 11);
      EXPECT_TRUE(mem == disk) << "rows from " << first;
    }
  }
  copy_rows(a, 700, 1, mem);
  EXPECT_EQ(mem(0, 2), a.emg(700, 2));
  EXPECT_EQ(mem(0, 5 + 3), a.wrist(700, 3));
  EXPECT_EQ(mem(0, 5 + 4), float(a.gesture[700]));
  EXPECT_EQ(mem(0, 5 + 5), float(a.valid[700]));
  EXPECT_THROW(read_rows(ra, 4990, 11, disk), Error);
}

TEST(SessionRange, FromTheScratchFileItIsTheRangeOfMemoryToTheBit) {
  test::TempDir dir("scratch-range");
  auto file = std::make_shared<ScratchFile>(dir.path());
  std::vector<signal::AlignedSession> aligned{random_session(3, 4000, 6), random_session(4, 2500, 6), random_session(5, 9, 6)};
  std::vector<SessionData> in_memory(3), spilled(3);
  std::vector<const SessionData*> m, d;
  for (std::size_t i = 0; i < 3; ++i) {
    in_memory[i].aligned = std::make_shared<const signal::AlignedSession>(aligned[i]);
    spilled[i].aligned = in_memory[i].aligned;
    spilled[i].spilled = std::make_shared<const SpilledRows>(spill_rows(aligned[i], file));
    m.push_back(&in_memory[i]);
    d.push_back(&spilled[i]);
  }
  for (auto [lo, hi] : {std::pair{0.0, 1.0}, std::pair{0.001, 0.999}, std::pair{0.25, 0.5}, std::pair{0.0, 0.9}, std::pair{0.3, 1.0}}) {
    for (std::size_t skip : {std::size_t(0), std::size_t(100)}) {
      const signal::EmgRangeOptions o{lo, hi, skip};
      const signal::EmgRange want = fit_session_range(m, o), got = fit_session_range(d, o);
      for (int c = 0; c < 6; ++c) {
        EXPECT_EQ(got.min[c], want.min[c]) << lo << " channel " << c << " skip " << skip;
        EXPECT_EQ(got.max[c], want.max[c]) << hi << " channel " << c << " skip " << skip;
      }
    }
  }
  EXPECT_THROW(fit_session_range(d, {0.5, 0.5, 0}), ConfigError);
}

TEST(SessionRows, ADatasetWithAScratchFileGivesTheBatchesOfMemory) {
  test::TempDir dir("scratch-dataset");
  const io::Recording r1 = synthetic::ramp_recording(kSegments, kNames, 3, 200.0, 1.0, "s1");
  const io::Recording r2 = synthetic::ramp_recording(kSegments, kNames, 3, 200.0, 2.5, "s2");
  DatasetOptions o;
  o.align.need_wrist = false;
  o.timing = {0.2, 0.1};
  o.per_recording_range = true;
  o.range = {0.01, 0.99, 0};
  const Dataset mem = build_dataset({&r1, &r2}, {}, {}, {"a.h5", "b.h5"}, o, 0.2);
  o.scratch = std::make_shared<ScratchFile>(dir.path());
  const Dataset disk = build_dataset({&r1, &r2}, {}, {}, {"a.h5", "b.h5"}, o, 0.2);
  ASSERT_EQ(disk.train.size(), 2u);
  EXPECT_EQ(disk.train[0].aligned->emg.rows(), 0) << "nothing per sample in memory";
  EXPECT_EQ(disk.train[0].aligned->channels(), 3);
  EXPECT_EQ(session_samples(disk.train[0]), session_samples(mem.train[0]));
  EXPECT_TRUE(mem.range.min == disk.range.min && mem.range.max == disk.range.max);
  for (auto [a, b] : {std::pair{&mem.train, &disk.train}, std::pair{&mem.validation, &disk.validation}}) {
    const auto wa = all_windows(*a), wb = all_windows(*b);
    ASSERT_EQ(wa.size(), wb.size());
    ASSERT_GT(wa.size(), 20u);
    const auto l = nn::train::BatchLayout::make(int(wa.size()), mem.samples.length, 2);
    nn::Mat<float> ea, qa, eb, qb;
    fill_batch(wa, 0, wa.size(), l, ea, qa);
    fill_batch(wb, 0, wb.size(), l, eb, qb);
    EXPECT_TRUE(ea == eb && qa == qb);
    AugmentOptions ao;
    ao.gain_sd = 0.2;
    ao.shift_s = 0.05;
    ao.noise_snr_db = 20;
    Augmenter ma(ao, 7, mem.rate_hz), mb(ao, 7, disk.rate_hz);
    ma.fill_batch(wa, 0, wa.size(), l, ea, qa);
    mb.fill_batch(wb, 0, wb.size(), l, eb, qb);
    EXPECT_TRUE(ea == eb && qa == qb) << "augmented, shifts included";
  }
}

}  // namespace
}  // namespace midhmi::train

namespace midhmi::train {
namespace {

TEST(ScratchAdvised, WhenThreeTimesTheRecordingsExceedHalfTheMemory) {
  constexpr std::uintmax_t GB = 1000000000;
  EXPECT_TRUE(scratch_advised(7200 * GB / 1000, 23 * GB));   // sixty people's 7.2 GB on 23 GB: 18.4 GB in memory
  EXPECT_FALSE(scratch_advised(1450 * GB / 1000, 23 * GB));  // ten people's 1.45 GB: 3 GB in memory
  EXPECT_FALSE(scratch_advised(4 * GB, 24 * GB));            // exactly a sixth: still in memory
  EXPECT_TRUE(scratch_advised(4 * GB + 1, 24 * GB));
  EXPECT_FALSE(scratch_advised(100 * GB, 0));                // memory unknown: as asked (in memory)
  EXPECT_GT(physical_memory_bytes(), 0u);
}

}  // namespace
}  // namespace midhmi::train
