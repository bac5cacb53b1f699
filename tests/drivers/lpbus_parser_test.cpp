// The streaming LP-BUS parser on clean and corrupted streams: every good
// frame survives, every bad one is counted, chunking changes nothing.
#include <gtest/gtest.h>

#include <random>

#include "midhmi/drivers/lpbus.hpp"
#include "stream_helpers.hpp"

namespace midhmi::drivers {
namespace {

using lpbus::Config;
using lpbus::Field;
using test::append;
using test::Bytes;
using test::hex;

const Config kConfig = Config::make({Field::gyro, Field::acc, Field::quaternion}, 100, false);  // 44-byte payload, 4 ticks per frame

struct Collect : lpbus::Parser::Sink {
  std::vector<lpbus::Sample> samples;
  std::vector<std::uint16_t> commands;
  void on_frame(const lpbus::Frame& f) override { commands.push_back(f.command); }
  void on_sample(const lpbus::Sample& s) override { samples.push_back(s); }
  std::vector<std::uint32_t> ticks() const {
    std::vector<std::uint32_t> t;
    for (const auto& s : samples) t.push_back(s.timestamp_ticks);
    return t;
  }
};

// A data frame at `ticks` whose values depend on k, with no 0x3A byte but
// its start, so that a test knows every candidate start in its stream.
Bytes good_frame(std::uint32_t ticks, int k, const Config& config = kConfig) {
  for (int tweak = 0;; ++tweak) {
    lpbus::Sample s;
    s.timestamp_ticks = ticks;
    for (const auto& f : lpbus::kFields) {
      for (unsigned c = 0; c < f.components; ++c)
        s.get(f.field)[c] = (0.25 * ((k + tweak + static_cast<int>(c)) % 9) - 1.0) * f.to_si;
    }
    Bytes frame = lpbus::encode_frame(1, 9, lpbus::encode_data(s, config));
    if (test::occurrences(frame, lpbus::kStart, 1) == 0) return frame;
  }
}

using Result = test::Parsed<Collect, lpbus::ParserCounters>;

Result parse(const Bytes& stream, std::size_t chunk = 0, std::mt19937* rng = nullptr, lpbus::ParserOptions o = {kConfig}) {
  lpbus::Parser p(o);
  return test::parse_whole<Collect>(p, stream, chunk, rng);
}

TEST(LpbusParser, CleanStream) {
  Bytes s;
  for (int k = 0; k < 5; ++k) append(s, good_frame(4 * k, k));
  const Result r = parse(s);
  EXPECT_EQ(r.out.ticks(), (std::vector<std::uint32_t>{0, 4, 8, 12, 16}));
  EXPECT_EQ(r.counters.frames_ok, 5u);
  EXPECT_EQ(r.counters.frames_bad, 0u);
  EXPECT_EQ(r.counters.bytes_skipped, 0u);
  EXPECT_EQ(r.counters.data_frames, 5u);
  EXPECT_EQ(r.counters.frames_lost, 0u);
  // Values survive: frame 3's gyro x is 0.25 * (3 % 9) - 1.
  EXPECT_DOUBLE_EQ(r.out.samples[3].get(Field::gyro)[0], -0.25);
  EXPECT_DOUBLE_EQ(r.out.samples[3].get(Field::acc)[1], (0.25 * 4 - 1.0) * 9.80665);
}

TEST(LpbusParser, ResynchronisesLosingNoGoodFrameAndCountingEveryBadOne) {
  std::mt19937 rng(7);
  std::vector<Bytes> f;
  for (int k = 0; k < 14; ++k) f.push_back(good_frame(4 * k, k));
  const std::size_t n = f[0].size();  // 55 bytes each
  ASSERT_EQ(n, 55u);
  Bytes s;
  std::uint64_t bad = 0, skipped = 0;
  append(s, f[0]);
  append(s, test::junk(rng, 13, {lpbus::kStart}));  // junk between frames: skipped, not bad
  skipped += 13;
  append(s, f[1]);
  s.push_back(lpbus::kStart);  // a stray start byte right before a good frame
  ++bad, ++skipped;
  append(s, f[2]);
  append(s, std::span(f[3]).first(20));  // a frame cut short, then a good one
  ++bad, skipped += 20;
  append(s, f[4]);
  append(s, test::flip(f[5], 20, 2));  // a bit flip in the payload
  ++bad, skipped += n;
  append(s, f[6]);
  append(s, test::flip(f[7], n - 4, 0));  // in the checksum
  ++bad, skipped += n;
  append(s, test::flip(f[8], 5, 0));  // in the length: 45, the candidate spans into the next frame
  ++bad, skipped += n;
  append(s, f[9]);
  append(s, test::flip(f[10], 6, 7));  // in the length's high byte: 32812, beyond the cap
  ++bad, skipped += n;
  append(s, test::flip(f[11], n - 2, 0));  // in the end bytes
  ++bad, skipped += n;
  append(s, hex("3A 00 00 00 00 10 00"));  // a false start announcing a plausible 16 bytes
  ++bad, skipped += 7;
  append(s, f[12]);
  append(s, std::span(f[13]).first(30));  // cut off by the end of the stream
  ++bad, skipped += 30;

  // The only start bytes are those of the 7 good frames and the 9 bad
  // candidates (the flips made none), so the counts below are exact.
  ASSERT_EQ(test::occurrences(s, lpbus::kStart), 7u + 9u);
  const std::vector<std::uint32_t> want{0, 4, 8, 16, 24, 36, 48};
  std::mt19937 chunks(11);
  for (const std::size_t chunk : {0, 1, 3, 64, 1000}) {
    const Result r = parse(s, chunk, chunk == 64 ? &chunks : nullptr);
    EXPECT_EQ(r.out.ticks(), want) << "chunk " << chunk;
    EXPECT_EQ(r.counters.frames_ok, want.size()) << "chunk " << chunk;
    EXPECT_EQ(r.counters.frames_bad, bad) << "chunk " << chunk;
    EXPECT_EQ(r.counters.bytes_skipped, skipped) << "chunk " << chunk;
    // Frames 3, 5, 7, 8, 10 and 11 are missing from the timestamps.
    EXPECT_EQ(r.counters.frames_lost, 6u) << "chunk " << chunk;
    EXPECT_EQ(want.size() * n + r.counters.bytes_skipped, s.size());
  }
}

TEST(LpbusParser, JunkWithStartBytesLosesNoFrame) {
  // Random junk of any value, start bytes included, between 300 frames.
  std::mt19937 rng(3);
  Bytes s;
  std::vector<std::uint32_t> want;
  for (int k = 0; k < 300; ++k) {
    append(s, test::junk(rng, std::uniform_int_distribution<std::size_t>(0, 40)(rng)));
    if (k % 5 == 0) s.push_back(lpbus::kStart);
    append(s, good_frame(4 * k, k));
    want.push_back(4 * k);
  }
  const Result whole = parse(s);
  EXPECT_EQ(whole.out.ticks(), want);
  EXPECT_EQ(whole.counters.frames_ok, 300u);
  EXPECT_GE(whole.counters.frames_bad, 60u);
  EXPECT_EQ(300 * 55 + whole.counters.bytes_skipped, s.size());
  const Result bytewise = parse(s, 1);
  EXPECT_EQ(bytewise.out.ticks(), want);
  EXPECT_EQ(bytewise.counters.frames_bad, whole.counters.frames_bad);
  EXPECT_EQ(bytewise.counters.bytes_skipped, whole.counters.bytes_skipped);
}

TEST(LpbusParser, ChunkingGivesIdenticalSamples) {
  std::mt19937 rng(5);
  Bytes s;
  for (int k = 0; k < 40; ++k) {
    append(s, test::junk(rng, k % 7));
    append(s, good_frame(4 * k, k));
  }
  const Result whole = parse(s);
  for (const std::size_t chunk : {1, 2, 7, 54, 55, 56}) {
    const Result r = parse(s, chunk);
    ASSERT_EQ(r.out.samples.size(), whole.out.samples.size());
    for (std::size_t i = 0; i < r.out.samples.size(); ++i) EXPECT_EQ(r.out.samples[i].values, whole.out.samples[i].values);
    EXPECT_EQ(static_cast<const FrameCounters&>(r.counters), static_cast<const FrameCounters&>(whole.counters));
  }
}

TEST(LpbusParser, LostFramesFromTimestampGaps) {
  // 100 Hz: 4 ticks per frame. 0, 4, 8, 20 (2 lost), 20 again (an anomaly),
  // 21 (a gap of 0.25 frames: none lost), 33 (gap 12 = 3 frames: 2 lost).
  Bytes s;
  int k = 0;
  for (const std::uint32_t t : {0u, 4u, 8u, 20u, 20u, 21u, 33u}) append(s, good_frame(t, k++));
  const Result r = parse(s);
  EXPECT_EQ(r.counters.frames_lost, 4u);
  EXPECT_EQ(r.counters.timestamp_anomalies, 1u);
  // At 400 Hz (1 tick per frame) the same gaps mean more loss.
  lpbus::ParserOptions o;
  o.config = Config(kConfig.register_value() | 6);
  EXPECT_EQ(parse(s, 0, nullptr, o).counters.frames_lost, 3u + 3u + 11u + 0u + 11u);
}

TEST(LpbusParser, AdoptsTheConfigurationOfAGetConfigReply) {
  Bytes s;
  append(s, good_frame(0, 0));  // before the reply: undecoded
  Bytes reg(4);
  for (int i = 0; i < 4; ++i) reg[i] = static_cast<std::uint8_t>(kConfig.register_value() >> (8 * i));
  append(s, lpbus::encode_frame(1, 4, reg));
  append(s, good_frame(4, 1));
  append(s, lpbus::encode_frame(1, 0, {}));  // an ACK
  const Result r = parse(s, 0, nullptr, lpbus::ParserOptions{});
  EXPECT_EQ(r.out.ticks(), (std::vector<std::uint32_t>{4}));
  EXPECT_EQ(r.out.commands, (std::vector<std::uint16_t>{9, 4, 9, 0}));
  EXPECT_EQ(r.counters.frames_ok, 4u);
  EXPECT_EQ(r.counters.data_frames, 2u);
  EXPECT_EQ(r.counters.data_undecoded, 1u);
  lpbus::ParserOptions ignore;
  ignore.follow_config_replies = false;
  EXPECT_EQ(parse(s, 0, nullptr, ignore).counters.data_undecoded, 2u);
}

TEST(LpbusParser, DataFrameOfTheWrongSizeIsUndecoded) {
  Bytes s = good_frame(0, 0, Config::make({Field::gyro}, 100, false));
  append(s, good_frame(4, 1));
  const Result r = parse(s);
  EXPECT_EQ(r.counters.frames_ok, 2u);
  EXPECT_EQ(r.counters.data_undecoded, 1u);
  EXPECT_EQ(r.out.ticks(), (std::vector<std::uint32_t>{4}));
}

TEST(LpbusParser, LengthCap) {
  const Bytes big = lpbus::encode_frame(1, 91, Bytes(600, 0x11));
  EXPECT_EQ(parse(big).counters.frames_ok, 0u);
  EXPECT_EQ(parse(big).counters.frames_bad, 1u);
  lpbus::ParserOptions o{kConfig};
  o.max_payload = 1024;
  EXPECT_EQ(parse(big, 0, nullptr, o).counters.frames_ok, 1u);
}

}  // namespace
}  // namespace midhmi::drivers
