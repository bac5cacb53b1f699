// midhmi replay: a recording streamed as its devices would send it (the
// sEMG in the armband stream protocol, the IMUs as LP-BUS), paced in real
// time or faster, optionally losing frames: a stand-in for the hardware
// when testing `midhmi serve` and teleoperation clients.
#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/random.hpp"
#include "midhmi/drivers/recorded_frames.hpp"
#include "midhmi/io/recording_check.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/transport/byte_stream.hpp"
#include "link_auth.hpp"
#include "midhmi/online/link_auth.hpp"

namespace midhmi::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Outgoing {
  std::string name;  // emg, hand, forearm
  std::unique_ptr<drivers::FrameGenerator> frames;
  std::unique_ptr<transport::ByteSink> sink;
  std::string url;
  bool delivered_once = false;
  long sent = 0, dropped = 0, bytes = 0;
  long link_lost_bytes = 0;  // bytes a link could not take after it had been up
  long connect_retries_bytes = 0;  // the sink's drop counter when the link first took a frame
  std::size_t envelope = 0;  // bytes each frame gains on an authenticated link
};

// "tcp://h:p" and an offset: the same scheme and host, port p + offset.
std::string shifted_port(const std::string& url, int offset) {
  const transport::Endpoint e = transport::Endpoint::parse(url);
  if (e.kind != transport::Endpoint::Kind::tcp && e.kind != transport::Endpoint::Kind::udp &&
      e.kind != transport::Endpoint::Kind::tcp_listen)
    throw UsageError("--to '" + url + "': expected tcp://HOST:PORT, tcp-listen://HOST:PORT or udp://HOST:PORT");
  if (e.port + offset > 65535) throw UsageError("--to '" + url + "': no room for the ports after " + std::to_string(e.port));
  const auto query = url.find('?');
  return url.substr(0, url.find("://") + 3) + e.host + ":" + std::to_string(e.port + offset) +
         (query == std::string::npos ? "" : url.substr(query));
}

// Writes one frame; until a stream has reached its receiver once, a frame
// the link could not take is retried, so that a receiver started a moment
// later loses nothing. Returns the seconds spent waiting.
double deliver(Outgoing& o, const std::vector<std::uint8_t>& bytes, double connect_timeout_s) {
  const auto start = Clock::now();
  bool retried = false;
  for (;;) {
    const long before = o.sink->dropped_bytes();
    o.sink->write(bytes);
    if (o.sink->dropped_bytes() == before) break;
    retried = true;
    if (o.delivered_once) return 0;  // the link broke later: the sink reconnects on a later write
    if (std::chrono::duration<double>(Clock::now() - start).count() > connect_timeout_s) {
      const long refused = o.sink->link_counters().refused_greetings;
      throw Error(o.name + ": nobody took the stream at " + o.url + " within " + format_number(connect_timeout_s) + " s" +
                  (refused > 0 ? "; " + std::to_string(refused) +
                                     " connection(s) sent no session challenge in time, or a wrong one: is the receiver a midhmi "
                                     "with authenticated sessions, with a key for this link? (docs/protocols.md, \"Sessions\")"
                               : ""));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!o.delivered_once) o.connect_retries_bytes = o.sink->dropped_bytes();
  o.delivered_once = true;
  return retried ? std::chrono::duration<double>(Clock::now() - start).count() : 0.0;
}

}  // namespace

