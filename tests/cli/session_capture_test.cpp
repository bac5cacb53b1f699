// Captured sessions must not move the robot again (docs/protocols.md,
// "Sessions"): an authenticated session between replay and serve is
// captured byte for byte by a relay and sent later to a new serve with the
// same key: over TCP nothing is decoded (every frame is of another session),
// over UDP nothing once the capture is older than the freshness bound; a
// sender without sessions (old firmware) is told so by name.
#include <gtest/gtest.h>

#include <poll.h>

#include <atomic>
#include <deque>
#include <thread>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include "cli_loopback.hpp"
#include "fault_relay.hpp"
#include "loopback_port.hpp"
#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/hmac_sha256.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/online/command_reader.hpp"

namespace midhmi {
namespace {

using namespace test;
namespace auth = drivers::auth;
using Bytes = std::vector<std::uint8_t>;

std::string url(const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); }

struct Served {
  int exit = -1;
  std::string err;
  std::vector<nlohmann::json> commands;
};

// serve on three ports of `scheme` with `key`; the commands to a file.
Child start_serve(const char* scheme, const std::vector<int>& ports, const std::filesystem::path& key, const TempDir& dir,
                  const std::string& name, const std::vector<std::string>& extra) {
  std::vector<std::string> args{"serve",         "--model",  small_model(),           "--emg",   url(scheme, ports[0]),
                                "--hand-imu",    url(scheme, ports[1]),               "--forearm-imu", url(scheme, ports[2]),
                                "--commands",    "file://" + (dir / (name + ".jsonl")).string(), "--clock", "device",
                                "--merge-wait",  "5",        "--quiet",               "--key",   key.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return spawn_cli(args, dir / (name + ".err"));
}

Served finish(const Child& serve, const TempDir& dir, const std::string& name, const LinkKey& key) {
  Served r;
  r.exit = wait_child(serve, 60);
  r.err = test::read_file(dir / (name + ".err"));
  r.commands = commands_in(test::read_file(dir / (name + ".jsonl")), &key);
  return r;
}

// Reads what serve sends on `s` until it closes its end of the connection
// (it has read and judged everything sent before), or 10 s pass.
void wait_until_closed(int s) {
  for (pollfd p{s, POLLIN, 0}; ::poll(&p, 1, 10000) > 0;) {
    std::uint8_t drain[256];
    if (::recv(s, drain, sizeof drain, 0) <= 0) break;
  }
}

// The session of the challenge serve sends first on `s` (0 when none comes in 5 s).
std::uint64_t read_challenge(int s) {
  std::uint8_t c[auth::Challenge::kSize];
  std::size_t got = 0;
  for (pollfd p{s, POLLIN, 0}; got < sizeof c && ::poll(&p, 1, 5000) > 0;) {
    const ssize_t n = ::recv(s, c + got, sizeof c - got, 0);
    if (n <= 0) break;
    got += std::size_t(n);
  }
  return got == sizeof c ? auth::Challenge::decode(c).session : 0;
}

// Sends `bytes` as a new connection to `port` would, after reading the
// challenge (an attacker on the network sees it); returns that challenge's session.
std::uint64_t resend(int port, const Bytes& bytes) {
  const int s = connect_loopback(port, 500);
  EXPECT_GE(s, 0);
  const std::uint64_t session = read_challenge(s);
  EXPECT_NE(session, 0u) << "serve sent no challenge";
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::send(s, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n <= 0) break;
    done += std::size_t(n);
  }
  ::shutdown(s, SHUT_WR);
  wait_until_closed(s);
  ::close(s);
  return session;
}

// replay of `recording` to the three ports of `scheme`, with `key`.
CliResult replay_to(const std::filesystem::path& recording, const char* scheme, const std::vector<int>& ports, const std::string& speed,
                    const std::filesystem::path& key) {
  return run_cli("replay --recording " + recording.string() + " --emg " + url(scheme, ports[0]) + " --hand-imu " + url(scheme, ports[1]) +
                 " --forearm-imu " + url(scheme, ports[2]) + " --speed " + speed + " --key " + key.string());
}

class SessionCapture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("session-capture");
    io::write_recording(*dir_ / "r.h5", loopback_session());
    key_path_ = *dir_ / "link.key";
    write_key_file(key_path_, LinkKey::generate());
    key_ = new LinkKey(read_key_file(key_path_));
  }
  static void TearDownTestSuite() {
    delete key_;
    delete dir_;
  }
  static TempDir* dir_;
  static std::filesystem::path key_path_;
  static LinkKey* key_;
};
TempDir* SessionCapture::dir_ = nullptr;
std::filesystem::path SessionCapture::key_path_;
LinkKey* SessionCapture::key_ = nullptr;

