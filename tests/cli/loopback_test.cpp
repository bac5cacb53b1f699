// midhmi replay into midhmi serve over loopback TCP, against midhmi decode
// on the same recording: the online path computes what the offline one does.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_loopback.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi {
namespace {

using nlohmann::json;

using test::loopback_session;
using test::Loopback;
using test::run_loopback;
using test::small_model;
using test::summary_field;

using test::expect_same;
using test::first_difference;
io::CsvTable decode(const std::filesystem::path& recording, const test::TempDir& dir) { return test::decode_with_small_model(recording, dir); }
const auto& kClasses = test::kSmallModelClasses;

TEST(Loopback, ServeSendsTheCommandsDecodeComputes) {
  test::TempDir dir("loopback");
  io::write_recording(dir / "r.h5", loopback_session());
  const io::CsvTable expected = decode(dir / "r.h5", dir);
  const Loopback run = run_loopback(dir / "r.h5", dir);
  ASSERT_EQ(run.replay.exit_code, 0) << run.replay.err;
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  ASSERT_GT(expected.rows(), 600u);
  ASSERT_EQ(run.commands.size(), expected.rows()) << run.serve_err << first_difference(expected, run.commands);
  std::size_t valid = 0;
  std::map<int, int> gestures;
  for (std::size_t i = 0; i < expected.rows(); ++i) {
    expect_same(expected, i, run.commands[i]);
    if (HasFatalFailure()) return;
    valid += run.commands[i]["valid"].get<bool>();
    ++gestures[run.commands[i]["predicted"].get<int>()];
    const auto latency = run.commands[i]["latency_s"];
    ASSERT_TRUE(latency.is_number());
    ASSERT_GE(latency.get<double>(), 0.0);
  }
  EXPECT_GT(valid, expected.rows() * 9 / 10);
  EXPECT_GE(gestures.size(), 2u);  // the comparison covers more than one decision
  EXPECT_EQ(summary_field(run.serve_err, "emg_lost"), 0);
  EXPECT_EQ(summary_field(run.serve_err, "hand_imu_lost"), 0);
  EXPECT_EQ(summary_field(run.serve_err, "forearm_imu_lost"), 0);
  EXPECT_EQ(summary_field(run.serve_err, "emg_concealed"), 0);
  EXPECT_EQ(summary_field(run.serve_err, "emg_samples"), 6000);
  EXPECT_EQ(summary_field(run.serve_err, "hand_imu_samples"), 1200);
  EXPECT_EQ(summary_field(run.replay.err, "emg_frames"), 750);
  EXPECT_EQ(summary_field(run.replay.err, "emg_dropped"), 0);
}

struct Dropped {
  std::string stream;
  long index;
  double first_t, send_t;
};

std::vector<Dropped> read_drop_log(const std::filesystem::path& p) {
  std::vector<Dropped> out;
  std::istringstream in(test::read_file(p));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "stream,index,first_t,send_t");
  while (std::getline(in, line)) {
    Dropped d;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream f(line);
    f >> d.stream >> d.index >> d.first_t >> d.send_t;
    out.push_back(d);
  }
  return out;
}

TEST(Loopback, LostFramesAreReportedAndChangeOnlyTheWindowsTheyTouch) {
  test::TempDir dir("loopback-lossy");
  io::write_recording(dir / "r.h5", loopback_session());
  const io::CsvTable expected = decode(dir / "r.h5", dir);
  const Loopback run = run_loopback(dir / "r.h5", dir, "--drop 0.02 --seed 3 --drop-log " + (dir / "drops.csv").string());
  ASSERT_EQ(run.replay.exit_code, 0) << run.replay.err;
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  const auto drops = read_drop_log(dir / "drops.csv");
  std::map<std::string, long> lost;
  std::map<std::string, long> last_index = {{"emg", 749}, {"hand_imu", 1199}, {"forearm_imu", 1199}};
  for (const auto& d : drops) {
    ASSERT_LT(d.index, last_index[d.stream]) << "this seed drops a stream's last frame, which no receiver can notice";
    ++lost[d.stream];
  }
  ASSERT_GT(lost["emg"], 5);
  ASSERT_GT(lost["hand_imu"], 5);
  ASSERT_GT(lost["forearm_imu"], 5);
  for (const char* s : {"emg", "hand_imu", "forearm_imu"}) {
    EXPECT_EQ(summary_field(run.replay.err, std::string(s) + "_dropped"), lost[s]) << s;
    EXPECT_EQ(summary_field(run.serve_err, std::string(s) + "_lost"), lost[s]) << s;  // serve reports every loss
  }
  EXPECT_EQ(summary_field(run.serve_err, "emg_concealed"), 8 * lost["emg"]);
  // Concealment keeps the windows on the armband's sample grid: the same windows at the same times.
  ASSERT_EQ(run.commands.size(), expected.rows());

  // A window is touched by a lost sEMG frame it overlaps, or by a lost IMU
  // sample next to one of its samples (the wrist is interpolated there).
  const double length_s = 14 / 2000.0, imu_dt = 1 / 400.0;
  std::size_t touched = 0, differing = 0;
  for (std::size_t i = 0; i < expected.rows(); ++i) {
    const json& c = run.commands[i];
    const double t = c["t"].get<double>();
    bool emg_touch = false, imu_touch = false;
    for (const auto& d : drops) {
      if (d.stream == "emg" && d.first_t <= t && d.send_t >= t - length_s) emg_touch = true;
      if (d.stream != "emg" && d.first_t - imu_dt < t && d.first_t + imu_dt > t - length_s) imu_touch = true;
    }
    EXPECT_EQ(c["concealed"].get<long>() > 0, emg_touch) << "window " << i;
    if (emg_touch || imu_touch) {
      ++touched;
      continue;
    }
    // Untouched: the gesture network sees exactly what decode gave it.
    auto v = [&](const std::string& col) { return expected.value(i, expected.column_index(col)); };
    ASSERT_EQ(c["valid"].get<bool>(), v("valid") == 1) << "window " << i;
    ASSERT_EQ(c["predicted"].get<int>(), int(v("predicted"))) << "window " << i;
    for (const char* k : kClasses) ASSERT_NEAR(c["probabilities"][k].get<double>(), v(std::string("p_") + k), 1e-5) << "window " << i;
    // The pose integrates every IMU sample, so a lost one moves it a little for good.
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(c["hand_position"][k].get<double>(), v(std::string("hand_p") + "xyz"[k]), 5e-3) << "window " << i;
    differing += c["gesture_index"].get<int>() != int(v("gesture"));
  }
  EXPECT_GT(touched, 20u);
  EXPECT_LT(touched, expected.rows() / 2);
  // The debounced gesture can lag a touched window by a few windows, no more.
  EXPECT_LT(differing, expected.rows() / 50);
}

