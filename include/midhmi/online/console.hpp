#pragma once
// The operator's console (docs/console.md): a read-only web page of what a
// session decodes, live, in any browser. An embedded HTTP server
// (cpp-httplib, on threads of its own) serves
//   GET /         the page (in the binary: no network needed),
//   GET /events   a Server-Sent Events stream: every command as its JSON
//                 line (docs/protocols.md), the sEMG energy map, the links'
//                 figures and a guided recording's cues,
//   GET /status   the latest of each as one JSON object, for scripts.
// It only reads: nothing it serves can move the robot.
//
// The session's thread gives it each command as the JSON line the commands
// link carries (one format for both), copied into a fixed ring under a
// short lock: it never waits for a browser, and allocates nothing once
// the ring's lines have reached a command's size. Each event stream sends
// what is new at ConsoleOptions::push_hz; a browser that falls behind the
// ring misses the oldest lines (counted in its stream), never the session.
//
// Access: bound to the loopback, it answers requests whose Host header
// names the loopback (so that a web page elsewhere cannot reach it through
// DNS rebinding); bound anywhere else it needs a token, which every request
// must carry (`?token=` or `Authorization: Bearer`), compared in constant
// time.
//
//   online::Console console({.mode = ConsoleMode::decode, .classes = d.class_names(), ...}, {.bind = "127.0.0.1:8080"});
//   online::ConsoleSink sink(console, decoder);
//   session.add_sink(sink);
//   ... each second: console.publish_links(session.status());
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "midhmi/core/link_key.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/online/command_sink.hpp"

namespace midhmi::online {

struct SessionStatus;

/// What the session behind a console does: decodes, records a protocol, or
/// relays another process's command stream (no sEMG, no link figures).
enum class ConsoleMode { decode, record, commands };

/// "decode", "record", "commands".
const char* to_string(ConsoleMode mode) noexcept;

/// Where a console listens and who may read it.
struct ConsoleOptions {
  /// host:port to listen on; an empty host is the loopback (127.0.0.1);
  /// port 0 takes any free port (Console::port() says which).
  std::string bind = "127.0.0.1:8080";
  /// Every request must carry it when not empty. A bind off the loopback
  /// needs one (ConfigError without).
  std::string token;
  /// Hz: how often each event stream sends what is new.
  double push_hz = 30;
  /// Event streams open at once; one more is answered 503.
  std::size_t max_streams = 8;
  /// Commands kept for the streams between two pushes.
  std::size_t history = 512;
};

/// What the page is told when it connects.
struct ConsoleSetup {
  ConsoleMode mode = ConsoleMode::decode;  ///< what the session does
  std::string source;               ///< the model file, or the command stream's URL
  std::vector<std::string> classes; ///< the gesture classes, in the networks' order
  /// The electrodes' grid ("4x16", "1x8"); empty: 4x16 for 64 channels,
  /// 1x8 for 8 (the armband's and the MYO's), else one row.
  std::string layout;
  int emg_channels = 0;             ///< sEMG channels (the energy map's cells); 0: no map
  double window_step_s = 0;         ///< seconds between commands
};

/// A guided recording's cue, as the page shows it.
struct ConsoleCue {
  /// Before the first gesture, making one, resting between two, waiting for
  /// a stream that dropped out, or the protocol finished.
  enum class State { lead_in, hold, rest, paused, done };
  State state = State::lead_in;  ///< which of these now
  std::string gesture;     ///< the gesture to make now (hold), or the protocol's rest class
  std::string next;        ///< the gesture of the next hold ("" after the last)
  std::string message;     ///< why the cues pause, or what comes next
  int index = 0;           ///< holds begun so far, 1-based during a hold
  int total = 0;           ///< holds in the protocol
  double remaining_s = 0;  ///< seconds left of this cue
  double duration_s = 0;   ///< seconds of this cue in all
};

/// "lead_in", "hold", "rest", "paused", "done".
const char* to_string(ConsoleCue::State state) noexcept;

/// What a console has served.
struct ConsoleCounters {
  long requests = 0;         ///< requests answered
  long refused = 0;          ///< requests refused for a wrong or missing token, or a foreign Host
  long streams_open = 0;     ///< event streams open now
  long streams_refused = 0;  ///< event streams refused for max_streams
  long events = 0;           ///< events sent, over every stream
  long commands_published = 0;  ///< commands the session gave it
  long commands_refused = 0;    ///< lines longer than any command (16 KiB), not kept
};

/// The embedded web server of the console: one per session.
class Console {
 public:
  /// Starts listening (midhmi::Error naming the address when it cannot;
  /// ConfigError for a bind off the loopback without a token, or too many
  /// classes for the page).
  Console(ConsoleSetup setup, ConsoleOptions options);
  /// Stops the server and closes every stream.
  ~Console();
  Console(const Console&) = delete;
  Console& operator=(const Console&) = delete;

  /// http://host:port/, with ?token=... when there is one: what to open.
  std::string url() const;
  /// The port it listens on.
  int port() const noexcept;

  /// One command as its JSON line (format_command's, with or without the
  /// newline; a CR or LF inside becomes a space; over 16 KiB, refused and
  /// counted). Session's thread; copies under a short lock.
  void publish_command(std::string_view line) noexcept;
  /// The sEMG RMS of the newest window, one value per channel (µV).
  void publish_energy(double t, std::span<const float> rms) noexcept;
  /// The links' figures (once a second or so).
  void publish_links(const SessionStatus& status);
  /// A guided recording's cue.
  void publish_cue(const ConsoleCue& cue);
  /// The newest of everything, as GET /status answers it.
  std::string status_json() const;
  /// What it has served.
  ConsoleCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The token of a console whose links have a key: derived from it with
/// libsodium's key derivation (a subkey of its own, in hexadecimal), so
/// that whoever holds the key file can open the page and nothing of the
/// key itself is shown.
std::string console_token_from_key(const LinkKey& key);
/// 32 random bytes in hexadecimal.
std::string random_console_token();
/// 127.0.0.0/8, ::1, "localhost" or empty.
bool is_loopback_host(std::string_view host) noexcept;
/// Whether a console on `bind` (ConsoleOptions::bind) needs a token: off
/// the loopback. ConfigError for an address that is not HOST:PORT.
bool console_needs_token(const std::string& bind);
/// The electrodes' grid of a session that names none: "4x16" for 64
/// channels (the armband), "1x8" for 8 (the MYO), else "".
std::string default_emg_layout(int channels);

/// A session's commands to a console: each output as its JSON line, and
/// the sEMG energy of each window the networks ran on.
class ConsoleSink final : public CommandSink {
 public:
  /// Both must outlive the sink.
  ConsoleSink(Console& console, const Decoder& decoder);
  void send(const DecoderOutput& out, std::span<const std::string> classes, const CommandContext& context) override;

 private:
  Console& console_;
  const Decoder& decoder_;
  std::string line_;
  std::vector<float> rms_;
};

}  // namespace midhmi::online
