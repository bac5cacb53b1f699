#include "midhmi/online/console.hpp"

#include <sodium.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/online/session.hpp"
#include "midhmi/online/status_text.hpp"
#include "console_page.hpp"

namespace midhmi::online {

const char* to_string(ConsoleMode mode) noexcept {
  switch (mode) {
    case ConsoleMode::decode: return "decode";
    case ConsoleMode::record: return "record";
    case ConsoleMode::commands: return "commands";
  }
  return "decode";
}

const char* to_string(ConsoleCue::State state) noexcept {
  switch (state) {
    case ConsoleCue::State::lead_in: return "lead_in";
    case ConsoleCue::State::hold: return "hold";
    case ConsoleCue::State::rest: return "rest";
    case ConsoleCue::State::paused: return "paused";
    case ConsoleCue::State::done: return "done";
  }
  return "lead_in";
}

bool is_loopback_host(std::string_view host) noexcept {
  if (host.empty() || host == "localhost" || host == "::1" || host == "[::1]") return true;
  if (!host.starts_with("127.")) return false;
  // 127.a.b.c with decimal parts only: "127.evil.example" is a name, not the loopback.
  int dots = 0;
  for (char c : host.substr(4)) {
    if (c == '.') ++dots;
    else if (c < '0' || c > '9') return false;
  }
  return dots == 2;
}

namespace {

std::string hex(const unsigned char* bytes, std::size_t n) {
  std::string s(2 * n + 1, '\0');
  sodium_bin2hex(s.data(), s.size(), bytes, n);
  s.pop_back();
  return s;
}

// host:port, the host possibly in brackets (IPv6).
std::pair<std::string, int> split_bind(const std::string& bind) {
  const std::size_t colon = bind.rfind(':');
  if (colon == std::string::npos) throw ConfigError("console address '" + bind + "': expected HOST:PORT, e.g. 127.0.0.1:8080");
  std::string host = bind.substr(0, colon);
  const std::string port = bind.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host.empty()) host = "127.0.0.1";
  int p = -1;
  try {
    std::size_t used = 0;
    p = std::stoi(port, &used);
    if (used != port.size()) p = -1;
  } catch (const std::exception&) {
  }
  if (p < 0 || p > 65535) throw ConfigError("console address '" + bind + "': port '" + port + "' is not 0..65535");
  return {host, p};
}

// Lines are kept in slots that keep their capacity: once every slot has
// held a command, copying one in allocates nothing.
constexpr std::size_t kMaxLine = 16384;  // bytes of one command line, at most

struct LineRing {
  std::vector<std::string> slots;
  long next = 0;  // sequence number of the next line
  explicit LineRing(std::size_t n) : slots(n) {
    for (auto& s : slots) s.reserve(2048);  // a 64-class command is under 2 kB
  }
  void push(std::string_view line) {
    std::string& s = slots[std::size_t(next % long(slots.size()))];
    s.assign(line);
    // A CR or LF inside a line (JSON whitespace) would end an event's data
    // line early: a space instead.
    for (char& c : s)
      if (c == '\r' || c == '\n') c = ' ';
    ++next;
  }
  long oldest() const { return std::max(0L, next - long(slots.size())); }
  const std::string& at(long seq) const { return slots[std::size_t(seq % long(slots.size()))]; }
};

}  // namespace

bool console_needs_token(const std::string& bind) { return !is_loopback_host(split_bind(bind).first); }

std::string default_emg_layout(int channels) { return channels == 64 ? "4x16" : channels == 8 ? "1x8" : ""; }

std::string console_token_from_key(const LinkKey& key) {
  // A subkey of its own (id 1, context "mdconsol"): the token opens the
  // page and says nothing of the key, whose other uses it cannot replace.
  const LinkKey sub = key.derive(1, "mdconsol");
  return hex(sub.bytes().data(), sub.bytes().size());
}

std::string random_console_token() {
  if (sodium_init() < 0) throw Error("console token: libsodium did not initialise");
  unsigned char b[32];
  randombytes_buf(b, sizeof b);
  return hex(b, sizeof b);
}

struct Console::Impl {
  ConsoleSetup setup;
  ConsoleOptions options;
  std::string host;
  int port = 0;
  std::string hello;  // the hello event's JSON, fixed

