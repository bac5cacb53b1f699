// Hours, not seconds (docs/performance.md, "Soak"): midhmi serve takes a
// session streamed over and over on one time line, at the devices' pace,
// for MIDHMI_SOAK_S seconds (60 in the suite; scripts/soak.sh runs the
// hour), or MIDHMI_SOAK_SPEED times faster with --clock device. After the
// warm-up (the first minute, or a sixth of a shorter run) serve's resident
// memory grows by less than 1 MiB, its open descriptors not at all, and the
// latency p99 of its last quarter is that of its first (within 50 % and
// 1 ms: the machine is shared).
#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_loopback.hpp"
#include "frame_shift.hpp"
#include "loopback_port.hpp"
#include "midhmi/drivers/recorded_frames.hpp"

namespace midhmi {
namespace {

using namespace test;
using Clock = std::chrono::steady_clock;

double env_or(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::stod(v) : fallback;
}

long rss_kib(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string l; std::getline(f, l);)
    if (l.rfind("VmRSS:", 0) == 0) return std::stol(l.substr(6));
  return -1;
}

long open_fds(pid_t pid) {
  DIR* d = ::opendir(("/proc/" + std::to_string(pid) + "/fd").c_str());
  if (!d) return -1;
  long n = 0;
  while (const dirent* e = ::readdir(d)) n += e->d_name[0] != '.';
  ::closedir(d);
  return n;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// One link's frames of the session, with their send times.
struct Link {
  bool armband = false;
  std::vector<drivers::RecordedFrame> frames;
};
Link link_of(std::unique_ptr<drivers::FrameGenerator> g, bool armband) {
  Link l{armband, {}};
  drivers::RecordedFrame f;
  while (!g->done()) {
    g->next(f);
    l.frames.push_back(f);
  }
  return l;
}

// Sends `link` to `port` over and over, each pass `period_s` later on the
// device's clock (sequence numbers and timestamps go on), paced at
// `speed` times real time, until `seconds` of session have been sent.
void stream(const Link& link, int port, double period_s, double seconds, double speed, Clock::time_point start, std::atomic<bool>& failed) {
  const int s = connect_loopback(port, 3000);
  if (s < 0) {
    failed = true;
    return;
  }
  const std::uint32_t frames_per_pass = std::uint32_t(std::count_if(link.frames.begin(), link.frames.end(), [](const auto& f) { return f.index >= 0; }));
  for (long pass = 0;; ++pass) {
    for (const drivers::RecordedFrame& f : link.frames) {
      if (pass > 0 && f.index < 0) continue;  // the set-up frames, once
      const double t = double(pass) * period_s + f.send_t;
      if (t > seconds) {
        ::close(s);
        return;
      }
      std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t / speed)));
      const std::vector<std::uint8_t> bytes =
          link.armband ? shifted_armband_frame(f.bytes, std::llround(double(pass) * period_s * 1e9), std::uint32_t(pass) * frames_per_pass)
                       : shifted_lpbus_frame(f.bytes, std::llround(double(pass) * period_s * 400));
      for (std::size_t done = 0; done < bytes.size();) {
        const ssize_t n = ::send(s, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
        if (n <= 0) {
          failed = true;
          ::close(s);
          return;
        }
        done += std::size_t(n);
      }
    }
  }
}

