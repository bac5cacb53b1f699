// midhmi probe end to end: captures written with the drivers' encoders (and
// one LP-BUS frame by hand), decoded to CSV with exact counters.
#include <gtest/gtest.h>

#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/drivers/myo.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

using Bytes = std::vector<std::uint8_t>;

void write_bytes(const std::filesystem::path& p, const Bytes& b) {
  test::write_file(p, std::string(b.begin(), b.end()));
}

// `midhmi probe <options>` run on `capture`, written to `file` first.
test::CliResult probe(const std::filesystem::path& file, const Bytes& capture, const std::string& options) {
  write_bytes(file, capture);
  return test::run_cli("probe " + options + " --input " + file.string());
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(ProbeCli, LpbusCaptureWithCorruption) {
  test::TempDir dir("probe-lpbus");
  // gyro, acc, quaternion, float32, 100 Hz: the frame of docs/protocols.md.
  const Bytes good = {0x3A, 0x01, 0x00, 0x09, 0x00, 0x2C, 0x00, 0x90, 0x01, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3F,
                      0x00, 0x00, 0x00, 0xBF, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80,
                      0x3F, 0x00, 0x00, 0x80, 0xBF, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00,
                      0x00, 0x3F, 0x00, 0x00, 0x00, 0x3F, 0x7F, 0x05, 0x0D, 0x0A};
  Bytes capture = {0x3A, 'x', 'y'};  // a stray start byte and two bytes of noise
  capture.insert(capture.end(), good.begin(), good.end());
  Bytes bad = good;
  bad[20] ^= 0x01;  // payload bit flip
  capture.insert(capture.end(), bad.begin(), bad.end());
  const auto r = probe(dir / "cap.bin", capture, "--protocol lpbus --lpbus-config 0x00041804");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines(r.out), (std::vector<std::string>{"timestamp_s,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,qw,qx,qy,qz",
                                                    "1,1,-0.5,2,0,9.80665,-9.80665,0.5,0.5,0.5,0.5",
                                                    "frames_ok=1 frames_bad=2 bytes_skipped=58"}));
  EXPECT_NE(r.err.find("1 data frames, 0 undecoded"), std::string::npos) << r.err;
}

TEST(ProbeCli, LpbusLearnsTheConfigurationFromTheCapture) {
  test::TempDir dir("probe-lpbus-config");
  namespace lp = drivers::lpbus;
  const lp::Config c = lp::Config::make({lp::Field::linear_acc, lp::Field::temperature}, 400, true);
  Bytes reg(4);
  for (int i = 0; i < 4; ++i) reg[i] = static_cast<std::uint8_t>(c.register_value() >> (8 * i));
  Bytes capture = lp::encode_frame(1, 4, reg);
  for (std::uint32_t t : {10u, 11u, 13u}) {
    lp::Sample s;
    s.timestamp_ticks = t;
    s.get(lp::Field::linear_acc)[2] = -9.80665;
    s.get(lp::Field::temperature)[0] = 21.5;
    const Bytes f = lp::encode_frame(1, 9, lp::encode_data(s, c));
    capture.insert(capture.end(), f.begin(), f.end());
  }
  const auto r = probe(dir / "cap.bin", capture, "--protocol lpbus");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines(r.out), (std::vector<std::string>{"timestamp_s,lin_acc_x,lin_acc_y,lin_acc_z,temperature",
                                                    "0.025,0,0,-9.80665,21.5", "0.0275,0,0,-9.80665,21.5",
                                                    "0.0325,0,0,-9.80665,21.5", "frames_ok=4 frames_bad=0 bytes_skipped=0"}));
  EXPECT_NE(r.err.find("1 lost"), std::string::npos) << r.err;  // tick 12
}

TEST(ProbeCli, MyoPayloads) {
  test::TempDir dir("probe-myo");
  Bytes emg(32);
  for (int i = 0; i < 32; ++i) emg[i] = static_cast<std::uint8_t>(i - 16);
  emg.push_back(7);  // a partial payload at the end
  const auto e = probe(dir / "emg.bin", emg, "--protocol myo-emg");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto el = lines(e.out);
  ASSERT_EQ(el.size(), 6u);
  EXPECT_EQ(el[0], "timestamp_s,emg_0,emg_1,emg_2,emg_3,emg_4,emg_5,emg_6,emg_7");
  EXPECT_EQ(el[1], "0,-16,-15,-14,-13,-12,-11,-10,-9");
  EXPECT_EQ(el[4], "0.015,8,9,10,11,12,13,14,15");
  EXPECT_EQ(el[5], "frames_ok=2 frames_bad=1 bytes_skipped=1");

  const Bytes imu = {0x00, 0x40, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x08, 0x10, 0, 0, 0, 0, 0};
  Bytes two = imu;
  two.insert(two.end(), imu.begin(), imu.end());
  const auto i = probe(dir / "imu.bin", two, "--protocol myo-imu --rate 100");
  ASSERT_EQ(i.exit_code, 0) << i.err;
  EXPECT_EQ(lines(i.out), (std::vector<std::string>{"timestamp_s,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,qw,qx,qy,qz",
                                                    "0,0.017453292519943295,0,0,0,0,9.80665,1,0,0,0",
                                                    "0.01,0.017453292519943295,0,0,0,0,9.80665,1,0,0,0",
                                                    "frames_ok=2 frames_bad=0 bytes_skipped=0"}));
}

