// Live streams in process: a reader over a file or a TCP link, with bad
// bytes mid-stream, a reconnecting sender, both clocks; and a whole live
// session over files against offline decoding.
#include "midhmi/online/stream_reader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/drivers/recorded_frames.hpp"
#include "midhmi/online/live_input.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/online/session.hpp"
#include "cli_loopback.hpp"
#include "frame_shift.hpp"
#include "midhmi_test.hpp"
#include "small_session.hpp"

namespace midhmi::online {
namespace {

const std::filesystem::path kModel = test::fixtures_dir() / "model_small.safetensors";

std::vector<std::uint8_t> frames_of(std::unique_ptr<drivers::FrameGenerator> g) {
  std::vector<std::uint8_t> bytes;
  drivers::RecordedFrame f;
  while (!g->done()) {
    g->next(f);
    bytes.insert(bytes.end(), f.bytes.begin(), f.bytes.end());
  }
  return bytes;
}

void write_bytes(const std::filesystem::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

ReaderConfig emg_config(bool device_clock) {
  ReaderConfig c;
  c.emg_channels = 8;
  c.emg_rate_hz = 2000;
  c.device_clock = device_clock;
  return c;
}

// Reads a stream until it has ended (or, given `done`, until it says
// enough), taking every sample row; the counters as of the end.
struct Drained {
  std::vector<EmgSample> samples;
  ReaderCounters counters;
};
Drained drain(LiveInput& in, Inbox& inbox, const std::function<bool(const Drained&)>& done = {}) {
  Drained d;
  for (int k = 0; k < 2000; ++k) {
    bool ended;
    {
      std::lock_guard lock(inbox.mutex);
      in.collect();
      ended = in.ended();
      d.counters = in.counters();
    }
    while (!in.empty()) {
      d.samples.push_back(in.front_emg());
      in.pop_front();
    }
    if (done ? done(d) : ended) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return d;
}

TEST(StreamReader, ReadsThroughBadBytesMidStreamAndCountsThem) {
  test::TempDir dir("online-reader");
  const io::Recording r = test::small_recording(0.2, 1);  // 400 samples, 50 frames of 8
  const std::vector<std::uint8_t> bytes = frames_of(drivers::emg_frames(*r.emg, 8, "emg"));
  const std::size_t frame = bytes.size() / 50, cut = 25 * frame;
  // 777 bytes of garbage after frame 25, then frame 25 cut in half, then the rest.
  std::vector<std::uint8_t> damaged(bytes.begin(), bytes.begin() + std::ptrdiff_t(cut));
  damaged.insert(damaged.end(), 777, 0xA5);
  damaged.insert(damaged.end(), bytes.begin() + std::ptrdiff_t(cut), bytes.begin() + std::ptrdiff_t(cut + frame / 2));
  damaged.insert(damaged.end(), bytes.begin() + std::ptrdiff_t(cut + frame), bytes.end());
  write_bytes(dir.path() / "emg.bin", damaged);

  Inbox inbox;
  ReaderConfig c = emg_config(true);
  c.max_gap_s = 0;  // no concealment: the lost frame stays a gap
  LiveInput in(StreamRole::emg, "file://" + (dir.path() / "emg.bin").string(), c, inbox);
  in.start();
  const Drained d = drain(in, inbox);
  in.stop();
  ASSERT_EQ(d.samples.size(), 392u) << "every sample but the 8 of the damaged frame";
  for (std::size_t i = 0; i < d.samples.size(); ++i) {
    const std::size_t k = i < 200 ? i : i + 8;  // the recording's sample
    ASSERT_EQ(d.samples[i].t, r.emg->t[k]) << "sample " << i;  // device clock: the device's own times
    for (int ch = 0; ch < 8; ++ch) ASSERT_EQ(d.samples[i].channels[ch], r.emg->data(Eigen::Index(k), ch));
  }
  EXPECT_EQ(d.counters.frames_ok, 49);
  EXPECT_GE(d.counters.bytes_skipped, 777);
  EXPECT_EQ(d.counters.lost, 1);
  EXPECT_EQ(d.counters.samples, 392);
}

TEST(StreamReader, OnTheHostClockTimesIncreaseAndFollowTheArrivals) {
  test::TempDir dir("online-reader-host");
  const io::Recording r = test::small_recording(0.5, 2);
  write_bytes(dir.path() / "emg.bin", frames_of(drivers::emg_frames(*r.emg, 8, "emg")));
  Inbox inbox;
  LiveInput in(StreamRole::emg, "file://" + (dir.path() / "emg.bin").string(), emg_config(false), inbox);
  const double before = inbox.now();
  in.start();
  const Drained d = drain(in, inbox);
  in.stop();
  ASSERT_EQ(d.samples.size(), 1000u);
  for (std::size_t i = 1; i < d.samples.size(); ++i) ASSERT_GT(d.samples[i].t, d.samples[i - 1].t) << "sample " << i;
  // A file arrives at once: the mapped times sit at its arrival, not at the device's 0 .. 0.5 s.
  EXPECT_GE(d.samples.back().arrival, before);
  EXPECT_NEAR(d.samples.back().t, d.samples.back().arrival, 0.5);
  EXPECT_GT(d.samples.front().t, before - 0.6);
}

TEST(StreamReader, ASenderThatReconnectsStartsAfreshAndLosesNothing) {
  const io::Recording first = test::small_recording(0.1, 3), second = test::small_recording(0.1, 4);
  const std::string url = "127.0.0.1:" + std::to_string(test::free_port());
  Inbox inbox;
  LiveInput in(StreamRole::emg, "tcp-listen://" + url, emg_config(true), inbox);
  in.start();
  Drained d;
  for (const io::Recording* r : {&first, &second}) {  // two connections, each from sequence 0 and time 0
    auto sink = transport::open_sink(transport::Endpoint::parse("tcp://" + url));
    const auto bytes = frames_of(drivers::emg_frames(*r->emg, 8, "emg"));
    for (int k = 0; k < 200; ++k) {  // until the reader has taken the link
      const long before = sink->dropped_bytes();
      sink->write(bytes);
      if (sink->dropped_bytes() == before) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const std::size_t want = d.samples.size() + 200;
    const Drained part = drain(in, inbox, [&](const Drained& x) { return d.samples.size() + x.samples.size() >= want; });
    d.samples.insert(d.samples.end(), part.samples.begin(), part.samples.end());
    d.counters = part.counters;
  }
  in.stop();
  ASSERT_EQ(d.samples.size(), 400u);
  // Device times restart with the second link: the reader's new parsers take them as they come.
  EXPECT_EQ(d.samples[199].t, first.emg->t[199]);
  EXPECT_EQ(d.samples[200].t, second.emg->t[0]);
  EXPECT_EQ(d.samples[200].channels[0], second.emg->data(0, 0));
  EXPECT_EQ(d.counters.reconnects, 1);
  EXPECT_EQ(d.counters.lost, 0);
}

// A byte stream never loses a sample to a full ring: its reader waits for
// room (here a ring of 64 for 400 samples, read at once from a file).
TEST(StreamReader, AByteStreamWaitsForRoomInAFullRingAndLosesNothing) {
  test::TempDir dir("online-reader-full");
  const io::Recording r = test::small_recording(0.2, 5);
  write_bytes(dir.path() / "emg.bin", frames_of(drivers::emg_frames(*r.emg, 8, "emg")));
  Inbox inbox;
  ReaderConfig c = emg_config(true);
  c.queue_samples = 64;
  LiveInput in(StreamRole::emg, "file://" + (dir.path() / "emg.bin").string(), c, inbox);
  in.start();
  const Drained d = drain(in, inbox);
  in.stop();
  ASSERT_EQ(d.samples.size(), 400u);
  for (std::size_t i = 0; i < d.samples.size(); ++i) {
    ASSERT_EQ(d.samples[i].t, r.emg->t[Eigen::Index(i)]) << "sample " << i;
    ASSERT_EQ(d.samples[i].channels[7], r.emg->data(Eigen::Index(i), 7)) << "sample " << i;
  }
  EXPECT_EQ(d.counters.overflow, 0);
}

// A datagram link cannot slow its sender: what does not fit the ring is
// dropped and counted, and every sample is either delivered or counted.
TEST(StreamReader, ADatagramLinkDropsWhatDoesNotFitAndCountsIt) {
  const io::Recording r = test::small_recording(0.2, 6);
  const int port = test::free_port(SOCK_DGRAM);
  Inbox inbox;
  ReaderConfig c = emg_config(true);
  c.queue_samples = 64;
  c.reorder_window = 1;  // nothing held back: every frame reaches the ring at once
  LiveInput in(StreamRole::emg, "udp://127.0.0.1:" + std::to_string(port), c, inbox);
  in.start();
  auto sink = transport::open_sink(transport::Endpoint::parse("udp://127.0.0.1:" + std::to_string(port)));
  drivers::RecordedFrame f;
  for (auto g = drivers::emg_frames(*r.emg, 8, "emg"); !g->done();) {
    g->next(f);
    sink->write(f.bytes);
  }
  ReaderCounters counters;
  for (int k = 0; k < 400 && counters.samples + counters.lost * 8 < 400; ++k) {  // nothing taken until the reader has it all
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::lock_guard lock(inbox.mutex);
    in.collect();
    counters = in.counters();
  }
  in.stop();
  const Drained d = drain(in, inbox, [](const Drained&) { return true; });
  EXPECT_EQ(d.samples.size(), 64u) << "the ring's capacity";
  EXPECT_EQ(d.counters.overflow, d.counters.samples - 64);
  EXPECT_GT(d.counters.overflow, 0);
  for (std::size_t i = 1; i < d.samples.size(); ++i) ASSERT_GT(d.samples[i].t, d.samples[i - 1].t) << "the oldest kept, in order";
}

// An IMU stream after the trip through LP-BUS frames and the driver's parser.
io::ImuStream as_lpbus_delivers(const io::ImuStream& s) {
  namespace lp = drivers::lpbus;
  lp::Parser parser;
  io::ImuStream out = s;
  std::size_t k = 0;
  parser.feed(frames_of(drivers::lpbus_frames(s, "imu")), [&](const lp::Sample& x) {
    out.t[k] = double(x.timestamp_ticks) / lp::kTicksPerSecond;
    for (int c = 0; c < 3; ++c) {
      out.acc(Eigen::Index(k), c) = x.get(lp::Field::acc)[std::size_t(c)];
      out.gyro(Eigen::Index(k), c) = x.get(lp::Field::gyro)[std::size_t(c)];
    }
    for (int c = 0; c < 4; ++c) out.quat(Eigen::Index(k), c) = x.get(lp::Field::quaternion)[std::size_t(c)];
    ++k;
  });
  EXPECT_EQ(k, s.size());
  return out;
}

// An IMU stream's samples arrive in the types the Decoder takes: the LP-BUS
// values exactly (as float32 carries them), the quaternion with them.
TEST(StreamReader, AnImuStreamDeliversItsMotionAndOrientation) {
  test::TempDir dir("online-reader-imu");
  const io::Recording r = test::small_recording(0.1, 7);
  write_bytes(dir.path() / "hand.bin", frames_of(drivers::lpbus_frames(*r.hand_imu, "imu")));
  Inbox inbox;
  ReaderConfig c = emg_config(true);
  c.lpbus_config = drivers::lpbus::Config::parse("0x00041806");
  LiveInput in(StreamRole::hand_imu, "file://" + (dir.path() / "hand.bin").string(), c, inbox);
  in.start();
  std::vector<ImuReading> got;
  for (int k = 0; k < 2000; ++k) {
    bool ended;
    {
      std::lock_guard lock(inbox.mutex);
      in.collect();
      ended = in.ended();
    }
    for (; !in.empty(); in.pop_front()) got.push_back(in.front_imu());
    if (ended) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  in.stop();
  const io::ImuStream s = as_lpbus_delivers(*r.hand_imu);
  ASSERT_EQ(got.size(), s.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto k = Eigen::Index(i);
    ASSERT_TRUE(got[i].has_quat);
    ASSERT_EQ(got[i].motion.t, s.t[k]) << "sample " << i;
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(got[i].motion.acc[a], s.acc(k, a)) << "sample " << i;
      ASSERT_EQ(got[i].motion.gyro[a], s.gyro(k, a)) << "sample " << i;
    }
    for (int a = 0; a < 4; ++a) ASSERT_EQ(got[i].quat.wxyz()[a], s.quat(k, a)) << "sample " << i;
  }
}

// The whole live path in process (readers, merge, Decoder, sinks) over a
// recording's device streams in files, on the devices' clock: what
// `midhmi serve` computes is what offline decoding computes.
// The armband frames of `bytes`, each from frame `from` on with its device time moved by `shift_ns`.
std::vector<std::uint8_t> shift_armband(const std::vector<std::uint8_t>& bytes, std::size_t from, std::int64_t shift_ns) {
  std::vector<std::uint8_t> out;
  std::size_t k = 0;
  for (std::size_t at = 0; at < bytes.size(); ++k) {
    const auto h = drivers::armband::parse_header(std::span(bytes).subspan(at), 1 << 20);
    EXPECT_TRUE(h.has_value());
    const auto frame = std::span(bytes).subspan(at, drivers::armband::kOverhead + h->payload_size());
    const auto f = k >= from ? test::shifted_armband_frame(frame, shift_ns) : std::vector<std::uint8_t>(frame.begin(), frame.end());
    out.insert(out.end(), f.begin(), f.end());
    at += frame.size();
  }
  return out;
}

// The LP-BUS data frames of `bytes`, each from data frame `from` on with its timestamp moved by `shift_ticks`.
std::vector<std::uint8_t> shift_lpbus(const std::vector<std::uint8_t>& bytes, std::size_t from, std::int64_t shift_ticks) {
  std::vector<std::uint8_t> out;
  std::size_t k = 0;
  for (std::size_t at = 0; at < bytes.size();) {
    const auto frame = std::span(bytes).subspan(at, drivers::lpbus::kOverhead + drivers::load_u16(bytes.data() + at + 5));
    const bool data = drivers::load_u16(frame.data() + 3) == std::uint16_t(drivers::lpbus::Command::get_sensor_data);
    const auto f = data && k++ >= from ? test::shifted_lpbus_frame(frame, shift_ticks) : std::vector<std::uint8_t>(frame.begin(), frame.end());
    out.insert(out.end(), f.begin(), f.end());
    at += frame.size();
  }
  return out;
}

// What offline decoding of `r` gives, with the IMU samples as LP-BUS carries
// them (float32 in its own units on 2.5 ms ticks).
std::vector<DecoderOutput> playback(const io::Recording& r) {
  io::Recording ticked = r;
  ticked.hand_imu = as_lpbus_delivers(*r.hand_imu);
  ticked.forearm_imu = as_lpbus_delivers(*r.forearm_imu);
  Decoder offline = Decoder::from_file(kModel);
  std::vector<DecoderOutput> expected;
  play_recording(offline, ticked, [&](const DecoderOutput& o) { expected.push_back(o); });
  return expected;
}

// A live session on the devices' clock over dir/emg.bin, hand.bin and forearm.bin.
struct LiveRun {
  std::vector<DecoderOutput> outputs;
  std::vector<CommandContext> contexts;
  SessionStatus status;
  std::vector<std::string> messages;
};
LiveRun decode_live(const test::TempDir& dir) {
  Decoder live = Decoder::from_file(kModel);
  SessionOptions so;
  so.device_clock = true;
  so.merge_wait_s = 5;  // a reader that starts late is waited for
  Session s(live, so);
  LiveRun run;
  CallbackSink sink([&](const DecoderOutput& o, const CommandContext& c) {
    run.outputs.push_back(o);
    run.contexts.push_back(c);
  });
  s.add_sink(sink);
  ReaderConfig c = s.reader_config();
  c.lpbus_config = drivers::lpbus::Config::parse("0x00041806");
  s.add_stream(StreamRole::emg, "file://" + (dir.path() / "emg.bin").string(), c);
  s.add_stream(StreamRole::hand_imu, "file://" + (dir.path() / "hand.bin").string(), c);
  s.add_stream(StreamRole::forearm_imu, "file://" + (dir.path() / "forearm.bin").string(), c);
  s.start();
  EXPECT_EQ(s.run(RunLimits{.duration_s = 20}), RunEnd::streams_ended);
  s.finish();
  run.status = s.status();
  run.messages = s.take_messages();
  return run;
}

TEST(Session, ADeviceClockThatJumpsIsFoldedOutCountedAndDecodesAsWithoutTheJump) {
  test::TempDir dir("online-clock-jump");
  const io::Recording r = test::small_recording(1.5, 5);
  // The armband's clock jumps 5 s forward at 0.6 s and 3 s back at 1.0 s
  // (frames of 8 samples, 4 ms); the hand IMU's the same (2.5 ms ticks).
  const auto emg = frames_of(drivers::emg_frames(*r.emg, 8, "emg"));
  write_bytes(dir.path() / "emg.bin", shift_armband(shift_armband(emg, 150, 5'000'000'000), 250, -3'000'000'000));
  const auto hand = frames_of(drivers::lpbus_frames(*r.hand_imu, "hand"));
  write_bytes(dir.path() / "hand.bin", shift_lpbus(shift_lpbus(hand, 240, 2000), 400, -1200));
  write_bytes(dir.path() / "forearm.bin", frames_of(drivers::lpbus_frames(*r.forearm_imu, "forearm")));
  const std::vector<DecoderOutput> expected = playback(r);
  const LiveRun run = decode_live(dir);
  const std::vector<DecoderOutput>& got = run.outputs;
  // Every window on one time line, as without the jumps: none mixes the clock before a jump with the clock after it.
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].window, expected[i].window) << "output " << i;
    EXPECT_EQ(got[i].t, expected[i].t);
    EXPECT_TRUE((got[i].probabilities.array() == expected[i].probabilities.array()).all()) << "output " << i;
    EXPECT_EQ(got[i].hand_position, expected[i].hand_position) << "output " << i;
  }
  const SessionStatus& st = run.status;
  EXPECT_EQ(st.streams[0].counters.clock_jumps, 2);
  EXPECT_EQ(st.streams[1].counters.clock_jumps, 2);
  EXPECT_EQ(st.streams[2].counters.clock_jumps, 0);
  EXPECT_EQ(st.streams[0].counters.samples, 3000);
  EXPECT_EQ(st.streams[1].counters.samples, 600);
  const auto& messages = run.messages;
  EXPECT_TRUE(std::any_of(messages.begin(), messages.end(), [](const std::string& m) {
    return m.find("hand_imu (") == 0 && m.find("the device's clock jumped by -3 s") != std::string::npos;
  })) << testing::PrintToString(messages);
}

TEST(Session, LiveStreamsOverFilesDecodeExactlyAsThePlayback) {
  test::TempDir dir("online-session");
  const io::Recording r = test::small_recording(1.5, 5);
  write_bytes(dir.path() / "emg.bin", frames_of(drivers::emg_frames(*r.emg, 8, "emg")));
  write_bytes(dir.path() / "hand.bin", frames_of(drivers::lpbus_frames(*r.hand_imu, "hand")));
  write_bytes(dir.path() / "forearm.bin", frames_of(drivers::lpbus_frames(*r.forearm_imu, "forearm")));

  // LP-BUS carries float32 values in its own units on 2.5 ms ticks: the
  // offline reference gets the IMU samples as the driver reads them back.
  const std::vector<DecoderOutput> expected = playback(r);
  const LiveRun run = decode_live(dir);
  const std::vector<DecoderOutput>& got = run.outputs;
  const std::vector<CommandContext>& contexts = run.contexts;
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].window, expected[i].window) << "output " << i;
    EXPECT_EQ(got[i].t, expected[i].t);
    EXPECT_TRUE((got[i].probabilities.array() == expected[i].probabilities.array()).all()) << "output " << i;
    EXPECT_EQ(got[i].hand_orientation.wxyz(), expected[i].hand_orientation.wxyz()) << "output " << i;
    EXPECT_EQ(got[i].hand_position, expected[i].hand_position) << "output " << i;
    EXPECT_EQ(got[i].robot_orientation.wxyz(), expected[i].robot_orientation.wxyz()) << "output " << i;
    EXPECT_TRUE(contexts[i].latency_s.has_value()) << "live windows have a latency";
  }
  const SessionStatus& st = run.status;
  EXPECT_EQ(st.windows, long(got.size()));
  ASSERT_EQ(st.streams.size(), 3u);
  EXPECT_EQ(st.streams[0].counters.samples, 3000);
  EXPECT_EQ(st.streams[1].counters.samples, 600);
  EXPECT_GE(st.latency_p99_s, st.latency_p50_s);
}

}  // namespace
}  // namespace midhmi::online
