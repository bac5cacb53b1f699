// Authenticated links end to end: midhmi replay --key into midhmi serve
// --key, and what an attacker on the links can do. With keys, no forged,
// replayed, spliced or stripped frame changes a command (an attacked run
// gives the clean run's commands, and decode's), the rejections are counted
// per reason, a flood of forged datagrams changes nothing, and a commands
// client that never reads holds up nothing.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <random>

#include "cli_loopback.hpp"
#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi {
namespace {

using namespace test;
using nlohmann::json;
std::string model() { return small_model(); }
io::Recording session() { return loopback_session(); }
double field(const std::string& text, const std::string& key) { return summary_field(text, key); }
io::CsvTable decode(const std::filesystem::path& recording, const TempDir& dir) { return decode_with_small_model(recording, dir); }
namespace auth = drivers::auth;
using Bytes = std::vector<std::uint8_t>;
constexpr std::uint64_t kTestSession = 0x1122334455667788;  // one session for every frame a test signs

LinkKey new_key(const std::filesystem::path& p) {
  write_key_file(p, LinkKey::generate());
  return read_key_file(p);
}

Bytes read_bytes(const std::filesystem::path& p) {
  const std::string s = test::read_file(p);
  return Bytes(s.begin(), s.end());
}
void write_bytes(const std::filesystem::path& p, const Bytes& b) { test::write_file(p, std::string(b.begin(), b.end())); }
void append(Bytes& to, std::span<const std::uint8_t> from) { to.insert(to.end(), from.begin(), from.end()); }

// The authenticated frames of a capture, as replay writes them: back to back.
std::vector<Bytes> envelopes(const Bytes& capture) {
  std::vector<Bytes> out;
  for (std::size_t at = 0; at + auth::kHeaderSize <= capture.size();) {
    const std::size_t size = auth::kOverhead + drivers::load_u16(capture.data() + at + 6);
    out.emplace_back(capture.begin() + std::ptrdiff_t(at), capture.begin() + std::ptrdiff_t(at + size));
    at += size;
  }
  return out;
}
std::span<const std::uint8_t> payload_of(const Bytes& envelope) {
  return std::span(envelope).subspan(auth::kHeaderSize, envelope.size() - auth::kOverhead);
}
std::uint64_t counter_of(const Bytes& envelope) { return drivers::load_u64(envelope.data() + 12); }

// A JSON command without its latency, which differs from run to run.
std::vector<std::string> without_latency(const std::vector<json>& commands) {
  std::vector<std::string> out;
  for (json c : commands) {
    c.erase("latency_s");
    out.push_back(c.dump());
  }
  return out;
}

// The three links of a session, captured by replay into files.
struct Capture {
  std::filesystem::path emg, hand, forearm;
};

Capture capture(const std::filesystem::path& recording, const test::TempDir& dir, const std::string& name, const std::string& key_args) {
  Capture c{dir / (name + "_emg.bin"), dir / (name + "_hand.bin"), dir / (name + "_forearm.bin")};
  const auto r = test::run_cli("replay --recording " + recording.string() + " --emg file://" + c.emg.string() + " --hand-imu file://" +
                               c.hand.string() + " --forearm-imu file://" + c.forearm.string() + " --speed 0 " + key_args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return c;
}

struct Served {
  int exit = -1;
  std::string err;
  std::vector<json> commands;
  auth::VerifierCounters commands_verified;
};

// serve on the files of a capture; the commands go to a file, verified with `commands_key`.
Served serve_files(const Capture& c, const test::TempDir& dir, const std::vector<std::string>& extra, const LinkKey* commands_key) {
  std::vector<std::string> args{"serve", "--model", model(), "--emg", "file://" + c.emg.string(), "--hand-imu", "file://" + c.hand.string(),
                                "--forearm-imu", "file://" + c.forearm.string(), "--commands", "file://" + (dir / "commands.out").string(),
                                "--clock", "device", "--merge-wait", "5", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const Child serve = spawn_cli(args, dir / "serve_files.err");
  Served s;
  s.exit = wait_child(serve, 60);
  s.err = test::read_file(dir / "serve_files.err");
  s.commands = commands_in(test::read_file(dir / "commands.out"), commands_key, &s.commands_verified);
  return s;
}

class AuthLoopback : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("auth-loopback");
    io::write_recording(*dir_ / "r.h5", session());
    expected_ = new io::CsvTable(decode(*dir_ / "r.h5", *dir_));
    key_path_ = *dir_ / "link.key";
    key_ = new LinkKey(new_key(key_path_));
    other_ = new LinkKey(new_key(*dir_ / "other.key"));
  }
  static void TearDownTestSuite() {
    delete expected_;
    delete key_;
    delete other_;
    delete dir_;
  }
  static std::filesystem::path recording() { return *dir_ / "r.h5"; }
  static void expect_decodes(const std::vector<json>& commands, const std::string& context) {
    ASSERT_EQ(commands.size(), expected_->rows()) << context << first_difference(*expected_, commands);
    for (std::size_t i = 0; i < commands.size(); ++i) {
      expect_same(*expected_, i, commands[i]);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }

  static test::TempDir* dir_;
  static io::CsvTable* expected_;
  static std::filesystem::path key_path_;
  static LinkKey *key_, *other_;
};
test::TempDir* AuthLoopback::dir_ = nullptr;
io::CsvTable* AuthLoopback::expected_ = nullptr;
std::filesystem::path AuthLoopback::key_path_;
LinkKey* AuthLoopback::key_ = nullptr;
LinkKey* AuthLoopback::other_ = nullptr;

TEST_F(AuthLoopback, SignedLinksGiveTheCommandsDecodeComputes) {
  test::TempDir dir("auth-tcp");
  const Loopback run = run_loopback(recording(), dir, "--key " + key_path_.string(), {"--key", key_path_.string()}, {}, key_);
  ASSERT_EQ(run.replay.exit_code, 0) << run.replay.err;
  ASSERT_EQ(run.serve_exit, 0) << run.serve_err;
  RecordProperty("serve_peak_rss_kib", std::to_string(run.serve_peak_rss_kib));  // docs/protocols.md, "Under load"
  expect_decodes(run.commands, run.serve_err);
  EXPECT_EQ(run.commands_rejected.accepted, run.commands.size());  // every command came signed
  EXPECT_EQ(run.commands_rejected.rejected(), 0u);
  EXPECT_EQ(field(run.serve_err, "emg_authenticated"), 750);
  EXPECT_EQ(field(run.serve_err, "hand_imu_authenticated"), 1201);  // the GET_CONFIG reply and 1200 samples
  EXPECT_EQ(field(run.serve_err, "forearm_imu_authenticated"), 1201);
  for (const char* s : {"emg", "hand_imu", "forearm_imu"})
    for (const char* r : {"bad_tag", "replayed", "wrong_link", "wrong_version", "malformed", "unauthenticated", "wrong_session", "stale"})
      EXPECT_EQ(field(run.serve_err, std::string(s) + "_" + r), 0) << s << " " << r;
  EXPECT_EQ(run.serve_err.find("authentication is off"), std::string::npos) << run.serve_err;
}

TEST_F(AuthLoopback, ForgedReplayedSplicedAndStrippedFramesChangeNoCommand) {
  test::TempDir dir("auth-attack");
  const Capture clean = capture(recording(), dir, "clean", "--key " + key_path_.string());
  const Served reference = serve_files(clean, dir, {"--key", key_path_.string()}, key_);
  ASSERT_EQ(reference.exit, 0) << reference.err;
  expect_decodes(reference.commands, reference.err);
  if (HasFatalFailure()) return;

  const std::vector<Bytes> emg = envelopes(read_bytes(clean.emg)), hand = envelopes(read_bytes(clean.hand)),
                           forearm = envelopes(read_bytes(clean.forearm));
  ASSERT_EQ(emg.size(), 750u);
  ASSERT_EQ(hand.size(), 1201u);
  // What would change the commands if it got through.
  const auto louder_emg = [](std::span<const std::uint8_t> frame) {  // the same frame, 50 times the amplitude
    const drivers::armband::FrameView v = drivers::armband::view(frame);
    std::vector<double> values;
    for (std::size_t s = 0; s < v.header.samples; ++s)
      for (std::size_t c = 0; c < v.header.channels; ++c) values.push_back(50 * v.value(s, c));
    return drivers::armband::encode_frame(v.header, drivers::armband::pack_values(v.header.format, v.header.scale, values));
  };
  Bytes gyro_only(4);  // a configuration reply that would make the legitimate data frames undecodable
  drivers::store_u32(gyro_only.data(),
                     drivers::lpbus::Config::make({drivers::lpbus::Field::gyro}, 400, false).register_value());
  const Bytes plain_config = drivers::lpbus::encode_frame(1, std::uint16_t(drivers::lpbus::Command::get_config), gyro_only);

  struct Attack {
    long forged = 0, replayed = 0, spliced = 0, plain = 0, stripped = 0;
  };
  std::mt19937 rng(11);
  // Every 25th frame, after it: a forged frame, an old one again, one of
  // another link, a plain frame, garbage, and a frame without its tag.
  const auto attack = [&](const std::vector<Bytes>& frames, const std::vector<Bytes>& other_link, std::uint32_t link,
                          auth::Content content, auto&& forge_payload, Attack& a) {
    Bytes out;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      append(out, frames[i]);
      if (i % 25 != 24 || i + 1 == frames.size()) continue;
      auth::Signer forger(*other_, link, content, kTestSession, auth::Counting::sequence, counter_of(frames[i]) + 1);
      append(out, forger.sign(forge_payload(payload_of(frames[i]))));
      ++a.forged;
      append(out, frames[i - 10]);
      ++a.replayed;
      append(out, other_link[std::min(i, other_link.size() - 1)]);
      ++a.spliced;
      append(out, forge_payload(payload_of(frames[i + 1])));  // the next frame's content, unauthenticated
      ++a.plain;
      for (int k = 0; k < 40; ++k) out.push_back(std::uint8_t(rng() % 0x30));  // garbage that starts no frame
      const Bytes& next = frames[i + 1];
      append(out, std::span(next).first(next.size() - auth::kTagSize));  // the next frame, its tag stripped
      ++a.stripped;
    }
    for (const auto& f : frames) append(out, f);  // and the whole capture again, replayed after the session
    a.replayed += long(frames.size());
    return out;
  };
  Attack ae, ah, af;
  const auto louder = [&](std::span<const std::uint8_t> p) { return louder_emg(p); };
  const auto reconfigure = [&](std::span<const std::uint8_t>) { return plain_config; };
  const Capture attacked{dir / "attacked_emg.bin", dir / "attacked_hand.bin", dir / "attacked_forearm.bin"};
  write_bytes(attacked.emg, attack(emg, hand, auth::links::emg, auth::Content::armband, louder, ae));
  write_bytes(attacked.hand, attack(hand, forearm, auth::links::hand_imu, auth::Content::lpbus, reconfigure, ah));
  write_bytes(attacked.forearm, attack(forearm, hand, auth::links::forearm_imu, auth::Content::lpbus, reconfigure, af));
  ASSERT_EQ(ae.forged, 29);

  const Served run = serve_files(attacked, dir, {"--key", key_path_.string()}, key_);
  ASSERT_EQ(run.exit, 0) << run.err;
  EXPECT_EQ(without_latency(run.commands), without_latency(reference.commands));
  for (const auto& [s, a, n] : {std::tuple{"emg", ae, 750}, std::tuple{"hand_imu", ah, 1201}, std::tuple{"forearm_imu", af, 1201}}) {
    const std::string p(s);
    EXPECT_EQ(field(run.err, p + "_authenticated"), n) << p;
    EXPECT_EQ(field(run.err, p + "_bad_tag"), a.forged + a.stripped) << p;  // a stripped tag: the next bytes fail as its tag
    EXPECT_EQ(field(run.err, p + "_replayed"), a.replayed) << p;
    EXPECT_EQ(field(run.err, p + "_wrong_link"), a.spliced) << p;
    EXPECT_EQ(field(run.err, p + "_unauthenticated"), a.plain) << p;
    EXPECT_EQ(field(run.err, p + "_wrong_version") + field(run.err, p + "_malformed"), 0) << p;
    EXPECT_EQ(field(run.err, p + "_lost"), 0) << p;
  }
}

TEST_F(AuthLoopback, SendersWithoutTheKeyGetNothingDecoded) {
  test::TempDir dir("auth-downgrade");
  for (const auto& [name, replay_key, reason] : {std::tuple{"plain", std::string(), "unauthenticated"},
                                                 std::tuple{"wrong_key", " --key " + (*dir_ / "other.key").string(), "bad_tag"}}) {
    const Capture c = capture(recording(), dir, name, replay_key);
    const Served run = serve_files(c, dir, {"--key", key_path_.string()}, key_);
    ASSERT_EQ(run.exit, 0) << run.err;
    EXPECT_EQ(run.commands.size(), 0u) << name;
    EXPECT_EQ(field(run.err, "emg_samples"), 0) << name;
    EXPECT_EQ(field(run.err, "hand_imu_samples"), 0) << name;
    EXPECT_EQ(field(run.err, std::string("emg_") + reason), 750) << name;
    EXPECT_EQ(field(run.err, std::string("hand_imu_") + reason), 1201) << name;
    EXPECT_EQ(field(run.err, std::string("forearm_imu_") + reason), 1201) << name;
  }
  // Without a key, serve says so once, at the start.
  const Capture plain{dir / "plain_emg.bin", dir / "plain_hand.bin", dir / "plain_forearm.bin"};
  const Served open = serve_files(plain, dir, {}, nullptr);
  ASSERT_EQ(open.exit, 0) << open.err;
  expect_decodes(open.commands, open.err);
  const std::string notice = "midhmi serve: authentication is off for emg, hand_imu, forearm_imu";
  const auto first = open.err.find(notice);
  EXPECT_NE(first, std::string::npos) << open.err;
  EXPECT_EQ(open.err.find("authentication is off", first + notice.size()), std::string::npos) << open.err;
}

TEST_F(AuthLoopback, KeyFilesOthersMayReadAreRefused) {
  test::TempDir dir("auth-perms");
  const auto loose = dir / "loose.key";
  write_key_file(loose, LinkKey::generate());
  ::chmod(loose.c_str(), 0644);
  const auto r = test::run_cli("replay --recording " + recording().string() + " --emg file://" + (dir / "e.bin").string() + " --key " +
                               loose.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("key file '" + loose.string() + "': mode 0644 lets the group or others read it"), std::string::npos) << r.err;
  const auto s = test::run_cli("serve --model " + model() + " --emg file://" + (dir / "e.bin").string() + " --hand-imu file://" +
                               (dir / "e.bin").string() + " --commands file://" + (dir / "c").string() + " --emg-key " + loose.string());
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("chmod 600 " + loose.string()), std::string::npos) << s.err;
}

