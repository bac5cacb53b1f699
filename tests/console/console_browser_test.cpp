// The console in a real browser: headless Chromium opens the page that
// serve, record and console serve (no network beyond the loopback), and
// the test reads what the page shows. Skipped where no Chromium is
// installed (Debian: apt-get install chromium).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <thread>

#include "cli_loopback.hpp"
#include "headless_browser.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi_test.hpp"
// After Eigen: <resolv.h>, which httplib.h includes, defines _res, a name Eigen uses.
#include <httplib.h>

namespace midhmi::test {
namespace {

using namespace std::chrono_literals;

std::string url(const char* scheme, int port) { return std::string(scheme) + "://127.0.0.1:" + std::to_string(port); }

long updates(HeadlessBrowser& b) { return std::stol(b.evaluate("document.body.dataset.updates || '0'").get<std::string>()); }

// Frames the page counted over `span`, per second.
double update_rate(HeadlessBrowser& b, std::chrono::milliseconds span) {
  const long u0 = updates(b);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(span);
  const long u1 = updates(b);
  return double(u1 - u0) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class ConsoleBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("console-browser");
    io::write_recording(*dir_ / "devices.h5", loopback_session(7.0));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    chromium_ = find_chromium();
    if (chromium_.empty())
      GTEST_SKIP() << "no chromium or chromium-browser on the PATH (Debian: apt-get install chromium; or set MIDHMI_CHROMIUM): "
                      "the console was not checked in a browser";
  }
  CliResult replay(const std::vector<int>& p) const {
    return run_cli("replay --recording " + (*dir_ / "devices.h5").string() + " --emg " + url("tcp", p[0]) + " --hand-imu " +
                   url("tcp", p[1]) + " --forearm-imu " + url("tcp", p[2]) + " --speed 1");
  }
  std::vector<std::string> serve_args(const std::vector<int>& p, const std::string& commands) const {
    return {"serve", "--model", small_model(), "--emg", url("tcp-listen", p[0]), "--hand-imu", url("tcp-listen", p[1]),
            "--forearm-imu", url("tcp-listen", p[2]), "--commands", commands, "--quiet"};
  }
  static TempDir* dir_;
  std::string chromium_;
};
TempDir* ConsoleBrowser::dir_ = nullptr;

TEST_F(ConsoleBrowser, ServeShowsTheDecodingLiveAtTheWindowRate) {
  const std::vector<int> p = free_ports(4);
  auto args = serve_args(p, "file://" + (*dir_ / "c.jsonl").string());
  args.insert(args.end(), {"--console", "127.0.0.1:" + std::to_string(p[3])});
  const Child serve = spawn_cli(args, *dir_ / "serve.err");
  ChildGuard guard{serve};
  HeadlessBrowser b(chromium_, dir_->path());
  // serve listens for the page before the devices connect.
  for (int i = 0; i < 100 && read_file(*dir_ / "serve.err").find("console at") == std::string::npos; ++i) std::this_thread::sleep_for(50ms);
  b.open(url("http", p[3]) + "/");
  ASSERT_TRUE(b.wait_for("document.body.dataset.connected === '1'", 10s)) << read_file(*dir_ / "serve.err");
  std::thread devices([&] { replay(p); });
  ASSERT_TRUE(b.wait_for("Number(document.body.dataset.updates) > 10", 10s));
  // The small model decides every 8 samples at 2 kHz: 250 commands a
  // second, each one an update (the default's 26.7 a second is far below).
  const double rate = update_rate(b, 2000ms);
  EXPECT_GE(rate, 20.0);
  EXPECT_TRUE(b.wait_for("document.querySelectorAll('#links-body tr').length === 3", 3s)) << "a row per link";
  const std::string gesture = b.evaluate("document.getElementById('gesture').textContent").get<std::string>();
  EXPECT_TRUE(std::find(std::begin(kSmallModelClasses), std::end(kSmallModelClasses), gesture) != std::end(kSmallModelClasses)) << gesture;
  EXPECT_EQ(b.evaluate("document.getElementById('plot-energy').width > 0"), true);
  EXPECT_EQ(b.evaluate("document.getElementById('panel-cue').hidden || getComputedStyle(document.getElementById('panel-cue')).display === 'none'"),
            true)
      << "no cues while decoding";
  devices.join();
  EXPECT_EQ(wait_child(serve, 30), 0) << read_file(*dir_ / "serve.err");
  // Every command reached the page, none missed.
  const std::string commands = read_file(*dir_ / "c.jsonl");
  const long sent = long(std::count(commands.begin(), commands.end(), '\n'));
  EXPECT_GT(sent, 1000);
  EXPECT_EQ(updates(b), sent);
  EXPECT_EQ(b.evaluate("document.getElementById('missed').hidden"), true);
}

TEST_F(ConsoleBrowser, TheCuesOfAProtocolAppearInOrder) {
  write_file(*dir_ / "four.json", R"({"name":"four","gestures":["CG","SG","LG","HG"],"hold_s":0.6,"rest_s":0.3,"lead_in_s":0.5})");
  const std::vector<int> p = free_ports(4);
  const Child record = spawn_cli({"record", "--protocol", (*dir_ / "four.json").string(), "--emg", url("tcp-listen", p[0]), "--hand-imu",
                                  url("tcp-listen", p[1]), "--forearm-imu", url("tcp-listen", p[2]), "--out", (*dir_ / "r.h5").string(),
                                  "--emg-channels", "8", "--console", "127.0.0.1:" + std::to_string(p[3])},
                                 *dir_ / "record.err");
  ChildGuard guard{record};
  HeadlessBrowser b(chromium_, dir_->path());
  for (int i = 0; i < 100 && read_file(*dir_ / "record.err").find("console at") == std::string::npos; ++i) std::this_thread::sleep_for(50ms);
  b.open(url("http", p[3]) + "/");
  ASSERT_TRUE(b.wait_for("document.body.dataset.connected === '1'", 10s)) << read_file(*dir_ / "record.err");
  EXPECT_TRUE(b.wait_for("!document.getElementById('panel-cue').hidden", 5s)) << "the cue panel shows while recording";
  std::thread devices([&] { replay(p); });
  EXPECT_TRUE(b.wait_for("document.querySelectorAll('li.cue-log').length >= 4", 20s)) << read_file(*dir_ / "record.err");
  const auto shown = b.evaluate("[...document.querySelectorAll('li.cue-log')].map(e => e.textContent)");
  EXPECT_EQ(shown, nlohmann::json({"CG", "SG", "LG", "HG"})) << shown.dump();
  devices.join();
  EXPECT_EQ(wait_child(record, 30), 0) << read_file(*dir_ / "record.err");
  EXPECT_EQ(io::read_recording(*dir_ / "r.h5").labels->size(), 9u);
}

TEST_F(ConsoleBrowser, AWrongTokenIsRefused) {
  const std::vector<int> p = free_ports(2);
  const std::string token = "f00dfeedf00dfeedf00dfeedf00dfeed";
  {
    const auto file = *dir_ / "token";
    write_file(file, token + "\n");
    ::chmod(file.c_str(), 0600);
  }
  // A console of a serve that is not there yet: it waits for the commands.
  const Child console = spawn_cli({"console", "--commands", url("tcp", p[0]), "--console", "127.0.0.1:" + std::to_string(p[1]),
                                   "--console-token-file", (*dir_ / "token").string(), "--duration", "60"},
                                  *dir_ / "console.err");
  ChildGuard guard{console};
  for (int i = 0; i < 100 && read_file(*dir_ / "console.err").find("console at") == std::string::npos; ++i) std::this_thread::sleep_for(50ms);
  EXPECT_NE(read_file(*dir_ / "console.err").find("console at " + url("http", p[1]) + "/?token=" + token), std::string::npos);
  httplib::Client c("127.0.0.1", p[1]);
  EXPECT_EQ(c.Get("/status?token=f00dfeedf00dfeedf00dfeedf00dfeee")->status, 401);
  EXPECT_EQ(c.Get("/")->status, 401);
  {
    HeadlessBrowser wrong(chromium_, dir_->path() / "wrong");
    wrong.open(url("http", p[1]) + "/?token=f00dfeedf00dfeedf00dfeedf00dfeee");
    std::this_thread::sleep_for(1500ms);
    EXPECT_NE(wrong.evaluate("document.title"), "midhmi console") << "the page itself is refused";
  }
  HeadlessBrowser right(chromium_, dir_->path() / "right");
  right.open(url("http", p[1]) + "/?token=" + token);
  EXPECT_TRUE(right.wait_for("document.body.dataset.connected === '1'", 10s));
  EXPECT_EQ(right.evaluate("document.title"), "midhmi console");
  ::kill(console.pid, SIGTERM);
  EXPECT_EQ(wait_child(console, 10), 0);
  const std::string err = read_file(*dir_ / "console.err");
  EXPECT_GE(summary_field(err, "refused"), 3) << err;
}

TEST_F(ConsoleBrowser, ConsoleShowsARunningServesCommands) {
  const std::vector<int> p = free_ports(5);
  const Child serve = spawn_cli(serve_args(p, url("tcp-listen", p[3])), *dir_ / "serve2.err");
  ChildGuard serve_guard{serve};
  const Child console = spawn_cli({"console", "--commands", url("tcp", p[3]), "--console", "127.0.0.1:" + std::to_string(p[4])},
                                  *dir_ / "console2.err");
  ChildGuard console_guard{console};
  HeadlessBrowser b(chromium_, dir_->path());
  for (int i = 0; i < 100 && read_file(*dir_ / "console2.err").find("console at") == std::string::npos; ++i) std::this_thread::sleep_for(50ms);
  b.open(url("http", p[4]) + "/");
  ASSERT_TRUE(b.wait_for("document.body.dataset.connected === '1'", 10s)) << read_file(*dir_ / "console2.err");
  std::thread devices([&] { replay(p); });
  ASSERT_TRUE(b.wait_for("Number(document.body.dataset.updates) > 10", 15s)) << read_file(*dir_ / "console2.err");
  EXPECT_GE(update_rate(b, 2000ms), 20.0);
  EXPECT_NE(b.evaluate("document.getElementById('note-energy').textContent").get<std::string>().find("not available from a command stream"),
            std::string::npos);
  devices.join();
  EXPECT_EQ(wait_child(serve, 30), 0) << read_file(*dir_ / "serve2.err");
  ::kill(console.pid, SIGTERM);
  EXPECT_EQ(wait_child(console, 10), 0);
  EXPECT_GT(summary_field(read_file(*dir_ / "console2.err"), "commands"), 100);
}

}  // namespace
}  // namespace midhmi::test
