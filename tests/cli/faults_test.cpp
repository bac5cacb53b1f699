// serve on a bad network (docs/protocols.md, "Faults"): replay's links
// pass through a relay that disconnects, drops, stalls and corrupts on a
// schedule, and the commands keep the promises the docs make: they hold
// within the watchdog while a device is gone and resume without a jump;
// burst loss over UDP is concealed and never gives a non-finite value; a
// stalled consumer or disk holds up nothing.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>

#include "cli_loopback.hpp"
#include "fault_relay.hpp"
#include "loopback_port.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi {
namespace {

using namespace test;
using nlohmann::json;

std::string url(const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); }

double distance(const json& a, const json& b, const char* field) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += std::pow(a[field][k].get<double>() - b[field][k].get<double>(), 2);
  return std::sqrt(s);
}

// Every number in a command, however deep, is finite.
bool all_finite(const json& j) {
  if (j.is_number()) return std::isfinite(j.get<double>());
  if (j.is_array() || j.is_object())
    for (const auto& v : j)
      if (!all_finite(v)) return false;
  return true;
}

struct Served {
  int exit = -1;
  std::string err;
  std::vector<json> commands;
  long peak_rss_kib = 0;
};

class Faults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("faults");
    io::write_recording(*dir_ / "r.h5", loopback_session());
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::filesystem::path recording() { return *dir_ / "r.h5"; }
  static TempDir* dir_;
};
TempDir* Faults::dir_ = nullptr;

TEST_F(Faults, ADeviceThatDisconnectsMidGraspHoldsWithinTheWatchdogAndResumesWithoutAJump) {
  TempDir dir("faults-disconnect");
  const std::vector<int> p = free_ports(3);
  Collector collector;
  const Child serve = spawn_cli({"serve", "--model", small_model(), "--emg", url("tcp-listen", p[0]), "--hand-imu", url("tcp-listen", p[1]),
                                 "--forearm-imu", url("tcp-listen", p[2]), "--commands", url("tcp", collector.port()), "--quiet"},
                                dir / "serve.err");
  const ChildGuard guard{serve};
  // The hand IMU's link drops 1.2 s into the session (mid-grasp: the
  // grasp runs from 0.5 s) and the device gets back in 0.4 s later.
  FaultRelay hand(FaultRelay::Protocol::tcp, p[1], {Fault{.kind = Fault::Kind::disconnect, .at_s = 1.2, .for_s = 0.4}});
  const auto replay = run_cli("replay --recording " + recording().string() + " --emg " + url("tcp", p[0]) + " --hand-imu " +
                              url("tcp", hand.port()) + " --forearm-imu " + url("tcp", p[2]) + " --speed 1");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const int exit = wait_child(serve, 60);
  const std::string err = read_file(dir / "serve.err");
  ASSERT_EQ(exit, 0) << err;
  EXPECT_EQ(hand.counts().disconnects, 1);
  EXPECT_EQ(hand.counts().connections, 2);
  EXPECT_EQ(summary_field(err, "hand_imu_reconnects"), 1);
  const std::vector<json> commands = collector.lines();
  ASSERT_GT(commands.size(), 600u) << err;

  // The last sample of the hand IMU before the drop and the first after it, in session time.
  double gone = INFINITY, back = INFINITY;
  const json* before = nullptr;  // the last valid command before the hold
  const json* after = nullptr;   // the first valid command after it
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const json& c = commands[i];
    const auto& f = c["flags"];
    const bool silent = std::find(f.begin(), f.end(), "hand_imu_silent") != f.end();
    // (Before the first valid command the links are still starting: not the drop.)
    if (silent && before && !std::isfinite(gone)) gone = c["t"].get<double>();
    if (!std::isfinite(gone) && c["valid"].get<bool>()) before = &c;
    if (std::isfinite(gone) && !silent && c["valid"].get<bool>() && !after) {
      after = &c;
      back = c["t"].get<double>();
    }
  }
  ASSERT_NE(before, nullptr) << err;
  ASSERT_NE(after, nullptr) << "the commands never resumed: " << err;
  const double last_valid_t = (*before)["t"].get<double>();
  RecordProperty("hold_after_s", std::to_string(gone - last_valid_t));
  RecordProperty("resumed_after_s", std::to_string(back - gone));
  // Held within the watchdog: the first held command comes at most 100 ms
  // (and one window step) after the last valid one.
  EXPECT_LE(gone - last_valid_t, 0.1 + 0.01) << err;
  // While held: not valid, the target and the grip where they were.
  for (const json& c : commands) {
    const double t = c["t"].get<double>();
    if (t < gone || t >= back) continue;
    ASSERT_FALSE(c["valid"].get<bool>()) << c.dump();
    ASSERT_EQ(distance(c, *before, "robot_position"), 0.0) << c.dump();
  }
  EXPECT_GT(back - gone, 0.2);  // the link was down for 0.4 s
  // Resumed without a jump larger than the hand's own motion over the gap
  // (as the decoder sees it in the same run) and a millimetre.
  const double jump = distance(*after, *before, "robot_position");
  const double hand_moved = distance(*after, *before, "hand_position");
  RecordProperty("resume_jump_m", std::to_string(jump));
  RecordProperty("hand_motion_m", std::to_string(hand_moved));
  EXPECT_LE(jump, hand_moved + 0.001) << "before " << before->dump() << "\nafter " << after->dump();
  for (const json& c : commands) ASSERT_TRUE(all_finite(c)) << c.dump();
}