TEST(Loopback, AStoppedHandImuMakesTheCommandsInvalidAndHold) {
  test::TempDir dir("loopback-watchdog");
  io::write_recording(dir / "r.h5", loopback_session(3.0, 1.5));  // the hand IMU's link closes at 1.5 s
  const io::CsvTable expected = decode(dir / "r.h5", dir);
  const Loopback run = run_loopback(dir / "r.h5", dir);
  ASSERT_EQ(run.replay.exit_code, 0) << run.replay.err;
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  // Every window of the 6000 samples, in order. (decode's Decoder keeps 16
  // outputs, and the windows that waited for the silent IMU complete at
  // once when the recording ends: it loses the oldest of them. serve
  // makes room for them.)
  ASSERT_EQ(run.commands.size(), std::size_t((6000 - 15) / 8 + 1)) << run.serve_err;
  for (std::size_t k = 0; k < run.commands.size(); ++k) ASSERT_EQ(run.commands[k]["window"].get<long>(), long(k));
  ASSERT_GT(expected.rows(), 700u);
  for (std::size_t i = 0; i < expected.rows(); ++i) {
    expect_same(expected, i, run.commands[std::size_t(expected.value(i, expected.column_index("window")))]);
    if (HasFatalFailure()) return;
  }
  const json* last_valid = nullptr;
  std::size_t held = 0;
  for (const json& c : run.commands) {
    const double t = c["t"].get<double>();
    if (t < 1.5 && c["valid"].get<bool>()) last_valid = &c;
    if (t < 1.5 + 0.1 + 0.01) continue;  // past the watchdog limit (100 ms) and the window
    ++held;
    ASSERT_NE(last_valid, nullptr);
    ASSERT_FALSE(c["valid"].get<bool>()) << c.dump();
    const auto& flags = c["flags"];
    ASSERT_NE(std::find(flags.begin(), flags.end(), "hand_imu_silent"), flags.end()) << c.dump();
    ASSERT_NE(c["reason"].get<std::string>().find("hand_imu_silent"), std::string::npos);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(c["delta_p"][k].get<double>(), 0.0);
      ASSERT_EQ(c["robot_position"][k].get<double>(), (*last_valid)["robot_position"][k].get<double>());
    }
    ASSERT_EQ(c["grip_force"].get<double>(), (*last_valid)["grip_force"].get<double>());
  }
  EXPECT_GT(held, 300u);  // 1.4 s of windows at 250 per second
  EXPECT_EQ(summary_field(run.serve_err, "hand_imu_samples"), 600);
}

TEST(Loopback, BadEndpointsAreNamed) {
  test::TempDir dir("loopback-bad");
  io::write_recording(dir / "r.h5", loopback_session(0.5));
  auto r = test::run_cli("replay --recording " + (dir / "r.h5").string() + " --emg tcpx://127.0.0.1:1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("endpoint 'tcpx://127.0.0.1:1': unknown scheme 'tcpx'"), std::string::npos) << r.err;
  r = test::run_cli("replay --recording " + (dir / "r.h5").string() + " --emg tcp://127.0.0.1:" + std::to_string(test::free_port()) +
                    " --connect-timeout 0.3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("emg: nobody took the stream at tcp://127.0.0.1:"), std::string::npos) << r.err;
  r = test::run_cli("serve --model " + small_model() + " --emg udp://127.0.0.1:99999 --hand-imu udp://127.0.0.1:0 --commands file://" +
                    (dir / "c.jsonl").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("endpoint 'udp://127.0.0.1:99999': port out of range"), std::string::npos) << r.err;
}

TEST(Loopback, MalformedBytesAreCountedNotDecoded) {
  // A file of garbage with one good sEMG frame's worth of junk: serve reads it, counts, and ends cleanly.
  test::TempDir dir("loopback-garbage");
  std::string junk(4096, '\0');
  std::mt19937 rng(1);
  for (auto& ch : junk) ch = char(rng());
  junk.replace(100, 4, "MHAS");  // a false start
  test::write_file(dir / "emg.bin", junk);
  test::write_file(dir / "imu.bin", std::string(1000, ':'));  // LP-BUS start bytes and nothing else
  const auto r = test::run_cli("serve --model " + small_model() + " --emg file://" + (dir / "emg.bin").string() + " --hand-imu file://" +
                               (dir / "imu.bin").string() + " --commands file://" + (dir / "c.jsonl").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(summary_field(r.err, "commands"), 0);
  EXPECT_GE(summary_field(r.err, "emg_bad"), 1);
  EXPECT_GE(summary_field(r.err, "hand_imu_bad"), 1);
  EXPECT_EQ(summary_field(r.err, "emg_samples"), 0);
}

}  // namespace
}  // namespace midhmi