TEST(ProbeCli, ArmbandStreams) {
  test::TempDir dir("probe-armband");
  namespace ab = drivers::armband;
  const auto frame = [](ab::StreamKind kind, std::uint16_t id, std::uint32_t seq, std::uint16_t channels,
                        const std::vector<double>& v) {
    ab::Header h;
    h.kind = kind;
    h.stream_id = id;
    h.sequence = seq;
    h.device_time_ns = 2'000'000'000ull + seq * 1'000'000ull;
    h.sample_period_ns = 500'000;
    h.samples = static_cast<std::uint16_t>(v.size() / channels);
    h.channels = channels;
    h.format = ab::SampleFormat::int16;
    h.scale = 0.25f;
    return ab::encode_frame(h, ab::pack_values(h.format, h.scale, v));
  };
  Bytes capture;
  for (const Bytes& f : {frame(ab::StreamKind::emg, 1, 0, 2, {0, 0, 0, 0}), frame(ab::StreamKind::emg, 1, 2, 2, {1.0, -1.0, 0.5, 0.25}),
                         Bytes{'z', 'z'}, frame(ab::StreamKind::force, 2, 0, 1, {12.5}),
                         frame(ab::StreamKind::emg, 1, 1, 2, {2, 2, 2, 2})})
    capture.insert(capture.end(), f.begin(), f.end());
  // Window 1 (TCP): frame 2 gives 1 up as lost, and 1 arrives late (dropped).
  const auto r = probe(dir / "cap.bin", capture, "--protocol armband --reorder-window 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines(r.out), (std::vector<std::string>{"timestamp_s,stream,sequence,emg_0,emg_1,force", "2,1,0,0,0,",
                                                    "2.0005,1,0,0,0,", "2.002,1,2,1,-1,", "2.0025,1,2,0.5,0.25,",
                                                    "2,2,0,,,12.5", "frames_ok=4 frames_bad=0 bytes_skipped=2"}));
  EXPECT_NE(r.err.find("1 lost, 0 duplicates, 0 reordered, 1 late"), std::string::npos) << r.err;
  // The default window 8 (UDP) holds 2 until 1 comes, and delivers both in order.
  const auto w = probe(dir / "cap.bin", capture, "--protocol armband");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(lines(w.out), (std::vector<std::string>{"timestamp_s,stream,sequence,emg_0,emg_1,force", "2,1,0,0,0,",
                                                    "2.0005,1,0,0,0,", "2,2,0,,,12.5", "2.001,1,1,2,2,", "2.0015,1,1,2,2,",
                                                    "2.002,1,2,1,-1,", "2.0025,1,2,0.5,0.25,",
                                                    "frames_ok=4 frames_bad=0 bytes_skipped=2"}));
  EXPECT_NE(w.err.find("0 lost, 0 duplicates, 1 reordered, 0 late"), std::string::npos) << w.err;
}

TEST(ProbeCli, BadArgumentsExitTwo) {
  test::TempDir dir("probe-args");
  write_bytes(dir / "x.bin", Bytes{1, 2, 3});
  const std::string in = " --input " + (dir / "x.bin").string();
  EXPECT_EQ(test::run_cli("probe --protocol nmea" + in).exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol lpbus").exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol lpbus --lpbus-config 0xZZ" + in).exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol myo-emg --lpbus-config 0x1" + in).exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol myo-emg --rate 0" + in).exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol lpbus --rate 100" + in).exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol armband --reorder-window 0" + in).exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol lpbus --input " + (dir / "missing.bin").string()).exit_code, 2);
  EXPECT_EQ(test::run_cli("probe --protocol lpbus --input " + dir.path().string()).exit_code, 2);  // a folder
  const auto help = test::run_cli("probe --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("frames_ok=N frames_bad=M bytes_skipped=K"), std::string::npos);
  EXPECT_NE(help.out.find("--lpbus-config HEX"), std::string::npos);
}

}  // namespace
}  // namespace midhmi