TEST(Soak, ServeStreamsForMinutesWithoutGrowing) {
  const double seconds = env_or("MIDHMI_SOAK_S", 60), speed = env_or("MIDHMI_SOAK_SPEED", 1);
  const double warm_up = std::min(60.0, seconds / 6);
  TempDir dir("soak");
  const io::Recording r = loopback_session(3.0);
  const double period_s = 3.0;  // one pass: 6000 sEMG samples, 1200 of each IMU
  const Link emg = link_of(drivers::emg_frames(*r.emg, 8, "emg"), true), hand = link_of(drivers::lpbus_frames(*r.hand_imu, "hand"), false),
             forearm = link_of(drivers::lpbus_frames(*r.forearm_imu, "forearm"), false);
  const std::vector<int> p = free_ports(3);
  std::vector<std::string> args{"serve", "--model", small_model(), "--emg", "tcp-listen://127.0.0.1:" + std::to_string(p[0]),
                                "--hand-imu", "tcp-listen://127.0.0.1:" + std::to_string(p[1]), "--forearm-imu",
                                "tcp-listen://127.0.0.1:" + std::to_string(p[2]), "--commands", "file:///dev/null"};
  if (speed != 1) args.insert(args.end(), {"--clock", "device", "--merge-wait", "5"});
  const Child serve = spawn_cli(args, dir / "serve.err");
  const ChildGuard guard{serve};
  std::atomic<bool> failed{false};
  const Clock::time_point start = Clock::now() + std::chrono::milliseconds(500);
  std::thread te([&] { stream(emg, p[0], period_s, seconds, speed, start, failed); });
  std::thread th([&] { stream(hand, p[1], period_s, seconds, speed, start, failed); });
  std::thread tf([&] { stream(forearm, p[2], period_s, seconds, speed, start, failed); });
  // Serve's resident memory and descriptors, once a second.
  std::vector<double> at_s;
  std::vector<long> rss, fds;
  const double wall_s = seconds / speed;
  for (double t = 1; t <= wall_s; t += 1) {
    std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)));
    at_s.push_back(t * speed);
    rss.push_back(rss_kib(serve.pid));
    fds.push_back(open_fds(serve.pid));
  }
  te.join(), th.join(), tf.join();
  const int exit = wait_child(serve, 120);
  const std::string err = read_file(dir / "serve.err");
  ASSERT_FALSE(failed) << "a link to serve failed: " << err.substr(0, 2000);
  ASSERT_EQ(exit, 0) << err.substr(err.size() > 4000 ? err.size() - 4000 : 0);
  // The status lines: the latency p99 of each second ("... | latency p50 4.06 ms, p99 4.79 ms").
  std::vector<double> p99;
  std::istringstream lines(err);
  for (std::string l; std::getline(lines, l);) {
    const auto k = l.find("| latency p50 ");
    const auto q = l.find(", p99 ", k == std::string::npos ? 0 : k);
    if (k == std::string::npos || q == std::string::npos) continue;
    const double v = std::atof(l.c_str() + q + 6);
    if (std::isfinite(v)) p99.push_back(v);
  }
  ASSERT_GT(rss.size(), 4u);
  const std::size_t w = std::size_t(std::lower_bound(at_s.begin(), at_s.end(), warm_up) - at_s.begin());
  ASSERT_LT(w, rss.size() - 1);
  const long growth = *std::max_element(rss.begin() + std::ptrdiff_t(w), rss.end()) - rss[w];
  const long fd_growth = *std::max_element(fds.begin() + std::ptrdiff_t(w), fds.end()) - fds[w];
  ASSERT_GT(p99.size(), 8u) << err.substr(0, 2000);
  const std::size_t q = p99.size() / 4, first = std::max<std::size_t>(std::size_t(double(p99.size()) * warm_up / seconds), 1);
  const double p99_first = median(std::vector<double>(p99.begin() + std::ptrdiff_t(first), p99.begin() + std::ptrdiff_t(first + q)));
  const double p99_last = median(std::vector<double>(p99.end() - std::ptrdiff_t(q), p99.end()));
  RecordProperty("seconds", std::to_string(seconds));
  RecordProperty("speed", std::to_string(speed));
  RecordProperty("rss_after_warm_up_kib", std::to_string(rss[w]));
  RecordProperty("rss_end_kib", std::to_string(rss.back()));
  RecordProperty("rss_growth_kib", std::to_string(growth));
  RecordProperty("fds_after_warm_up", std::to_string(fds[w]));
  RecordProperty("fd_growth", std::to_string(fd_growth));
  RecordProperty("p99_first_ms", std::to_string(p99_first));
  RecordProperty("p99_last_ms", std::to_string(p99_last));
  RecordProperty("windows", std::to_string(long(summary_field(err, "windows"))));
  EXPECT_LT(growth, 1024) << "resident memory after the warm-up: " << rss[w] << " KiB, then up to " << rss[w] + growth;
  EXPECT_EQ(fd_growth, 0);
  EXPECT_LE(p99_last, 1.5 * p99_first + 1.0) << "p99 " << p99_first << " ms in the first quarter, " << p99_last << " in the last";
  // Every window of the streamed time was decoded (250 a second), none lost.
  EXPECT_GE(summary_field(err, "windows"), 250 * (seconds - 1)) << err.substr(err.size() > 2000 ? err.size() - 2000 : 0);
  EXPECT_EQ(summary_field(err, "emg_lost"), 0);
  EXPECT_EQ(summary_field(err, "emg_clock_jumps"), 0);
}

}  // namespace
}  // namespace midhmi