TEST(Keygen, WritesAnOwnerOnlyKeyFileAndNeverOverwritesOne) {
  test::TempDir dir("keygen");
  const auto p = dir / "k";
  const auto r = test::run_cli("keygen --out " + p.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const LinkKey first = read_key_file(p);
  const auto again = test::run_cli("keygen --out " + p.string());
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("exists already"), std::string::npos) << again.err;
  const LinkKey kept = read_key_file(p);
  EXPECT_TRUE(std::equal(kept.bytes().begin(), kept.bytes().end(), first.bytes().begin()));
  EXPECT_EQ(test::run_cli("keygen").exit_code, 2);  // --out is required
}

// Passes one link from replay on to serve and puts `per_frame` forged
// frames (signed with another key) after every frame it passes on: a flood
// at that many times the device's rate, in the link itself, as a sender on
// the path would inject it. TCP loses nothing, so the legitimate commands
// must be exactly decode's.
class Injector {
 public:
  Injector(int serve_port, const LinkKey& forger_key, std::uint32_t link, auth::Content content, const Bytes& forged_payload,
           int per_frame)
      : listener_(::socket(AF_INET, SOCK_STREAM, 0)), forger_key_(forger_key), link_(link), content_(content), payload_(forged_payload) {
    per_frame_ = per_frame;
    port_ = bind_loopback(listener_);
    EXPECT_GT(port_, 0);
    EXPECT_EQ(::listen(listener_, 1), 0);
    thread_ = std::thread([this, serve_port] { run(serve_port); });
  }
  ~Injector() {
    ::shutdown(listener_, SHUT_RDWR);
    if (thread_.joinable()) thread_.join();
    ::close(listener_);
  }
  int port() const { return port_; }
  long forged() {
    if (thread_.joinable()) thread_.join();
    return forged_;
  }