TEST_F(SessionCapture, ATcpSessionCapturedAndSentToANewServeDecodesNothing) {
  TempDir dir("session-capture-tcp");
  // The genuine session, through three relays that record what replay sent.
  const std::vector<int> a = free_ports(3);
  const Child serve_a = start_serve("tcp-listen", a, key_path_, dir, "a", {});
  const ChildGuard guard_a{serve_a};
  FaultRelay re(FaultRelay::Protocol::tcp, a[0]), rh(FaultRelay::Protocol::tcp, a[1]), rf(FaultRelay::Protocol::tcp, a[2]);
  const auto replay = replay_to(*dir_ / "r.h5", "tcp", {re.port(), rh.port(), rf.port()}, "0", key_path_);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const Served genuine = finish(serve_a, dir, "a", *key_);
  ASSERT_EQ(genuine.exit, 0) << genuine.err;
  EXPECT_EQ(genuine.commands.size(), 749u) << genuine.err;
  re.stop(), rh.stop(), rf.stop();
  const Bytes emg = re.captured(), hand = rh.captured(), forearm = rf.captured();
  ASSERT_GT(emg.size(), 750u * auth::kOverhead);

  // The same bytes, later, to a new serve with the same key.
  const std::vector<int> b = free_ports(3);
  const Child serve_b = start_serve("tcp-listen", b, key_path_, dir, "b", {});
  const ChildGuard guard_b{serve_b};
  resend(b[0], emg);
  resend(b[1], hand);
  resend(b[2], forearm);
  ::kill(serve_b.pid, SIGTERM);  // serve has closed every connection: it has judged every byte
  const Served replayed = finish(serve_b, dir, "b", *key_);
  ASSERT_EQ(replayed.exit, 0) << replayed.err;
  EXPECT_EQ(replayed.commands.size(), 0u);
  EXPECT_EQ(summary_field(replayed.err, "windows"), 0);
  EXPECT_EQ(summary_field(replayed.err, "emg_samples"), 0);
  // Every frame serve read was of another session, counted as such (and
  // cost no HMAC); past two of the largest frames' worth, serve closed the
  // connection, as it does for any sender of nothing that verifies.
  for (const char* s : {"emg", "hand_imu", "forearm_imu"}) {
    const std::string p(s);
    EXPECT_GT(summary_field(replayed.err, p + "_wrong_session"), 90) << p;
    EXPECT_EQ(summary_field(replayed.err, p + "_authenticated"), 0) << p;
    for (const char* other : {"_replayed", "_bad_tag", "_wrong_link", "_stale"})
      EXPECT_EQ(summary_field(replayed.err, p + other), 0) << p << other;
    EXPECT_EQ(summary_field(replayed.err, p + "_closed_unverified"), 1) << p;
  }
}

TEST_F(SessionCapture, TheCapturedSessionWithTheNewSessionIdWrittenInFailsItsTags) {
  TempDir dir("session-capture-relabel");
  const std::vector<int> a = free_ports(3);
  const Child serve_a = start_serve("tcp-listen", a, key_path_, dir, "a", {});
  const ChildGuard guard_a{serve_a};
  FaultRelay re(FaultRelay::Protocol::tcp, a[0]);
  const auto replay = run_cli("replay --recording " + (*dir_ / "r.h5").string() + " --emg " + url("tcp", re.port()) + " --hand-imu " +
                              url("tcp", a[1]) + " --forearm-imu " + url("tcp", a[2]) + " --speed 0 --key " + key_path_.string());
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  ASSERT_EQ(finish(serve_a, dir, "a", *key_).exit, 0);
  re.stop();
  // An attacker connects, reads the new session's id, and writes it into every captured frame.
  const std::vector<int> b = free_ports(3);
  const Child serve_b = start_serve("tcp-listen", b, key_path_, dir, "b", {});
  const ChildGuard guard_b{serve_b};
  const int s = connect_loopback(b[0], 500);
  ASSERT_GE(s, 0);
  const std::uint64_t session = read_challenge(s);
  ASSERT_NE(session, 0u);
  Bytes relabelled = re.captured();
  for (std::size_t at = 0; at + auth::kHeaderSize <= relabelled.size();) {
    drivers::store_u64(relabelled.data() + at + 12, session);
    at += auth::kOverhead + drivers::load_u16(relabelled.data() + at + 6);
  }
  for (std::size_t done = 0; done < relabelled.size();) {  // until serve closes the connection
    const ssize_t n = ::send(s, relabelled.data() + done, relabelled.size() - done, MSG_NOSIGNAL);
    if (n <= 0) break;
    done += std::size_t(n);
  }
  ::shutdown(s, SHUT_WR);
  wait_until_closed(s);
  ::kill(serve_b.pid, SIGTERM);
  const Served r = finish(serve_b, dir, "b", *key_);
  ::close(s);
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.commands.size(), 0u);
  EXPECT_EQ(summary_field(r.err, "emg_samples"), 0);
  // Two of the largest frames' worth fail their tags, then serve closes the connection.
  EXPECT_GT(summary_field(r.err, "emg_bad_tag"), 0);
  EXPECT_EQ(summary_field(r.err, "emg_authenticated"), 0);
}