TEST_F(Faults, BurstLossOverUdpIsConcealedAndNoCommandHoldsANonFiniteValue) {
  for (const double rate : {0.1, 0.5}) {
    TempDir dir("faults-burst");
    const std::vector<int> p{free_port(SOCK_DGRAM), free_port(SOCK_DGRAM), free_port(SOCK_DGRAM)};
    const auto out = dir / "commands.jsonl";
    const Child serve =
        spawn_cli({"serve", "--model", small_model(), "--emg", url("udp", p[0]), "--hand-imu", url("udp", p[1]), "--forearm-imu",
                   url("udp", p[2]), "--commands", "file://" + out.string(), "--idle-exit", "1", "--quiet"},
                  dir / "serve.err");
    const ChildGuard guard{serve};
    for (int port : p) ASSERT_TRUE(wait_udp_bound(port)) << "serve did not bind udp port " << port;
    // A second of loss on every link, from 1 s on.
    const std::vector<Fault> burst{Fault{.kind = Fault::Kind::drop, .at_s = 1.0, .for_s = 1.0, .rate = rate}};
    FaultRelay e(FaultRelay::Protocol::udp, p[0], burst, 1), h(FaultRelay::Protocol::udp, p[1], burst, 2),
        f(FaultRelay::Protocol::udp, p[2], burst, 3);
    const auto replay = run_cli("replay --recording " + recording().string() + " --emg " + url("udp", e.port()) + " --hand-imu " +
                                url("udp", h.port()) + " --forearm-imu " + url("udp", f.port()) + " --speed 1");
    ASSERT_EQ(replay.exit_code, 0) << replay.err;
    const int exit = wait_child(serve, 60);
    const std::string err = read_file(dir / "serve.err");
    ASSERT_EQ(exit, 0) << err;
    const long dropped = e.counts().dropped;
    EXPECT_GT(dropped, long(250 * rate / 2)) << rate;  // 250 sEMG frames a second
    // Every lost frame is lost, and its samples concealed up to max_gap (50 ms); longer runs are gaps.
    EXPECT_EQ(summary_field(err, "emg_lost"), dropped) << err;
    EXPECT_GT(summary_field(err, "emg_concealed"), 0) << err;
    EXPECT_LE(summary_field(err, "emg_concealed"), 8 * dropped) << err;
    const std::vector<json> commands = commands_in(read_file(out));
    ASSERT_GT(commands.size(), 600u) << err;
    long concealed = 0;
    for (const json& c : commands) {
      ASSERT_TRUE(all_finite(c)) << rate << " " << c.dump();
      concealed += c["concealed"].get<long>() > 0;
    }
    EXPECT_GT(concealed, 0) << rate;
    RecordProperty(rate < 0.3 ? "windows_with_concealed_10pct" : "windows_with_concealed_50pct", std::to_string(concealed));
  }
}

TEST_F(Faults, AStalledDiskHoldsUpNothingAndGrowsNothing) {
  TempDir dir("faults-disk");
  // The commands go to a FIFO whose reader never reads: a disk that takes nothing.
  const auto fifo = dir / "commands.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const std::vector<int> p = free_ports(3);
  const Child serve = spawn_cli({"serve", "--model", small_model(), "--emg", url("tcp-listen", p[0]), "--hand-imu", url("tcp-listen", p[1]),
                                 "--forearm-imu", url("tcp-listen", p[2]), "--commands", "file://" + fifo.string(), "--clock", "device",
                                 "--merge-wait", "5", "--quiet"},
                                dir / "serve.err");
  const ChildGuard guard{serve};
  const auto replay = run_cli("replay --recording " + recording().string() + " --emg " + url("tcp", p[0]) + " --hand-imu " +
                              url("tcp", p[1]) + " --forearm-imu " + url("tcp", p[2]) + " --speed 0");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  long peak_rss_kib = 0;
  const int exit = wait_child(serve, 30, &peak_rss_kib);  // serve would never end if it waited for the disk
  ::close(reader);
  const std::string err = read_file(dir / "serve.err");
  ASSERT_EQ(exit, 0) << err;
  RecordProperty("serve_peak_rss_kib", std::to_string(peak_rss_kib));
  EXPECT_EQ(summary_field(err, "windows"), 749) << err;  // every window decoded
  EXPECT_GT(summary_field(err, "commands_dropped"), 0) << err;
  EXPECT_LT(peak_rss_kib, 200 * 1024) << "the ring is 1 MiB; nothing else grows";
}

}  // namespace
}  // namespace midhmi