 private:
  void run(int serve_port) {
    pollfd p{listener_, POLLIN, 0};
    if (::poll(&p, 1, 60000) <= 0) return;
    const int in = ::accept(listener_, nullptr, nullptr);
    const int out = connect_loopback(serve_port, 1000);
    // serve's challenge goes on to replay; the forger, on the path, reads
    // the session from it and signs in it (without the key).
    std::uint8_t challenge[auth::Challenge::kSize];
    for (std::size_t got = 0; out >= 0 && got < sizeof challenge;) {
      const ssize_t n = ::recv(out, challenge + got, sizeof challenge - got, 0);
      if (n <= 0) break;
      got += std::size_t(n);
    }
    ::send(in, challenge, sizeof challenge, MSG_NOSIGNAL);
    auth::Signer forger(forger_key_, link_, content_, auth::Challenge::decode(challenge).session, auth::Counting::sequence, 1'000'000'000);
    for (int k = 0; k < per_frame_; ++k) append(batch_, forger.sign(payload_));
    Bytes pending;
    std::uint8_t buf[65536];
    const auto send_all = [&](std::span<const std::uint8_t> b) {
      for (std::size_t done = 0; done < b.size();) {
        const ssize_t n = ::send(out, b.data() + done, b.size() - done, MSG_NOSIGNAL);
        if (n <= 0) return;
        done += std::size_t(n);
      }
    };
    for (ssize_t n; out >= 0 && (n = ::recv(in, buf, sizeof buf, 0)) > 0;) {
      pending.insert(pending.end(), buf, buf + n);
      std::size_t at = 0;
      while (pending.size() - at >= auth::kHeaderSize) {
        const std::size_t size = auth::kOverhead + drivers::load_u16(pending.data() + at + 6);
        if (pending.size() - at < size) break;
        send_all(std::span(pending).subspan(at, size));
        send_all(batch_);
        forged_ += per_frame_;
        at += size;
      }
      pending.erase(pending.begin(), pending.begin() + std::ptrdiff_t(at));
    }
    ::close(in);
    if (out >= 0) ::close(out);
  }

  int listener_, port_ = 0, per_frame_ = 0;
  const LinkKey& forger_key_;
  std::uint32_t link_;
  auth::Content content_;
  Bytes payload_;
  Bytes batch_;
  long forged_ = 0;
  std::thread thread_;
};

TEST_F(AuthLoopback, AFloodAtAHundredTimesTheDeviceRateChangesNoCommand) {
  test::TempDir dir("auth-flood");
  const std::vector<int> ports = free_ports(3);
  const int pe = ports[0], ph = ports[1], pf = ports[2];
  const auto url = [](const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); };
  Collector collector(true);
  const Child serve = spawn_cli({"serve", "--model", model(), "--emg", url("tcp-listen", pe), "--hand-imu", url("tcp-listen", ph),
                                 "--forearm-imu", url("tcp-listen", pf), "--commands", url("tcp", collector.port()), "--clock", "device",
                                 "--merge-wait", "5", "--quiet", "--key", key_path_.string()},
                                dir / "serve.err");
  const ChildGuard guard{serve};
  drivers::armband::Header h;  // what a forger sends: plausible device frames
  h.samples = 8;
  h.channels = 8;
  const Bytes emg_frame = drivers::armband::encode_frame(h, Bytes(h.payload_size(), 0x41));
  const Bytes imu_frame = drivers::lpbus::encode_frame(1, 9, Bytes(4 + 10 * 4, 0x3F));
  Injector ie(pe, *other_, auth::links::emg, auth::Content::armband, emg_frame, 100);
  Injector ih(ph, *other_, auth::links::hand_imu, auth::Content::lpbus, imu_frame, 100);
  Injector iff(pf, *other_, auth::links::forearm_imu, auth::Content::lpbus, imu_frame, 100);
  // At the devices' own pace (--speed 1): 250 sEMG frames and 2 x 400 IMU frames a second, each followed by 100 forged ones.
  const auto replay = test::run_cli("replay --recording " + recording().string() + " --emg " + url("tcp", ie.port()) + " --hand-imu " +
                                    url("tcp", ih.port()) + " --forearm-imu " + url("tcp", iff.port()) + " --speed 1 --key " +
                                    key_path_.string());
  long peak_rss_kib = 0;
  const int exit = wait_child(serve, 60, &peak_rss_kib);
  const std::string err = test::read_file(dir / "serve.err");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  ASSERT_EQ(exit, 0) << err;
  RecordProperty("serve_peak_rss_kib", std::to_string(peak_rss_kib));
  EXPECT_EQ(ie.forged(), 75000);
  EXPECT_EQ(field(err, "emg_bad_tag"), 75000);
  EXPECT_EQ(field(err, "hand_imu_bad_tag"), ih.forged());
  EXPECT_EQ(field(err, "forearm_imu_bad_tag"), iff.forged());
  EXPECT_EQ(ih.forged(), 120100);
  for (const char* s : {"emg", "hand_imu", "forearm_imu"}) EXPECT_EQ(field(err, std::string(s) + "_lost"), 0) << s;
  expect_decodes(collector.lines(key_), err);
}

