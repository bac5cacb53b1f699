// The parsers allocate nothing once running: every buffer is sized at
// construction (or, for an armband stream's window, at its first frame).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "midhmi/drivers/armband_parser.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/drivers/myo_bridge.hpp"
#include "stream_helpers.hpp"

MIDHMI_DEFINE_ALLOCATION_COUNTER

namespace midhmi::drivers {
namespace {

using test::append;
using test::Bytes;
constexpr std::uint64_t kTestSession = 0x1122334455667788;  // one session for every frame a test signs

TEST(Realtime, LpbusParserAllocatesNothingPerFrame) {
  const auto config = lpbus::Config::make({lpbus::Field::gyro, lpbus::Field::acc, lpbus::Field::quaternion}, 400, true);
  Bytes s;
  for (std::uint32_t t = 0; t < 2000; ++t) {
    lpbus::Sample x;
    x.timestamp_ticks = t;
    append(s, lpbus::encode_frame(1, 9, lpbus::encode_data(x, config)));
    if (t % 10 == 0) s.push_back(lpbus::kStart);
  }
  lpbus::Parser p(lpbus::ParserOptions{config});
  std::size_t n = 0;
  const auto count = [&](const lpbus::Sample&) { ++n; };
  p.feed(std::span(s).first(100), count);
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "malloc is owned by the sanitizer in this build";
  midhmi::test::AllocationCounter a;
  for (std::size_t i = 100; i < s.size(); i += 7) p.feed(std::span(s).subspan(i, std::min<std::size_t>(7, s.size() - i)), count);
  p.finish(count);
  EXPECT_EQ(a.count(), 0);
  EXPECT_EQ(n, 2000u);
}

TEST(Realtime, MyoBridgeAllocatesNothingPerFrame) {
  Bytes s;
  const Bytes emg(16, 1), imu(20, 2);
  for (std::uint32_t k = 0; k < 1000; ++k) {
    append(s, myo::encode_bridge_frame(myo::BridgeKind::emg, k, k, emg));
    append(s, myo::encode_bridge_frame(myo::BridgeKind::imu, k, k, imu));
  }
  struct Count : myo::BridgeParser::Sink {
    std::size_t n = 0;
    void on_emg(const myo::BridgeFrame&, const myo::EmgPayload&) override { ++n; }
    void on_imu(const myo::BridgeFrame&, const myo::ImuSample&) override { ++n; }
  } c;
  myo::BridgeParser p;
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "malloc is owned by the sanitizer in this build";
  midhmi::test::AllocationCounter a;
  for (std::size_t i = 0; i < s.size(); i += 13) p.feed(std::span(s).subspan(i, std::min<std::size_t>(13, s.size() - i)), c);
  EXPECT_EQ(a.count(), 0);
  EXPECT_EQ(c.n, 2000u);
}

TEST(Realtime, ArmbandParserAllocatesNothingAfterAStreamsFirstFrame) {
  std::vector<Bytes> frames;
  for (std::uint32_t k = 0; k < 500; ++k) {
    armband::Header h;
    h.sequence = k;
    h.samples = 32;
    h.channels = 64;
    h.format = armband::SampleFormat::int16;
    frames.push_back(armband::encode_frame(h, Bytes(h.payload_size(), 0)));
  }
  Bytes s;
  for (std::uint32_t k = 1; k + 1 < 500; k += 2) append(s, frames[k + 1]), append(s, frames[k]);  // swapped pairs
  armband::Parser d;
  std::size_t n = 0;
  const auto count = [&](const armband::FrameView&) { ++n; };
  d.feed(frames[0], count);
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "malloc is owned by the sanitizer in this build";
  midhmi::test::AllocationCounter a;
  d.feed(s, count);
  d.finish(count);
  EXPECT_EQ(a.count(), 0);
  EXPECT_EQ(n, 499u);
  EXPECT_EQ(d.counters().reordered, 249u);
}

TEST(Realtime, AuthVerifierAllocatesNothingPerFrame) {
  const LinkKey key(Bytes(32, 7));
  auth::Signer signer(key, auth::links::emg, auth::Content::armband, kTestSession, auth::Counting::sequence, 1);
  armband::Header h;
  h.samples = 8;
  h.channels = 64;
  h.format = armband::SampleFormat::float32;
  const Bytes frame = armband::encode_frame(h, Bytes(h.payload_size(), 0));
  Bytes s;
  std::vector<Bytes> datagrams;
  for (int k = 0; k < 500; ++k) {
    datagrams.push_back(signer.sign(frame));
    append(s, datagrams.back());
    if (k % 50 == 0) append(s, frame);  // a plain frame: counted, not passed on
    if (k % 70 == 0) append(s, datagrams.back());  // a replay
  }
  auth::Verifier stream(key, auth::VerifierOptions{.link = auth::links::emg}), udp(key, auth::VerifierOptions{.link = auth::links::emg, .replay_window = 64});
  std::size_t n = 0;
  const auto count = [&](const auth::VerifiedFrame&) { ++n; };
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "malloc is owned by the sanitizer in this build";
  midhmi::test::AllocationCounter a;
  for (std::size_t i = 0; i < s.size(); i += 1000) stream.feed(std::span(s).subspan(i, std::min<std::size_t>(1000, s.size() - i)), count);
  stream.finish(count);
  for (const auto& d : datagrams) udp.feed_datagram(d, count);
  udp.feed_datagram(frame, count);
  EXPECT_EQ(a.count(), 0);
  EXPECT_EQ(n, 1000u);
  EXPECT_EQ(stream.counters().unauthenticated, 10u);
  EXPECT_EQ(stream.counters().replayed, 8u);
  EXPECT_EQ(udp.counters().unauthenticated, 1u);
}

}  // namespace
}  // namespace midhmi::drivers
