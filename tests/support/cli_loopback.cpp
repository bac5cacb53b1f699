#include "cli_loopback.hpp"

#include <arpa/inet.h>
#include <sys/resource.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <sstream>

#include "midhmi/sim/session_simulator.hpp"

namespace midhmi::test {

io::Recording loopback_session(double end_s, double hand_end_s) {
  sim::SimulationOptions o;
  o.device.name = "test8";
  o.device.rings = 1;
  o.device.per_ring = 8;
  o.device.ring_pitch_mm = 0;
  o.plan.grasp_s = 2.0;
  o.plan.rest_s = 0.5;
  io::Recording r = sim::simulate_session(o, sim::study_subject(7, 1), 1);
  auto cut = [](std::vector<double>& t, double end) {
    const auto n = std::size_t(std::lower_bound(t.begin(), t.end(), end) - t.begin());
    t.resize(n);
    return Eigen::Index(n);
  };
  const Eigen::Index ne = cut(r.emg->t, end_s);
  r.emg->data.conservativeResize(ne, r.emg->data.cols());
  for (auto [s, end] : {std::pair{&r.hand_imu, std::min(end_s, hand_end_s)}, std::pair{&r.forearm_imu, end_s}}) {
    const Eigen::Index n = cut((*s)->t, end);
    (*s)->acc.conservativeResize(n, 3);
    (*s)->gyro.conservativeResize(n, 3);
    (*s)->quat.conservativeResize(n, 4);
  }
  r.force.reset();
  r.mocap.reset();
  r.labels.reset();
  r.truth.reset();
  return r;
}

std::string small_model() { return (fixtures_dir() / "model_small.safetensors").string(); }

std::vector<int> free_ports(int n) {
  std::vector<int> sockets, ports;
  for (int k = 0; k < n; ++k) {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockets.push_back(s);
    ports.push_back(bind_loopback(s));
  }
  for (int s : sockets) ::close(s);
  return ports;
}

std::vector<nlohmann::json> commands_in(const std::string& bytes, const LinkKey* key, drivers::auth::VerifierCounters* counters,
                                        std::uint64_t session) {
  namespace auth = drivers::auth;
  std::string text;
  if (key) {
    using S = auth::VerifierOptions::Sessions;
    auth::Verifier v(*key, auth::VerifierOptions{.link = auth::links::commands, .content = auth::Content::json_lines,
                                                 .sessions = session ? S::challenged : S::announced});
    if (session) v.begin_session(session);
    const auto add = [&](const auth::VerifiedFrame& f) { text.append(reinterpret_cast<const char*>(f.payload.data()), f.payload.size()); };
    v.feed(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), add);
    v.finish(add);
    if (counters) *counters = v.counters();
  } else {
    text = bytes;
  }
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(nlohmann::json::parse(l));
  return out;
}

void send_commands_challenge(int fd, std::uint64_t session) {
  namespace auth = drivers::auth;
  const auto c = auth::Challenge{auth::links::commands, auth::Content::json_lines, session}.encode();
  EXPECT_EQ(::send(fd, c.data(), c.size(), MSG_NOSIGNAL), ssize_t(c.size()));
}

Collector::Collector(bool greet) : listener_(::socket(AF_INET, SOCK_STREAM, 0)), session_(greet ? drivers::auth::new_session_id() : 0) {
  port_ = bind_loopback(listener_);
  EXPECT_GT(port_, 0);
  EXPECT_EQ(::listen(listener_, 1), 0);
  thread_ = std::thread([this] {
    pollfd p{listener_, POLLIN, 0};
    if (::poll(&p, 1, 60000) <= 0) return;
    const int c = ::accept(listener_, nullptr, nullptr);
    if (session_) send_commands_challenge(c, session_);
    char buf[65536];
    for (ssize_t n; (n = ::recv(c, buf, sizeof buf, 0)) > 0;) text_.append(buf, std::size_t(n));
    ::close(c);
  });
}

Collector::~Collector() {
  ::shutdown(listener_, SHUT_RDWR);
  if (thread_.joinable()) thread_.join();
  ::close(listener_);
}

std::vector<nlohmann::json> Collector::lines(const LinkKey* key, drivers::auth::VerifierCounters* rejected) {
  thread_.join();
  return commands_in(text_, key, rejected, session_);
}

ChildGuard::~ChildGuard() {
  int status = 0;
  if (child.pid > 0 && ::waitpid(child.pid, &status, WNOHANG) == 0) {
    ::kill(child.pid, SIGKILL);
    ::waitpid(child.pid, &status, 0);
  }
}