TEST_F(AuthLoopback, AConnectionWithNothingThatVerifiesGivesWayToTheDevice) {
  test::TempDir dir("auth-intruder");
  const std::vector<int> ports = free_ports(3);
  const auto url = [](const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); };
  Collector collector(true);
  const Child serve = spawn_cli({"serve", "--model", model(), "--emg", url("tcp-listen", ports[0]), "--hand-imu",
                                 url("tcp-listen", ports[1]), "--forearm-imu", url("tcp-listen", ports[2]), "--commands",
                                 url("tcp", collector.port()), "--clock", "device", "--merge-wait", "5", "--quiet", "--key",
                                 key_path_.string()},
                                dir / "serve.err");
  const ChildGuard guard{serve};
  // An intruder takes the sEMG port before the armband and sends forged frames, as fast as it can, until it is closed.
  const int intruder = connect_loopback(ports[0], 500);
  ASSERT_GE(intruder, 0);
  std::atomic<long> forged{0};
  std::thread flood([&] {
    auth::Signer forger(*other_, auth::links::emg, auth::Content::armband, kTestSession, auth::Counting::sequence, 1);
    drivers::armband::Header h;
    h.samples = 8;
    h.channels = 8;
    const Bytes frame = drivers::armband::encode_frame(h, Bytes(h.payload_size(), 0x41));
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < end) {
      const Bytes f = forger.sign(frame);
      if (::send(intruder, f.data(), f.size(), MSG_NOSIGNAL) <= 0) break;  // serve closed it
      ++forged;
    }
  });
  // The intruder connected first, so serve serves it first; replay starts once its flood runs.
  for (int i = 0; i < 3000 && forged < 10; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto replay = test::run_cli("replay --recording " + recording().string() + " --emg " + url("tcp", ports[0]) + " --hand-imu " +
                                    url("tcp", ports[1]) + " --forearm-imu " + url("tcp", ports[2]) + " --speed 0 --key " +
                                    key_path_.string());
  const int exit = wait_child(serve, 60);
  flood.join();
  ::close(intruder);
  const std::string err = test::read_file(dir / "serve.err");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  ASSERT_EQ(exit, 0) << err;
  EXPECT_EQ(field(err, "emg_closed_unverified"), 1) << err;
  // Two 16 KiB frames' worth of 340-byte forgeries, at least; the intruder
  // never read its challenge, so they are of another session.
  EXPECT_GT(field(err, "emg_wrong_session"), 90);
  EXPECT_NE(err.find("closed a connection that sent"), std::string::npos) << err;
  EXPECT_EQ(field(err, "emg_authenticated"), 750);
  expect_decodes(collector.lines(key_), err);
}

