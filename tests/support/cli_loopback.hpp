#pragma once
// `midhmi replay` into `midhmi serve` over loopback TCP, for the tests of
// the online path: a short simulated session for the small test model, the
// commands' TCP receiver, child processes of the CLI, and one run.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "midhmi/core/link_key.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/recording.hpp"
#include "loopback_port.hpp"
#include "midhmi_test.hpp"

namespace midhmi::test {

/// A simulated session shaped for the small test model (8 channels, 2 kHz,
/// IMUs at 400 Hz): rest, then a cylindrical grasp with a reach; cut at
/// end_s, the hand IMU at hand_end_s.
io::Recording loopback_session(double end_s = 3.0, double hand_end_s = 1e9);

/// tests/fixtures/model_small.safetensors.
std::string small_model();

/// `n` different free loopback TCP ports (each held until all are chosen,
/// so that the kernel cannot hand out one of them twice).
std::vector<int> free_ports(int n);

/// The JSON lines of serve's commands; with a key, the payloads of the
/// authenticated frames that verify (as a robot-side client reads them).
/// `session`: the session the receiver's challenge named (a TCP client of
/// serve's commands); 0: the session the sender announced (a file).
std::vector<nlohmann::json> commands_in(const std::string& bytes, const LinkKey* key = nullptr,
                                        drivers::auth::VerifierCounters* counters = nullptr, std::uint64_t session = 0);
/// Sends the challenge of session `session` for serve's commands link on
/// socket `fd`, as a commands client with a key does on connecting.
void send_commands_challenge(int fd, std::uint64_t session);

/// The commands' receiver: listens before serve starts, reads until serve
/// closes. `greet`: it sends serve the challenge of its session first, as a
/// client with a key does (serve must have a commands key then).
class Collector {
 public:
  explicit Collector(bool greet = false);
  ~Collector();
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;
  int port() const { return port_; }
  /// Waits for serve to close the connection; one JSON object per line
  /// (with a key, those of the authenticated frames that verify).
  std::vector<nlohmann::json> lines(const LinkKey* key = nullptr, drivers::auth::VerifierCounters* rejected = nullptr);

 private:
  int listener_, port_ = 0;
  std::uint64_t session_;
  std::thread thread_;
  std::string text_;
};

struct Child {
  pid_t pid = -1;
  std::filesystem::path err;
};

/// Kills a child that is still running when the scope ends (a failed assertion returned early).
struct ChildGuard {
  const Child& child;
  ~ChildGuard();
};

/// The CLI with these arguments in a child process, its stderr to `err`.
Child spawn_cli(const std::vector<std::string>& args, const std::filesystem::path& err);

/// Its exit code; -1 when killed by a signal, -2 (after killing it) past the
/// timeout; its peak resident size in KiB where asked.
int wait_child(const Child& c, double timeout_s, long* peak_rss_kib = nullptr);

/// "key=value" from a summary line.
double summary_field(const std::string& text, const std::string& key);

struct Loopback {
  int serve_exit = -1;
  CliResult replay;
  std::string serve_err;
  std::vector<nlohmann::json> commands;
  drivers::auth::VerifierCounters commands_rejected;  ///< with a commands key
  long serve_peak_rss_kib = 0;
};

/// serve (the recording's three streams on tcp-listen, the commands to a
/// Collector, the devices' clock) fed by replay at --speed 0 unless
/// `replay_extra` says otherwise. `serve_extra` is appended to serve's
/// arguments; `before_replay` runs once serve is started, before replay;
/// with `commands_key` the commands are read as authenticated frames.
Loopback run_loopback(const std::filesystem::path& recording, const TempDir& dir, const std::string& replay_extra = "",
                      const std::vector<std::string>& serve_extra = {}, const std::function<void()>& before_replay = {},
                      const LinkKey* commands_key = nullptr);

/// `midhmi decode` of the recording with the small model, read back.
io::CsvTable decode_with_small_model(const std::filesystem::path& recording, const TempDir& dir);

/// The small model's classes.
inline const char* const kSmallModelClasses[] = {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};

/// Where decode's window sequence and serve's part, for a failure message.
std::string first_difference(const io::CsvTable& csv, const std::vector<nlohmann::json>& commands);

/// Row i of decode against command c, to the precision the float32 wire
/// formats leave (IMU values travel as float32; sEMG is float32 already).
void expect_same(const io::CsvTable& csv, std::size_t i, const nlohmann::json& c, bool with_force = true);

}  // namespace midhmi::test