int run_replay(int argc, char** argv) {
  Args args("replay",
            "Streams a recording as its devices would: the sEMG as armband-stream frames (float32), the hand and "
            "forearm IMUs as LP-BUS data frames (gyroscope, accelerometer, quaternion; float32), each on its own link.");
  args.required("recording", "R.h5", "the recording")
      .option("emg", "URL", "where the sEMG goes (tcp://, tcp-listen://, udp://, file://)")
      .option("hand-imu", "URL", "where the hand IMU goes")
      .option("forearm-imu", "URL", "where the forearm IMU goes")
      .option("to", "URL", "shorthand: sEMG to URL's port, hand IMU to port+1, forearm IMU to port+2")
      .option("speed", "X", "pacing: 1 real time, 2 twice as fast, 0 as fast as possible", "1.0")
      .option("drop", "FRACTION", "drop this fraction of the data frames (UDP: of the datagrams), at random", "0")
      .option("seed", "N", "seed of the drops: the same seed drops the same frames", "1")
      .option("drop-log", "FILE.csv", "one row per dropped frame: stream, index, first_t, send_t")
      .option("emg-block", "N", "sEMG samples per frame", "8")
      .option("connect-timeout", "SECONDS", "how long to wait for each receiver to take its stream", "10");
  add_key_options(args, {"emg", "hand-imu", "forearm-imu"});
  args.epilog(
      "Each stream goes over its own link; frames leave at their last sample's time / --speed. A TCP or\n"
      "tcp-listen link is closed after its stream's last frame. The IMU links start with the GET_CONFIG\n"
      "reply an LPMS-B2 sends (its configuration register), which midhmi serve reads the layout from.\n"
      "LP-BUS timestamps count 2.5 ms ticks: IMU times are rounded to them.\n"
      "At the end, stderr has one line: <stream>_frames=N <stream>_sent=N <stream>_dropped=N ... .\n"
      "Example, into midhmi serve listening on ports 7000-7002:\n"
      "  midhmi replay --recording R.h5 --to tcp://127.0.0.1:7000 --speed 1");
  if (!args.parse(argc, argv, std::cout)) return 0;

  const double speed = args.get_double("speed"), drop = args.get_double("drop");
  const double connect_timeout = args.get_double("connect-timeout");
  if (!(speed >= 0) || !std::isfinite(speed)) throw UsageError("--speed must be 0 (as fast as possible) or positive");
  if (!(drop >= 0 && drop < 1)) throw UsageError("--drop must be in [0, 1)");
  if (!(connect_timeout > 0)) throw UsageError("--connect-timeout must be positive");
  std::optional<std::string> emg_url = args.get_optional("emg"), hand_url = args.get_optional("hand-imu"),
                             fore_url = args.get_optional("forearm-imu");
  const std::string recording_path = args.get("recording");
  const io::Recording r = io::read_untrusted_recording(recording_path);
  if (auto to = args.get_optional("to")) {
    if (emg_url || hand_url || fore_url) throw UsageError("--to replaces --emg, --hand-imu and --forearm-imu: give one or the other");
    emg_url = shifted_port(*to, 0);
    hand_url = shifted_port(*to, 1);
    if (r.forearm_imu && r.forearm_imu->size() > 0) fore_url = shifted_port(*to, 2);
  }
  if (!emg_url && !hand_url && !fore_url) throw UsageError("nothing to send: give --to, or at least one of --emg, --hand-imu, --forearm-imu");

  const long block = args.get_int("emg-block");
  if (block < 1 || block > 1024) throw UsageError("--emg-block must be 1..1024");
  std::vector<Outgoing> out;
  auto add = [&](const std::string& name, const std::optional<std::string>& url, const std::string& option, auto make) {
    if (!url) return;
    Outgoing o;
    o.name = name;
    o.url = *url;
    o.frames = make();
    // With a key, each frame goes in an authenticated one of the link's session.
    const transport::Endpoint e = transport::Endpoint::parse(*url);
    if (auto key = link_key(args, option)) {
      o.sink = online::open_signed_sink(e, *key, name);
      o.envelope = drivers::auth::kOverhead;
    } else {
      o.sink = transport::open_sink(e);
    }
    out.push_back(std::move(o));
  };
  add("emg", emg_url, "emg", [&] {
    if (!r.emg || r.emg->size() == 0) throw InputError(recording_path + ": no sEMG to send to --emg");
    return drivers::emg_frames(*r.emg, int(block), recording_path + ": stream 'emg'");
  });
  add("hand_imu", hand_url, "hand-imu", [&] {
    if (!r.hand_imu || r.hand_imu->size() == 0) throw InputError(recording_path + ": no hand IMU to send to --hand-imu");
    return drivers::lpbus_frames(*r.hand_imu, recording_path + ": stream 'hand_imu'");
  });
  add("forearm_imu", fore_url, "forearm-imu", [&] {
    if (!r.forearm_imu || r.forearm_imu->size() == 0) throw InputError(recording_path + ": no forearm IMU to send to --forearm-imu");
    return drivers::lpbus_frames(*r.forearm_imu, recording_path + ": stream 'forearm_imu'");
  });

  std::optional<std::ofstream> drop_log;
  if (auto p = args.get_optional("drop-log")) {
    drop_log.emplace(*p);
    if (!*drop_log) throw Error("cannot create --drop-log " + *p);
    *drop_log << "stream,index,first_t,send_t\n";
  }
  Rng rng(std::uint64_t(args.get_int("seed")));

  double t0 = INFINITY;
  for (const auto& o : out)
    if (!o.frames->done()) t0 = std::min(t0, o.frames->next_send_t());
  auto wall_start = Clock::now();
  drivers::RecordedFrame f;
  for (;;) {
    // The stream whose next frame is due first (ties: in the order emg, hand, forearm).
    Outgoing* next = nullptr;
    for (auto& o : out)
      if (!o.frames->done() && (!next || o.frames->next_send_t() < next->frames->next_send_t())) next = &o;
    if (!next) break;
    next->frames->next(f);
    if (speed > 0) std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<Clock::duration>(
                                                                  std::chrono::duration<double>((f.send_t - t0) / speed)));
    if (f.index >= 0 && drop > 0 && rng.uniform() < drop) {  // setup frames always go: without them nothing decodes
      ++next->dropped;
      if (drop_log) *drop_log << next->name << "," << f.index << "," << format_number(f.first_t) << "," << format_number(f.send_t) << "\n";
    } else {
      const double waited = deliver(*next, f.bytes, connect_timeout);
      wall_start += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(waited));  // pacing starts when linked
      if (f.index >= 0) ++next->sent;
      next->bytes += long(f.bytes.size() + next->envelope);
    }
    if (next->frames->done()) {  // close the link: over TCP the receiver sees the stream end
      next->link_lost_bytes = next->sink->dropped_bytes() - next->connect_retries_bytes;
      next->sink.reset();
    }
  }
  std::cerr << "midhmi replay:";
  for (const auto& o : out)
    std::cerr << " " << o.name << "_frames=" << o.frames->data_frames() << " " << o.name << "_sent=" << o.sent << " " << o.name
              << "_dropped=" << o.dropped << " " << o.name << "_bytes=" << o.bytes << " " << o.name
              << "_link_lost_bytes=" << (o.sink ? o.sink->dropped_bytes() - o.connect_retries_bytes : o.link_lost_bytes);
  std::cerr << "\n";
  return 0;
}

}  // namespace midhmi::cli