TEST_F(SessionCapture, AUdpSessionSentAgainAfterTheFreshnessBoundDecodesNothing) {
  TempDir dir("session-capture-udp");
  const std::vector<int> a{free_port(SOCK_DGRAM), free_port(SOCK_DGRAM), free_port(SOCK_DGRAM)};
  const Child serve_a = start_serve("udp", a, key_path_, dir, "a", {"--idle-exit", "1"});
  const ChildGuard guard_a{serve_a};
  for (int port : a) ASSERT_TRUE(wait_udp_bound(port)) << "serve did not bind udp port " << port;
  FaultRelay re(FaultRelay::Protocol::udp, a[0]), rh(FaultRelay::Protocol::udp, a[1]), rf(FaultRelay::Protocol::udp, a[2]);
  const auto replay = replay_to(*dir_ / "r.h5", "udp", {re.port(), rh.port(), rf.port()}, "1", key_path_);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const Served genuine = finish(serve_a, dir, "a", *key_);
  ASSERT_EQ(genuine.exit, 0) << genuine.err;
  EXPECT_GT(genuine.commands.size(), 700u) << genuine.err;
  re.stop(), rh.stop(), rf.stop();
  ASSERT_GT(re.counts().units, 700);

  // Past the freshness bound (1 s here), datagram by datagram, to a new serve.
  const std::vector<int> b{free_port(SOCK_DGRAM), free_port(SOCK_DGRAM), free_port(SOCK_DGRAM)};
  const Child serve_b = start_serve("udp", b, key_path_, dir, "b", {"--freshness", "1", "--duration", "6"});
  const ChildGuard guard_b{serve_b};
  for (int port : b) ASSERT_TRUE(wait_udp_bound(port)) << "serve did not bind udp port " << port;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the capture's newest frame is 1.5 s old: past the bound
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  for (int k = 0; k < 3; ++k) {
    const Bytes bytes = (k == 0 ? re : k == 1 ? rh : rf).captured();
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(std::uint16_t(b[std::size_t(k)]));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    for (std::size_t at = 0; at + auth::kHeaderSize <= bytes.size();) {
      const std::size_t n = auth::kOverhead + drivers::load_u16(bytes.data() + at + 6);
      ::sendto(s, bytes.data() + at, n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
      at += n;
      if (at % 64 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  ::close(s);
  const Served replayed = finish(serve_b, dir, "b", *key_);
  ASSERT_EQ(replayed.exit, 0) << replayed.err;
  EXPECT_EQ(replayed.commands.size(), 0u);
  EXPECT_EQ(summary_field(replayed.err, "emg_authenticated"), 0);
  EXPECT_GT(summary_field(replayed.err, "emg_stale"), 700);
  EXPECT_GT(summary_field(replayed.err, "hand_imu_stale"), 1000);
}

TEST_F(SessionCapture, EveryCommandsClientGetsTheCommandsInASessionOfItsOwn) {
  TempDir dir("session-commands");
  const std::vector<int> a = free_ports(4);
  std::vector<std::string> args{"serve", "--model", small_model(), "--emg", url("tcp-listen", a[0]), "--hand-imu", url("tcp-listen", a[1]),
                                "--forearm-imu", url("tcp-listen", a[2]), "--commands", url("tcp-listen", a[3]), "--clock", "device",
                                "--merge-wait", "5", "--quiet", "--key", key_path_.string()};
  const Child serve = spawn_cli(args, dir / "serve.err");
  const ChildGuard guard{serve};
  // Two robot-side clients with the key, and one with another key: each greets serve with its own session.
  write_key_file(dir / "other.key", LinkKey::generate());
  struct Client {
    explicit Client(online::CommandReader r) : reader(std::move(r)) {}
    online::CommandReader reader;  // used by its thread alone
    std::vector<nlohmann::json> lines;
    std::atomic<bool> up{false};
  };
  std::deque<Client> clients;
  clients.emplace_back(online::CommandReader(url("tcp", a[3]), *key_));
  clients.emplace_back(online::CommandReader(url("tcp", a[3]), *key_));
  clients.emplace_back(online::CommandReader(url("tcp", a[3]), read_key_file(dir / "other.key")));
  std::atomic<bool> done{false};
  std::vector<std::thread> readers;
  for (Client& c : clients)
    readers.emplace_back([&c, &done] {
      while (!done) {
        c.reader.read(std::chrono::milliseconds(20), [&](std::string_view l) { c.lines.push_back(nlohmann::json::parse(l)); });
        c.up = c.reader.connected();
      }
    });
  // The clients are connected and have greeted serve before the devices start.
  const auto all_up = [&] { return std::all_of(clients.begin(), clients.end(), [](const Client& c) { return c.up.load(); }); };
  for (int i = 0; i < 3000 && !all_up(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!all_up()) {
    done = true;
    for (auto& t : readers) t.join();
    FAIL() << "the commands clients did not connect";
  }
  const auto replay = run_cli("replay --recording " + (*dir_ / "r.h5").string() + " --emg " + url("tcp", a[0]) + " --hand-imu " +
                              url("tcp", a[1]) + " --forearm-imu " + url("tcp", a[2]) + " --speed 1 --key " + key_path_.string());
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const int exit = wait_child(serve, 60);
  done = true;
  for (auto& t : readers) t.join();
  const std::string err = test::read_file(dir / "serve.err");
  ASSERT_EQ(exit, 0) << err;
  EXPECT_EQ(clients[0].lines.size(), 749u) << err;
  EXPECT_EQ(clients[1].lines.size(), 749u) << err;
  EXPECT_EQ(clients[0].reader.auth_counters().rejected(), 0u);
  EXPECT_EQ(clients[0].reader.auth_counters().accepted, 749u);
  // With another key, the challenge goes out and serve signs in that session, with its own key: nothing verifies.
  EXPECT_EQ(clients[2].lines.size(), 0u);
  EXPECT_GT(clients[2].reader.auth_counters().bad_tag, 700u);
}

// A version 1 frame (the envelope before sessions), as an old device's firmware sends it.
Bytes version1_frame(const LinkKey& key, std::uint32_t link, auth::Content content, std::uint64_t counter, const Bytes& payload) {
  Bytes f{0x4D, 0x48, 0x41, 0x55, 1, std::uint8_t(content), 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  drivers::store_u16(f.data() + 6, std::uint16_t(payload.size()));
  drivers::store_u32(f.data() + 8, link);
  drivers::store_u64(f.data() + 12, counter);
  f.insert(f.end(), payload.begin(), payload.end());
  const auto tag = drivers::HmacSha256(key.bytes()).mac(f);
  f.insert(f.end(), tag.begin(), tag.begin() + 16);
  return f;
}

TEST_F(SessionCapture, ASenderWithoutSessionsIsToldSoByName) {
  TempDir dir("session-old-firmware");
  const std::vector<int> a = free_ports(3);
  const Child serve = start_serve("tcp-listen", a, key_path_, dir, "old", {});
  const ChildGuard guard{serve};
  drivers::armband::Header h;
  h.samples = 8;
  h.channels = 8;
  Bytes frames;
  for (std::uint64_t k = 0; k < 20; ++k) {
    h.sequence = std::uint32_t(k);
    const Bytes f = version1_frame(*key_, auth::links::emg, auth::Content::armband, 1000 + k,
                                   drivers::armband::encode_frame(h, Bytes(h.payload_size(), 0)));
    frames.insert(frames.end(), f.begin(), f.end());
  }
  // The old firmware sends at once, without reading the challenge.
  const int s = connect_loopback(a[0], 500);
  ASSERT_GE(s, 0);
  EXPECT_EQ(::send(s, frames.data(), frames.size(), MSG_NOSIGNAL), ssize_t(frames.size()));
  ::shutdown(s, SHUT_WR);
  wait_until_closed(s);  // serve's challenge, then its end of the connection
  ::kill(serve.pid, SIGTERM);
  const Served r = finish(serve, dir, "old", *key_);
  ::close(s);
  ASSERT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(summary_field(r.err, "emg_wrong_version"), 20);
  EXPECT_EQ(summary_field(r.err, "emg_unauthenticated"), 0);  // the plain frames inside are the envelopes' rejection
  EXPECT_NE(r.err.find("authenticated frames of version 1, without sessions"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Update the device's firmware"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace midhmi
