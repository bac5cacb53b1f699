// The console's server: the page, /status, the event stream's order, the
// token and the Host check, and the session side's cost (no allocation).
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "allocation_counter.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/online/command_json.hpp"
#include "midhmi/online/console.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/online/session.hpp"
#include "cli_loopback.hpp"
#include "small_session.hpp"
// After Eigen: <resolv.h>, which httplib.h includes, defines _res, a name Eigen uses.
#include <httplib.h>

MIDHMI_DEFINE_ALLOCATION_COUNTER

namespace midhmi::online {
namespace {

const std::vector<std::string> kClasses = {"Re", "CG", "SG"};

ConsoleSetup setup() {
  ConsoleSetup s;
  s.mode = ConsoleMode::decode;
  s.source = "test.safetensors";
  s.classes = kClasses;
  s.emg_channels = 8;
  s.window_step_s = 0.0375;
  return s;
}

ConsoleOptions any_port(std::string token = {}) {
  ConsoleOptions o;
  o.bind = "127.0.0.1:0";
  o.token = std::move(token);
  return o;
}

std::string command_line(long window, double grip) {
  DecoderOutput o;
  o.t = 0.0375 * double(window);
  o.window = window;
  o.valid = true;
  o.gesture_valid = true;
  o.probabilities = Eigen::VectorXf::Constant(3, 1.0f / 3);
  o.predicted = 1;
  o.gesture = 1;
  o.grip_force = grip;
  std::string line;
  format_command(line, o, kClasses, {});
  return line;
}

// The events of a stream until `enough` says so (or 5 s pass): (name, data).
std::vector<std::pair<std::string, nlohmann::json>> events(int port, const std::string& path,
                                                           const std::function<bool(const std::vector<std::pair<std::string, nlohmann::json>>&)>& enough) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(5, 0);
  std::vector<std::pair<std::string, nlohmann::json>> out;
  std::string buffer;
  const auto start = std::chrono::steady_clock::now();
  c.Get(path, [&](const char* data, std::size_t n) {
    buffer.append(data, n);
    std::size_t end;
    while ((end = buffer.find("\n\n")) != std::string::npos) {
      const std::string block = buffer.substr(0, end);
      buffer.erase(0, end + 2);
      if (block.starts_with(":")) continue;  // keep-alive
      const std::size_t nl = block.find('\n');
      out.emplace_back(block.substr(7, nl - 7), nlohmann::json::parse(block.substr(nl + 7)));
    }
    return !enough(out) && std::chrono::steady_clock::now() - start < std::chrono::seconds(5);
  });
  return out;
}

TEST(Console, ServesThePageAndTheLatestStateAsJson) {
  Console console(setup(), any_port());
  ASSERT_GT(console.port(), 0);
  EXPECT_EQ(console.url(), "http://127.0.0.1:" + std::to_string(console.port()) + "/");
  httplib::Client c("127.0.0.1", console.port());
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<title>midhmi console</title>"), std::string::npos);
  EXPECT_EQ(page->body.find("http://"), std::string::npos) << "the page loads nothing from elsewhere";
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'none'"), std::string::npos);

  auto empty = c.Get("/status");
  ASSERT_TRUE(empty);
  EXPECT_TRUE(nlohmann::json::parse(empty->body)["command"].is_null());

  console.publish_command(command_line(7, 2.5));
  const float rms[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  console.publish_energy(0.3, rms);
  auto r = c.Get("/status");
  ASSERT_TRUE(r);
  const auto j = nlohmann::json::parse(r->body);
  EXPECT_EQ(j["mode"], "decode");
  EXPECT_EQ(j["setup"]["classes"], nlohmann::json(kClasses));
  EXPECT_EQ(j["setup"]["layout"], "1x8") << "8 channels are the MYO's ring";
  EXPECT_EQ(j["command"]["window"], 7);
  EXPECT_DOUBLE_EQ(j["command"]["grip_force"].get<double>(), 2.5);
  EXPECT_EQ(j["command"]["gesture"], "CG");
  ASSERT_EQ(j["energy"]["rms"].size(), 8u);
  EXPECT_DOUBLE_EQ(j["energy"]["rms"][7].get<double>(), 8.0);
  EXPECT_EQ(j["console"]["commands_published"], 1);
}

TEST(Console, StreamsEveryCommandInOrderAfterTheHello) {
  Console console(setup(), any_port());
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    // Wait for the stream to open, then publish 60 commands at 200 Hz.
    // Once the hello has gone out, the stream has its starting point.
    while (console.counters().events == 0 && !done) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    for (long w = 0; w < 60; ++w) {
      console.publish_command(command_line(w, double(w)));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const auto ev = events(console.port(), "/events", [](const auto& e) {
    long frames = 0;
    for (const auto& [name, data] : e)
      if (name == "frames") frames += long(data["frames"].size());
    return frames >= 60;
  });
  done = true;
  publisher.join();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.front().first, "hello");
  EXPECT_EQ(ev.front().second["classes"], nlohmann::json(kClasses));
  long next = 0, batches = 0;
  for (const auto& [name, data] : ev) {
    if (name != "frames") continue;
    ++batches;
    EXPECT_EQ(data["missed"], 0);
    for (const auto& f : data["frames"]) EXPECT_EQ(f["window"].get<long>(), next++);
  }
  EXPECT_EQ(next, 60);
  EXPECT_GT(batches, 3) << "pushed in batches at push_hz, not all at the end";
}

TEST(Console, SendsTheLinksAndTheCues) {
  Console console(setup(), any_port());
  SessionStatus st;
  st.period_s = 1.0;
  StreamStatus emg;
  emg.role = StreamRole::emg;
  emg.name = "tcp-listen://127.0.0.1:7000";
  emg.live = true;
  emg.samples_in_period = 2000;
  emg.counters.lost = 3;
  st.streams.push_back(emg);
  st.period_latency_p50_s = 0.0031;
  console.publish_links(st);
  ConsoleCue cue;
  cue.state = ConsoleCue::State::hold;
  cue.gesture = "CG";
  cue.next = "SG";
  cue.index = 1;
  cue.total = 2;
  cue.remaining_s = 3.333;
  console.publish_cue(cue);
  const auto ev = events(console.port(), "/events", [](const auto& e) { return e.size() >= 3; });
  ASSERT_GE(ev.size(), 3u);
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& [n, d] : ev) by_name[n] = d;
  ASSERT_TRUE(by_name.count("links"));
  EXPECT_EQ(by_name["links"]["links"][0]["name"], "emg");
  EXPECT_DOUBLE_EQ(by_name["links"]["links"][0]["rate_hz"].get<double>(), 2000.0);
  EXPECT_EQ(by_name["links"]["links"][0]["lost"], 3);
  EXPECT_DOUBLE_EQ(by_name["links"]["latency_p50_ms"].get<double>(), 3.1);
  EXPECT_TRUE(by_name["links"]["latency_p99_ms"].is_null()) << "a latency not known is null, not NaN";
  ASSERT_TRUE(by_name.count("cue"));
  EXPECT_EQ(by_name["cue"]["state"], "hold");
  EXPECT_EQ(by_name["cue"]["gesture"], "CG");
  EXPECT_DOUBLE_EQ(by_name["cue"]["remaining_s"].get<double>(), 3.33);
}

TEST(Console, AWrongOrMissingTokenIsRefused) {
  const std::string token = "0123456789abcdef0123456789abcdef";
  Console console(setup(), any_port(token));
  EXPECT_EQ(console.url(), "http://127.0.0.1:" + std::to_string(console.port()) + "/?token=" + token);
  httplib::Client c("127.0.0.1", console.port());
  EXPECT_EQ(c.Get("/status")->status, 401);
  EXPECT_EQ(c.Get("/status?token=0123456789abcdef0123456789abcdee")->status, 401);
  EXPECT_EQ(c.Get("/events?token=short")->status, 401);
  EXPECT_EQ(c.Get("/status?token=" + token)->status, 200);
  EXPECT_EQ(c.Get("/?token=" + token)->status, 200);
  EXPECT_EQ(c.Get("/status", {{"Authorization", "Bearer " + token}})->status, 200);
  const ConsoleCounters n = console.counters();
  EXPECT_EQ(n.refused, 3);
  EXPECT_EQ(n.streams_open, 0) << "a refused stream never opened";
}

TEST(Console, OnTheLoopbackOnlyALoopbackHostIsAnswered) {
  Console console(setup(), any_port());
  httplib::Client c("127.0.0.1", console.port());
  // What a page elsewhere sends through DNS rebinding: its own name.
  EXPECT_EQ(c.Get("/status", {{"Host", "evil.example:" + std::to_string(console.port())}})->status, 403);
  EXPECT_EQ(c.Get("/status", {{"Host", "127.evil.example"}})->status, 403);
  EXPECT_EQ(c.Get("/status", {{"Host", "[::1]evil.example"}})->status, 403);
  EXPECT_EQ(c.Get("/status", {{"Host", "127.0.0.1:80evil"}})->status, 403);
  EXPECT_EQ(c.Get("/status", {{"Host", "localhost:" + std::to_string(console.port())}})->status, 200);
  EXPECT_EQ(c.Get("/status")->status, 200);
}

TEST(Console, OnlyReads) {
  Console console(setup(), any_port());
  httplib::Client c("127.0.0.1", console.port());
  auto r = c.Post("/status", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(c.Get("/command")->status, 404);
}

TEST(Console, ABindOffTheLoopbackNeedsAToken) {
  ConsoleOptions o;
  o.bind = "0.0.0.0:0";
  EXPECT_THROW(Console(setup(), o), ConfigError);
  o.token = random_console_token();
  Console guarded(setup(), o);
  EXPECT_NE(guarded.url().find("?token=" + o.token), std::string::npos);
  ConsoleOptions bad;
  bad.bind = "127.0.0.1:99999";
  EXPECT_THROW(Console(setup(), bad), ConfigError);
  bad.bind = "8080";
  EXPECT_THROW(Console(setup(), bad), ConfigError);
}

TEST(Console, TheBusyPortIsNamed) {
  Console first(setup(), any_port());
  ConsoleOptions o;
  o.bind = "127.0.0.1:" + std::to_string(first.port());
  try {
    Console second(setup(), o);
    FAIL() << "a second console on the same port";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(o.bind), std::string::npos) << e.what();
  }
}

TEST(ConsoleToken, IsAKeysOwnSubkeyAndRandomOtherwise) {
  std::array<std::uint8_t, 32> a{}, b{};
  a.fill(7);
  b.fill(8);
  const std::string ta = console_token_from_key(LinkKey(a));
  EXPECT_EQ(ta.size(), 64u);
  EXPECT_EQ(ta, console_token_from_key(LinkKey(a))) << "derived, so whoever holds the key can compute it";
  EXPECT_NE(ta, console_token_from_key(LinkKey(b)));
  EXPECT_NE(ta, std::string(64, '0'));
  EXPECT_EQ(ta.find("0707070707"), std::string::npos) << "nothing of the key shows";
  EXPECT_NE(random_console_token(), random_console_token());
}

TEST(ConsoleToken, LoopbackHosts) {
  for (const char* h : {"", "localhost", "127.0.0.1", "127.1.2.3", "::1", "[::1]"}) EXPECT_TRUE(is_loopback_host(h)) << h;
  for (const char* h : {"0.0.0.0", "192.168.1.2", "127.evil.example", "127.0.0.1.evil", "localhost.evil", "::"})
    EXPECT_FALSE(is_loopback_host(h)) << h;
}

// The server's own start-up allocates on its thread (its pool of threads,
// made once it listens), which the counter would see: one request answered
// proves it is done.
void wait_until_serving(const Console& console) {
  httplib::Client c("127.0.0.1", console.port());
  c.set_keep_alive(false);
  ASSERT_TRUE(c.Get("/status"));
}

TEST(Console, PublishingACommandAllocatesNothingOnceWarm) {
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  ConsoleOptions o = any_port();
  o.history = 16;
  Console console(setup(), o);
  const std::string line = command_line(1, 1.0);
  const float rms[8] = {};
  for (int i = 0; i < 32; ++i) console.publish_command(line);  // every slot has held a line
  wait_until_serving(console);
  test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    console.publish_command(line);
    console.publish_energy(0.1 * i, rms);
  }
  EXPECT_EQ(counter.count(), 0);
}