TEST_F(AuthLoopback, ACommandsClientThatNeverReadsHoldsUpNothing) {
  test::TempDir dir("auth-stalled");
  const std::vector<int> ports = free_ports(4);
  const int pe = ports[0], ph = ports[1], pf = ports[2], pc = ports[3];
  const auto url = [](const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); };
  const Child serve = spawn_cli({"serve", "--model", model(), "--emg", url("tcp-listen", pe), "--hand-imu", url("tcp-listen", ph),
                                 "--forearm-imu", url("tcp-listen", pf), "--commands", url("tcp-listen", pc) + "?queue=262144", "--clock",
                                 "device", "--merge-wait", "5", "--quiet", "--key", key_path_.string()},
                                dir / "serve.err");
  const ChildGuard guard{serve};
  const int stalled = connect_loopback(pc, 500, 4096);  // connects, begins its session and never reads
  const int reader = connect_loopback(pc, 500);
  ASSERT_GE(stalled, 0) << test::read_file(dir / "serve.err");
  ASSERT_GE(reader, 0);
  const std::uint64_t session = auth::new_session_id();
  send_commands_challenge(stalled, auth::new_session_id());
  send_commands_challenge(reader, session);
  std::string received;
  std::thread read([&] {
    char buf[65536];
    for (ssize_t n; (n = ::recv(reader, buf, sizeof buf, 0)) > 0;) received.append(buf, std::size_t(n));
  });
  // At the devices' pace, 256 KiB of queue are seconds of commands: the
  // reading client keeps up however late its thread runs on a busy machine,
  // while the stalled one overflows its queue within the session.
  const auto replay = test::run_cli("replay --recording " + recording().string() + " --emg " + url("tcp", pe) + " --hand-imu " +
                                    url("tcp", ph) + " --forearm-imu " + url("tcp", pf) + " --speed 1 --key " + key_path_.string());
  long peak_rss_kib = 0;
  const int exit = wait_child(serve, 30, &peak_rss_kib);  // serve would wait forever for the stalled client if it blocked on it
  read.join();
  ::close(stalled);
  ::close(reader);
  const std::string err = test::read_file(dir / "serve.err");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  ASSERT_EQ(exit, 0) << err;
  RecordProperty("serve_peak_rss_kib", std::to_string(peak_rss_kib));
  RecordProperty("commands_dropped", std::to_string(long(field(err, "commands_dropped"))));
  EXPECT_GT(field(err, "commands_dropped"), 100);  // what the stalled client missed: most of the 749
  auth::VerifierCounters verified;
  expect_decodes(commands_in(received, key_, &verified, session), err);  // the reading client missed nothing
  EXPECT_EQ(verified.rejected(), 0u);
}

}  // namespace
}  // namespace midhmi
