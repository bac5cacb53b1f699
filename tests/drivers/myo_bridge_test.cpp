// The MYO bridge framing: byte-exact frames, resynchronisation with exact
// counters, sequence gaps.
#include <gtest/gtest.h>

#include <random>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/crc32c.hpp"
#include "midhmi/drivers/myo_bridge.hpp"
#include "stream_helpers.hpp"

namespace midhmi::drivers {
namespace {

using myo::BridgeKind;
using test::append;
using test::Bytes;
using test::hex;

const Bytes kEmg = hex("00 01 7F 80 FF FE 10 F0 05 06 07 08 09 0A 0B 0C");
const Bytes kImu = hex("00 40 00 00 00 00 00 C0 00 00 00 F8 00 08 A0 05 00 00 F0 FF");

TEST(MyoBridge, FrameLayoutByteExact) {
  const Bytes f = myo::encode_bridge_frame(BridgeKind::emg, 5, 123456, kEmg);
  ASSERT_EQ(f.size(), 40u);
  const Bytes header = hex(
      "4D 59 4F 42"               // "MYOB"
      " 01 01 10 00"              // version 1, kind EMG, length 16
      " 05 00 00 00"              // sequence 5
      " 40 E2 01 00 00 00 00 00"); // host time 123456 us
  EXPECT_EQ(Bytes(f.begin(), f.begin() + 20), header);
  EXPECT_EQ(Bytes(f.begin() + 20, f.begin() + 36), kEmg);
  EXPECT_EQ(load_u32(f.data() + 36), crc32c(std::span(f).first(36)));
  const Bytes g = myo::encode_bridge_frame(BridgeKind::imu, 0xFFFFFFFF, 0, kImu);
  EXPECT_EQ(Bytes(g.begin(), g.begin() + 12), hex("4D 59 4F 42 01 02 14 00 FF FF FF FF"));
  EXPECT_THROW(myo::encode_bridge_frame(BridgeKind::imu, 0, 0, kEmg), ConfigError);
  EXPECT_THROW(myo::encode_bridge_frame(static_cast<BridgeKind>(3), 0, 0, kEmg), ConfigError);
}

struct Collect : myo::BridgeParser::Sink {
  std::vector<std::uint32_t> emg_seq, imu_seq;
  std::vector<myo::EmgPayload> emg;
  std::vector<myo::ImuSample> imu;
  std::vector<std::uint64_t> times;
  void on_emg(const myo::BridgeFrame& f, const myo::EmgPayload& e) override {
    emg_seq.push_back(f.sequence);
    emg.push_back(e);
    times.push_back(f.host_time_us);
  }
  void on_imu(const myo::BridgeFrame& f, const myo::ImuSample& s) override {
    imu_seq.push_back(f.sequence);
    imu.push_back(s);
    times.push_back(f.host_time_us);
  }
};

using Result = test::Parsed<Collect, myo::BridgeCounters>;

Result parse(const Bytes& s, std::size_t chunk = 0) {
  myo::BridgeParser p;
  return test::parse_whole<Collect>(p, s, chunk);
}

TEST(MyoBridge, DecodesBothKinds) {
  Bytes s = myo::encode_bridge_frame(BridgeKind::emg, 0, 1000, kEmg);
  append(s, myo::encode_bridge_frame(BridgeKind::imu, 0, 1500, kImu));
  const Result r = parse(s);
  ASSERT_EQ(r.out.emg.size(), 1u);
  ASSERT_EQ(r.out.imu.size(), 1u);
  EXPECT_EQ(r.out.emg[0].samples[0][2], 127);
  EXPECT_DOUBLE_EQ(r.out.imu[0].acc[2], 9.80665);
  EXPECT_EQ(r.out.times, (std::vector<std::uint64_t>{1000, 1500}));
  EXPECT_EQ(r.counters.frames_ok, 2u);
}

TEST(MyoBridge, ResynchronisesWithExactCounters) {
  std::mt19937 rng(1);
  const auto emg = [&](std::uint32_t seq) { return myo::encode_bridge_frame(BridgeKind::emg, seq, seq * 5000, kEmg); };
  const auto imu = [&](std::uint32_t seq) { return myo::encode_bridge_frame(BridgeKind::imu, seq, seq * 20000, kImu); };
  Bytes s;
  std::uint64_t bad = 0, skipped = 0;
  append(s, emg(0));
  append(s, test::junk(rng, 9, {'M'}));  // junk without the magic's first byte
  skipped += 9;
  append(s, imu(0));
  append(s, hex("4D 59 4F 42"));  // a stray magic: its header is impossible
  ++bad, skipped += 4;
  append(s, emg(1));
  append(s, test::flip(emg(2), 25, 3));  // payload bit flip: CRC fails
  ++bad, skipped += 40;
  append(s, test::flip(imu(1), 4, 1));  // version 3
  ++bad, skipped += 44;
  append(s, test::flip(imu(2), 6, 0));  // length 21 for an IMU frame
  ++bad, skipped += 44;
  append(s, test::prefix(emg(3), 30));  // cut short
  ++bad, skipped += 30;
  append(s, emg(4));
  append(s, test::flip(emg(5), 38, 0));  // CRC bit flip
  ++bad, skipped += 40;
  append(s, imu(3));
  append(s, test::prefix(imu(4), 21));  // cut off by the end
  ++bad, skipped += 21;
  // 5 good frames and 7 bad candidates start with the magic; the flips made no other.
  ASSERT_EQ(test::occurrences(s, myo::kBridgeMagic), 12u);
  for (const std::size_t chunk : {0, 1, 5, 43}) {
    const Result r = parse(s, chunk);
    EXPECT_EQ(r.out.emg_seq, (std::vector<std::uint32_t>{0, 1, 4})) << chunk;
    EXPECT_EQ(r.out.imu_seq, (std::vector<std::uint32_t>{0, 3})) << chunk;
    EXPECT_EQ(r.counters.frames_ok, 5u) << chunk;
    EXPECT_EQ(r.counters.frames_bad, bad) << chunk;
    EXPECT_EQ(r.counters.bytes_skipped, skipped) << chunk;
    EXPECT_EQ(r.counters.emg_lost, 2u) << chunk;  // 2 and 3
    EXPECT_EQ(r.counters.imu_lost, 2u) << chunk;  // 1 and 2
    EXPECT_EQ(r.counters.out_of_order, 0u) << chunk;
  }
}

TEST(MyoBridge, SequenceWrapAndOutOfOrder) {
  Bytes s;
  for (const std::uint32_t seq : {0xFFFFFFFEu, 0xFFFFFFFFu, 0u, 2u, 1u, 3u})
    append(s, myo::encode_bridge_frame(BridgeKind::emg, seq, 0, kEmg));
  const Result r = parse(s);
  EXPECT_EQ(r.out.emg_seq.size(), 6u);  // delivered in arrival order
  EXPECT_EQ(r.counters.emg_lost, 1u);   // 1, seen missing when 2 came
  EXPECT_EQ(r.counters.out_of_order, 1u);
}

}  // namespace
}  // namespace midhmi::drivers