// Every channel the same signal scaled by c + 1: whatever the filters do
// to it, the window's RMS of channel c is c + 1 times channel 0's.
io::Recording scaled_channels() {
  io::Recording r = test::small_recording(1.0, 3);
  for (Eigen::Index c = 1; c < r.emg->data.cols(); ++c) r.emg->data.col(c) = r.emg->data.col(0) * float(c + 1);
  return r;
}

TEST(ConsoleSink, PublishesEachWindowsRmsPerChannel) {
  Decoder d = Decoder::from_file(test::small_model());
  std::vector<float> before(8, -1.0f);
  d.window_rms(before);
  EXPECT_EQ(before, std::vector<float>(8, 0.0f)) << "zero before the first window";
  Console console(setup(), any_port());
  ConsoleSink sink(console, d);
  long windows = 0;
  std::vector<float> rms(8);
  online::play_recording(d, scaled_channels(), [&](const DecoderOutput& o) {
    sink.send(o, d.class_names(), {});
    if (!o.gesture_valid) return;
    ++windows;
    d.window_rms(rms);
    ASSERT_GT(rms[0], 0.0f);
    for (int c = 1; c < 8; ++c) EXPECT_NEAR(rms[std::size_t(c)] / rms[0], float(c + 1), 1e-4f * float(c + 1)) << c;
  }, "scaled");
  ASSERT_GT(windows, 100);
  const auto j = nlohmann::json::parse(console.status_json());
  ASSERT_EQ(j["energy"]["rms"].size(), 8u);
  EXPECT_NEAR(j["energy"]["rms"][7].get<double>() / j["energy"]["rms"][0].get<double>(), 8.0, 0.05) << "to the page's two decimals";
  EXPECT_EQ(j["console"]["commands_published"].get<long>(), long(d.stats().windows + d.stats().holds));
}

TEST(ConsoleSink, SendingAllocatesNothingOnceWarm) {
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  Decoder d = Decoder::from_file(test::small_model());
  std::vector<DecoderOutput> outs;
  online::play_recording(d, scaled_channels(), [&](const DecoderOutput& o) { outs.push_back(o); }, "scaled");
  ASSERT_GT(outs.size(), 200u);
  ConsoleOptions o = any_port();
  o.history = 64;
  Console console(setup(), o);
  ConsoleSink sink(console, d);
  for (std::size_t i = 0; i < 128; ++i) sink.send(outs[i], d.class_names(), {});  // every slot has held a line
  wait_until_serving(console);
  test::AllocationCounter counter;
  for (std::size_t i = 128; i < outs.size(); ++i) sink.send(outs[i], d.class_names(), {});
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace midhmi::online
