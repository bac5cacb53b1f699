// The armband stream parser: resynchronisation with exact counters, and
// loss, duplicate and reorder accounting over interleaved streams.
#include <gtest/gtest.h>

#include <random>
#include <utility>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/armband_parser.hpp"
#include "stream_helpers.hpp"

namespace midhmi::drivers {
namespace {

using armband::Header;
using armband::SampleFormat;
using armband::StreamKind;
using test::append;
using test::Bytes;
using test::hex;

// 4 samples x 2 channels of int16 at 1 kHz: 16-byte payload, 56-byte frame.
Bytes frame(std::uint16_t stream, std::uint32_t seq) {
  Header h;
  h.kind = stream == 1 ? StreamKind::emg : StreamKind::force;
  h.stream_id = stream;
  h.sequence = seq;
  h.device_time_ns = std::uint64_t{seq} * 4'000'000;
  h.sample_period_ns = 1'000'000;
  h.samples = 4;
  h.channels = 2;
  h.format = SampleFormat::int16;
  h.scale = 0.5f;
  std::vector<double> v;
  for (int i = 0; i < 8; ++i) v.push_back(0.5 * (static_cast<int>(seq) * 8 + i));
  return armband::encode_frame(h, armband::pack_values(h.format, h.scale, v));
}

struct Collect : armband::Parser::Sink {
  std::vector<std::pair<std::uint16_t, std::uint32_t>> got;  // stream, sequence
  std::vector<double> first_values;
  void on_frame(const armband::FrameView& f) override {
    got.emplace_back(f.header.stream_id, f.header.sequence);
    first_values.push_back(f.value(0, 0));
  }
};

using Result = test::Parsed<Collect, armband::ParserCounters>;

Result decode(const Bytes& s, std::size_t chunk = 0, armband::ParserOptions o = {}) {
  armband::Parser d(o);
  return test::parse_whole<Collect>(d, s, chunk);
}

TEST(ArmbandParser, ResynchronisesWithExactCounters) {
  std::mt19937 rng(2);
  Bytes s;
  std::uint64_t bad = 0, skipped = 0;
  const std::size_t n = frame(1, 0).size();
  ASSERT_EQ(n, 56u);
  append(s, frame(1, 0));
  append(s, test::junk(rng, 17, {'M'}));
  skipped += 17;
  append(s, frame(1, 1));
  append(s, armband::kMagic);  // a stray magic right before a frame
  ++bad, skipped += 4;
  append(s, frame(1, 2));
  append(s, test::flip(frame(1, 3), 40, 0));  // payload bit
  ++bad, skipped += n;
  append(s, test::flip(frame(1, 4), 24, 1));  // sample count 6: the CRC covers the header too
  ++bad, skipped += n;
  append(s, test::flip(frame(1, 5), n - 1, 7));  // CRC bit
  ++bad, skipped += n;
  append(s, test::flip(frame(1, 6), 4, 1));  // version
  ++bad, skipped += n;
  append(s, test::flip(frame(1, 7), 27, 7));  // 32770 channels: beyond the payload cap
  ++bad, skipped += n;
  append(s, test::prefix(frame(1, 8), 40));  // cut short
  ++bad, skipped += 40;
  append(s, frame(1, 9));
  append(s, test::prefix(frame(1, 10), 50));  // cut off by the end
  ++bad, skipped += 50;
  ASSERT_EQ(test::occurrences(s, armband::kMagic), 4u + 8u);
  for (const std::size_t chunk : {0, 1, 13, 57}) {
    armband::ParserOptions o;
    o.reorder_window = 1;
    const Result r = decode(s, chunk, o);
    EXPECT_EQ(r.out.got, (std::vector<std::pair<std::uint16_t, std::uint32_t>>{{1, 0}, {1, 1}, {1, 2}, {1, 9}})) << chunk;
    EXPECT_EQ(r.out.first_values, (std::vector<double>{0.0, 4.0, 8.0, 36.0})) << chunk;
    EXPECT_EQ(r.counters.frames_ok, 4u) << chunk;
    EXPECT_EQ(r.counters.frames_bad, bad) << chunk;
    EXPECT_EQ(r.counters.bytes_skipped, skipped) << chunk;
    EXPECT_EQ(r.counters.lost, 6u) << chunk;  // 3 to 8
    EXPECT_EQ(4 * n + r.counters.bytes_skipped, s.size());
  }
}

TEST(ArmbandParser, LossDuplicatesAndReorderingPerStream) {
  // Datagrams of two streams as UDP might deliver them (window 4).
  Bytes s;
  for (const auto& [stream, seq] : std::vector<std::pair<std::uint16_t, std::uint32_t>>{
           {1, 0}, {2, 10}, {1, 1}, {1, 3}, {2, 12}, {1, 2}, {2, 13}, {1, 2}, {1, 6}, {2, 14}, {1, 4}, {2, 15}, {1, 5}})
    append(s, frame(stream, seq));
  armband::ParserOptions o;
  o.reorder_window = 4;
  for (const std::size_t chunk : {0, 1, 100}) {
    const Result r = decode(s, chunk, o);
    EXPECT_EQ(r.out.got, (std::vector<std::pair<std::uint16_t, std::uint32_t>>{
                             {1, 0}, {2, 10}, {1, 1}, {1, 2}, {1, 3}, {1, 4}, {2, 12}, {2, 13}, {2, 14}, {2, 15}, {1, 5}, {1, 6}}))
        << chunk;
    EXPECT_EQ(r.counters.frames_ok, 13u);
    EXPECT_EQ(r.counters.delivered, 12u);
    EXPECT_EQ(r.counters.duplicates, 1u);  // stream 1's frame 2, twice
    EXPECT_EQ(r.counters.reordered, 3u);   // stream 1's 2, 4, 5
    EXPECT_EQ(r.counters.lost, 1u);        // stream 2's 11
    EXPECT_EQ(r.counters.late, 0u);
  }
  armband::Parser d(o);
  Collect c;
  d.feed(s, c);
  ReorderCounters one;
  one.delivered = 7, one.duplicates = 1, one.reordered = 3;
  EXPECT_EQ(d.stream_counters(1), one);
  ReorderCounters two;
  two.delivered = 5, two.lost = 1;
  EXPECT_EQ(d.stream_counters(2), two);
  EXPECT_EQ(d.stream_counters(9), ReorderCounters{});
}

TEST(ArmbandParser, FinishFlushesTheWindows) {
  Bytes s;
  for (const std::uint32_t seq : {0u, 2u, 3u}) append(s, frame(1, seq));
  armband::Parser d;
  Collect c;
  d.feed(s, c);
  EXPECT_EQ(c.got.size(), 1u);  // 2 and 3 wait for 1
  d.finish(c);
  EXPECT_EQ(c.got, (std::vector<std::pair<std::uint16_t, std::uint32_t>>{{1, 0}, {1, 2}, {1, 3}}));
  EXPECT_EQ(d.counters().lost, 1u);
}

TEST(ArmbandParser, StreamsBeyondTheLimitAreDroppedAndCounted) {
  Bytes s;
  for (std::uint32_t k = 0; k < 3; ++k) {
    append(s, frame(1, k));
    append(s, frame(2, k));
  }
  armband::ParserOptions o;
  o.max_streams = 1;
  const Result r = decode(s, 0, o);
  EXPECT_EQ(r.counters.delivered, 3u);
  EXPECT_EQ(r.counters.streams_dropped, 3u);
  EXPECT_EQ(r.counters.frames_ok, 6u);
}

TEST(ArmbandParser, RejectsBadOptions) {
  armband::ParserOptions o;
  o.reorder_window = 0;
  EXPECT_THROW(armband::Parser{o}, ConfigError);
  o = {};
  o.max_streams = 0;
  EXPECT_THROW(armband::Parser{o}, ConfigError);
  o = {};
  o.restart_gap = 4;
  EXPECT_THROW(armband::Parser{o}, ConfigError);
}

}  // namespace
}  // namespace midhmi::drivers