Child spawn_cli(const std::vector<std::string>& args, const std::filesystem::path& err) {
  Child c{::fork(), err};
  if (c.pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(cli_path().c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(cli_path().c_str(), argv.data());
    ::_exit(127);
  }
  return c;
}

int wait_child(const Child& c, double timeout_s, long* peak_rss_kib) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    rusage usage{};
    if (::wait4(c.pid, &status, WNOHANG, &usage) == c.pid) {
      if (peak_rss_kib) *peak_rss_kib = usage.ru_maxrss;  // kilobytes on Linux
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    if (std::chrono::steady_clock::now() > end) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

double summary_field(const std::string& text, const std::string& key) {
  const auto p = text.find(" " + key + "=");
  if (p == std::string::npos) {
    ADD_FAILURE() << "no " << key << " in: " << text;
    return NAN;
  }
  return std::stod(text.substr(p + key.size() + 2));
}

Loopback run_loopback(const std::filesystem::path& recording, const TempDir& dir, const std::string& replay_extra,
                      const std::vector<std::string>& serve_extra, const std::function<void()>& before_replay,
                      const LinkKey* commands_key) {
  const std::vector<int> ports = free_ports(3);
  const int pe = ports[0], ph = ports[1], pf = ports[2];
  const auto url = [](const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); };
  Collector collector(commands_key != nullptr);
  std::vector<std::string> args{"serve",
                                "--model",
                                small_model(),
                                "--emg",
                                url("tcp-listen", pe),
                                "--hand-imu",
                                url("tcp-listen", ph),
                                "--forearm-imu",
                                url("tcp-listen", pf),
                                "--commands",
                                url("tcp", collector.port()),
                                "--clock",
                                "device",
                                "--merge-wait",
                                "5",
                                "--quiet"};
  args.insert(args.end(), serve_extra.begin(), serve_extra.end());
  const Child serve = spawn_cli(args, dir / "serve.err");
  // --merge-wait 5: a sender stalled by a busy machine is waited for, not
  // overtaken, so the order of the samples (and so the result) is decode's.
  if (before_replay) before_replay();
  Loopback r;
  // replay waits (up to --connect-timeout) for serve's listeners.
  r.replay = run_cli("replay --recording " + recording.string() + " --emg " + url("tcp", pe) + " --hand-imu " + url("tcp", ph) +
                     " --forearm-imu " + url("tcp", pf) + " --speed 0 " + replay_extra);
  r.serve_exit = wait_child(serve, 30, &r.serve_peak_rss_kib);
  r.serve_err = read_file(dir / "serve.err");
  r.commands = collector.lines(commands_key, &r.commands_rejected);
  return r;
}

io::CsvTable decode_with_small_model(const std::filesystem::path& recording, const TempDir& dir) {
  const auto r = run_cli("decode --model " + small_model() + " --recording " + recording.string() + " --out " + (dir / "d.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return io::CsvTable::read(dir / "d.csv");
}

std::string first_difference(const io::CsvTable& csv, const std::vector<nlohmann::json>& commands) {
  for (std::size_t i = 0; i < std::min(csv.rows(), commands.size()); ++i) {
    const long w = long(csv.value(i, csv.column_index("window")));
    const double t = csv.value(i, csv.column_index("t"));
    if (commands[i]["window"].get<long>() != w)
      return "row " + std::to_string(i) + ": decode window " + std::to_string(w) + " at t=" + std::to_string(t) + ", serve " +
             commands[i].dump();
  }
  std::string gaps;
  for (std::size_t i = 1; i < commands.size(); ++i)
    if (commands[i]["window"].get<long>() != commands[i - 1]["window"].get<long>() + 1)
      gaps += " serve jumps " + std::to_string(commands[i - 1]["window"].get<long>()) + "->" + std::to_string(commands[i]["window"].get<long>());
  return "the shorter one is a prefix of the longer" + gaps;
}

void expect_same(const io::CsvTable& csv, std::size_t i, const nlohmann::json& c, bool with_force) {
  auto v = [&](const char* col) { return csv.value(i, csv.column_index(col)); };
  ASSERT_NEAR(c["t"].get<double>(), v("t"), 1e-9) << "row " << i;
  ASSERT_EQ(c["window"].get<long>(), long(v("window"))) << "row " << i;
  ASSERT_EQ(c["valid"].get<bool>(), v("valid") == 1) << "row " << i;
  ASSERT_EQ(c["predicted"].get<int>(), int(v("predicted"))) << "row " << i;
  ASSERT_EQ(c["gesture_index"].get<int>(), int(v("gesture"))) << "row " << i;
  ASSERT_EQ(c["gesture"].get<std::string>(), kSmallModelClasses[int(v("gesture"))]) << "row " << i;
  for (const char* k : kSmallModelClasses)
    ASSERT_NEAR(c["probabilities"][k].get<double>(), v((std::string("p_") + k).c_str()), 1e-5) << "row " << i;
  if (with_force) {
    ASSERT_NEAR(c["force_estimate"].get<double>(), v("force_estimate"), 1e-3) << "row " << i;
    ASSERT_NEAR(c["grip_force"].get<double>(), v("grip_force"), 1e-3) << "row " << i;
  }
  ASSERT_EQ(c["pose_valid"].get<bool>(), v("pose_valid") == 1) << "row " << i;
  const char* axes[] = {"x", "y", "z"};
  const char* qaxes[] = {"w", "x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    ASSERT_NEAR(c["hand_position"][k].get<double>(), v((std::string("hand_p") + axes[k]).c_str()), 1e-4) << "row " << i;
    ASSERT_NEAR(c["robot_position"][k].get<double>(), v((std::string("robot_p") + axes[k]).c_str()), 1e-4) << "row " << i;
  }
  for (int k = 0; k < 4; ++k) {
    ASSERT_NEAR(c["hand_orientation"][k].get<double>(), v((std::string("hand_q") + qaxes[k]).c_str()), 1e-5) << "row " << i;
    ASSERT_NEAR(c["robot_orientation"][k].get<double>(), v((std::string("robot_q") + qaxes[k]).c_str()), 1e-5) << "row " << i;
  }
}

}  // namespace midhmi::test