  mutable std::mutex mutex;  // guards what follows, up to the counters
  std::condition_variable news, closed;
  LineRing lines;
  long dropped_lines = 0;
  std::vector<float> energy;
  double energy_t = NAN;
  long energy_seq = 0;
  std::string links = "null", cue = "null";
  long links_seq = 0, cue_seq = 0;
  bool stopping = false;
  ConsoleCounters counts;

  httplib::Server server;
  std::thread thread;

  Impl(ConsoleSetup s, ConsoleOptions o) : setup(std::move(s)), options(std::move(o)), lines(std::max<std::size_t>(16, options.history)) {}

  bool authorised(const httplib::Request& req) const {
    if (!options.token.empty()) {
      std::string given = req.get_param_value("token");
      const std::string auth = req.get_header_value("Authorization");
      if (given.empty() && auth.starts_with("Bearer ")) given = auth.substr(7);
      return given.size() == options.token.size() && sodium_memcmp(given.data(), options.token.data(), given.size()) == 0;
    }
    // Loopback without a token: only a Host that names the loopback.
    std::string h = req.get_header_value("Host");
    if (h.empty()) return false;  // every HTTP/1.1 client names it
    const auto port_only = [](std::string_view rest) {  // "" or ":digits"
      if (rest.empty()) return true;
      if (rest.front() != ':' || rest.size() == 1) return false;
      return std::all_of(rest.begin() + 1, rest.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (h.front() == '[') {
      const std::size_t end = h.find(']');
      if (end == std::string::npos || !port_only(std::string_view(h).substr(end + 1))) return false;
      h = h.substr(1, end - 1);
    } else if (const std::size_t colon = h.rfind(':'); colon != std::string::npos) {
      if (!port_only(std::string_view(h).substr(colon))) return false;
      h = h.substr(0, colon);
    }
    if (h.empty()) return false;
    return is_loopback_host(h);
  }

  static void secure_headers(httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Referrer-Policy", "no-referrer");
    // The page's own script and style, and its own event stream: nothing
    // else loads, so the page needs no network and sends nowhere.
    res.set_header("Content-Security-Policy",
                   "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; connect-src 'self'; img-src 'self' data:");
  }

  std::string status() const {
    std::lock_guard lock(mutex);
    std::string s = "{\"mode\":\"";
    s += to_string(setup.mode);
    s += "\",\"setup\":" + hello + ",\"command\":";
    s += lines.next > 0 ? trimmed(lines.at(lines.next - 1)) : std::string("null");
    s += ",\"energy\":" + energy_json() + ",\"links\":" + links + ",\"cue\":" + cue;
    s += ",\"console\":{\"requests\":" + std::to_string(counts.requests) + ",\"refused\":" + std::to_string(counts.refused) +
         ",\"streams_open\":" + std::to_string(counts.streams_open) + ",\"events\":" + std::to_string(counts.events) +
         ",\"commands_published\":" + std::to_string(counts.commands_published) +
         ",\"commands_refused\":" + std::to_string(counts.commands_refused) + "}}";
    return s;
  }
  static std::string trimmed(const std::string& line) {
    std::string s = line;
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
  }
  // Under the lock.
  std::string energy_json() const {
    if (!std::isfinite(energy_t)) return "null";
    std::string s = "{\"t\":";
    append_number(s, energy_t);
    s += ",\"rms\":[";
    for (std::size_t c = 0; c < energy.size(); ++c) {
      if (c) s += ',';
      if (std::isfinite(energy[c])) append_number(s, std::round(energy[c] * 100.0f) / 100.0f);
      else s += "null";
    }
    return s + "]}";
  }

  // One event stream: hello, then every push_hz what is new.
  void stream(httplib::DataSink& sink) {
    const auto period = std::chrono::duration<double>(1.0 / std::max(1.0, options.push_hz));
    long seq, energy_seen = 0, links_seen = 0, cue_seen = 0;
    {
      std::lock_guard lock(mutex);
      seq = lines.next;
    }
    std::string out = "event: hello\ndata: " + hello + "\n\n";
    long events = 1;
    bool last = false;
    for (;;) {
      if (!out.empty()) {
        if (!sink.write(out.data(), out.size())) return;
        std::lock_guard lock(mutex);
        counts.events += events;
      }
      if (last) return;
      out.clear();
      events = 0;
      std::unique_lock lock(mutex);
      news.wait_for(lock, period, [&] { return stopping || cue_seq > cue_seen; });  // a cue goes out at once
      last = stopping;  // what is new goes out once more: the session's last commands too
      if (lines.next > seq) {
        long missed = 0;
        if (seq < lines.oldest()) {
          missed = lines.oldest() - seq;
          seq = lines.oldest();
        }
        out += "event: frames\ndata: {\"missed\":" + std::to_string(missed) + ",\"frames\":[";
        for (bool first = true; seq < lines.next; ++seq, first = false) {
          if (!first) out += ',';
          const std::string& l = lines.at(seq);
          out.append(l, 0, l.size() - (l.ends_with('\n') ? 1 : 0));
        }
        out += "]}\n\n";
        ++events;
      }
      if (energy_seq > energy_seen) {
        energy_seen = energy_seq;
        out += "event: energy\ndata: " + energy_json() + "\n\n";
        ++events;
      }
      if (links_seq > links_seen) {
        links_seen = links_seq;
        out += "event: links\ndata: " + links + "\n\n";
        ++events;
      }
      if (cue_seq > cue_seen) {
        cue_seen = cue_seq;
        out += "event: cue\ndata: " + cue + "\n\n";
        ++events;
      }
      if (out.empty() && !last) out = ": keep-alive\n\n";  // a comment, so that a closed browser is noticed
    }
  }
};

Console::Console(ConsoleSetup setup, ConsoleOptions options) {
  if (setup.classes.size() > 64) throw ConfigError("console: " + std::to_string(setup.classes.size()) + " gesture classes, the page shows at most 64");
  if (!(options.push_hz > 0 && options.push_hz <= 1000)) throw ConfigError("console: push_hz must be in (0, 1000]");
  auto [host, port] = split_bind(options.bind);
  if (console_needs_token(options.bind) && options.token.empty())
    throw ConfigError("console address '" + options.bind +
                      "' is off the loopback: it needs a token (given, derived from the links' key, or made at random)");
  impl_ = std::make_unique<Impl>(std::move(setup), std::move(options));
  Impl& m = *impl_;
  m.host = host;
  if (m.setup.layout.empty()) m.setup.layout = default_emg_layout(m.setup.emg_channels);
  m.energy.assign(std::size_t(std::max(0, m.setup.emg_channels)), 0.0f);
  {
    nlohmann::ordered_json h = {{"mode", to_string(m.setup.mode)},
                                {"source", m.setup.source},
                                {"classes", m.setup.classes},
                                {"layout", m.setup.layout},
                                {"channels", m.setup.emg_channels},
                                {"window_step_s", m.setup.window_step_s}};
    m.hello = h.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // a path need not be UTF-8
  }

  const std::size_t streams = std::max<std::size_t>(1, m.options.max_streams);
  // One thread per open connection: the streams, and room for the page and /status beside them.
  m.server.new_task_queue = [streams] { return new httplib::ThreadPool(streams + 4); };
  m.server.set_keep_alive_max_count(100);
  // Short: an idle keep-alive connection or a stalled browser holds the
  // console's end (and so the session's) up to these.
  m.server.set_keep_alive_timeout(1);
  m.server.set_read_timeout(1, 0);
  m.server.set_write_timeout(1, 0);
  m.server.set_payload_max_length(4096);  // it takes no bodies
  // SO_REUSEADDR alone: httplib's default adds SO_REUSEPORT, with which a
  // second console on the same port would bind too and share the browsers.
  m.server.set_socket_options([](int s) {  // socket_t is int on POSIX
    int yes = 1;
    ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  m.server.set_pre_routing_handler([&m](const httplib::Request& req, httplib::Response& res) {
    std::lock_guard lock(m.mutex);
    ++m.counts.requests;
    if (req.method != "GET" && req.method != "HEAD") {
      res.status = 405;
      res.set_content("the console only reads: GET /, /events, /status\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!m.authorised(req)) {
      ++m.counts.refused;
      res.status = m.options.token.empty() ? 403 : 401;
      res.set_content(m.options.token.empty() ? "the console answers the loopback only\n" : "wrong or missing token\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  m.server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    Impl::secure_headers(res);
    const std::string_view page = console_page();
    res.set_content(page.data(), page.size(), "text/html; charset=utf-8");
  });
  m.server.Get("/status", [&m](const httplib::Request&, httplib::Response& res) {
    Impl::secure_headers(res);
    res.set_content(m.status(), "application/json");
  });
  m.server.Get("/events", [&m, streams](const httplib::Request&, httplib::Response& res) {
    {
      std::lock_guard lock(m.mutex);
      if (std::size_t(m.counts.streams_open) >= streams) {
        ++m.counts.streams_refused;
        res.status = 503;
        res.set_content("too many event streams open\n", "text/plain");
        return;
      }
      ++m.counts.streams_open;
    }
    Impl::secure_headers(res);
    res.set_chunked_content_provider(
        "text/event-stream",
        [&m](std::size_t, httplib::DataSink& sink) {
          m.stream(sink);
          sink.done();
          return true;
        },
        [&m](bool) {
          std::lock_guard lock(m.mutex);
          --m.counts.streams_open;
          m.closed.notify_all();
        });
  });

  m.port = port == 0 ? m.server.bind_to_any_port(host) : (m.server.bind_to_port(host, port) ? port : -1);
  if (m.port <= 0) throw Error("console: cannot listen on " + m.options.bind + " (in use, or not an address of this machine)");
  m.thread = std::thread([&m] { m.server.listen_after_bind(); });
  // stop() only stops a server that runs: wait until it does, so that a
  // console destroyed at once still ends its thread.
  for (int i = 0; i < 5000 && !m.server.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

Console::~Console() {
  {
    std::unique_lock lock(impl_->mutex);
    impl_->stopping = true;
    impl_->news.notify_all();
    // The streams send what is left, briefly: a stalled browser does not hold the end up.
    impl_->closed.wait_for(lock, std::chrono::seconds(1), [&] { return impl_->counts.streams_open == 0; });
  }
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::string Console::url() const {
  const bool v6 = impl_->host.find(':') != std::string::npos;
  std::string u = "http://" + (v6 ? "[" + impl_->host + "]" : impl_->host) + ":" + std::to_string(impl_->port) + "/";
  if (!impl_->options.token.empty()) u += "?token=" + impl_->options.token;
  return u;
}

int Console::port() const noexcept { return impl_->port; }

void Console::publish_command(std::string_view line) noexcept {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  std::lock_guard lock(impl_->mutex);
  if (line.size() > kMaxLine) {  // no command is this long: refused, not copied
    ++impl_->counts.commands_refused;
    return;
  }
  impl_->lines.push(line);
  ++impl_->counts.commands_published;
}

void Console::publish_energy(double t, std::span<const float> rms) noexcept {
  std::lock_guard lock(impl_->mutex);
  const std::size_t n = std::min(rms.size(), impl_->energy.size());
  std::copy_n(rms.begin(), n, impl_->energy.begin());
  impl_->energy_t = t;
  ++impl_->energy_seq;
}

void Console::publish_links(const SessionStatus& status) {
  std::string j = online::status_json(status);
  std::lock_guard lock(impl_->mutex);
  impl_->links.swap(j);
  ++impl_->links_seq;
}

void Console::publish_cue(const ConsoleCue& c) {
  nlohmann::ordered_json j = {{"state", to_string(c.state)},       {"gesture", c.gesture},
                              {"next", c.next},                    {"index", c.index},
                              {"total", c.total},                  {"remaining_s", std::round(std::max(0.0, c.remaining_s) * 100) / 100},
                              {"duration_s", c.duration_s},        {"message", c.message}};
  std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::lock_guard lock(impl_->mutex);
  impl_->cue.swap(s);
  ++impl_->cue_seq;
  impl_->news.notify_all();  // a cue is worth sending at once
}

std::string Console::status_json() const { return impl_->status(); }

ConsoleCounters Console::counters() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counts;
}

ConsoleSink::ConsoleSink(Console& console, const Decoder& decoder)
    : console_(console), decoder_(decoder), rms_(std::size_t(decoder.emg_channels()), 0.0f) {
  line_.reserve(2048);
}

void ConsoleSink::send(const DecoderOutput& out, std::span<const std::string> classes, const CommandContext& context) {
  format_command(line_, out, classes, context);
  console_.publish_command(line_);
  if (out.gesture_valid) {
    decoder_.window_rms(rms_);
    console_.publish_energy(out.t, rms_);
  }
}

}  // namespace midhmi::online
