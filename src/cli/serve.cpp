// midhmi serve: the online interface. Device byte streams in (the armband
// stream for the sEMG, LP-BUS for the IMUs), through the Decoder, and
// teleoperation commands out as JSON lines and/or ROS 2 topics, one per
// window step: an online::Session configured from the command line.
#include <cmath>
#include <iostream>
#include <optional>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "console_options.hpp"
#include "stop_signal.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/drivers/lpbus_config.hpp"
#include "link_auth.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/online/link_auth.hpp"
#include "midhmi/online/ros2_names.hpp"
#include "midhmi/online/ros2_sink.hpp"
#include "midhmi/online/session.hpp"
#include "midhmi/online/status_text.hpp"

namespace midhmi::cli {
int run_serve(int argc, char** argv) {
  Args args("serve",
            "The online interface: reads the device streams (sEMG as the armband stream, the hand and forearm IMUs as "
            "LP-BUS), decodes them with the same Decoder as `midhmi decode`, and writes one command per window step as "
            "a JSON line to --commands and/or as ROS 2 topics (--ros2).");
  args.required("model", "M.safetensors", "the model file")
      .required("emg", "URL", "the sEMG stream (armband protocol): tcp://, tcp-listen://, udp://, serial://, file://")
      .option("hand-imu", "URL", "the hand IMU (LP-BUS); without it the commands carry gesture and grip only, no pose or target")
      .option("forearm-imu", "URL", "the forearm IMU (LP-BUS); the models that read the wrist need it")
      .option("commands", "URL", "where the JSON lines go: tcp://, tcp-listen:// (clients connect), udp://, file://")
      .flag("ros2", "also (or instead) publish the commands as ROS 2 topics over Cyclone DDS, and read robot_pose (docs/ros2.md)")
      .option("ros2-namespace", "NS", "ROS 2 namespace of the topics", "/midhmi")
      .option("ros2-frame", "FRAME", "frame_id of the published poses; robot_pose must be in it too", "world")
      .option("ros2-domain", "ID", "DDS domain id (default: ROS_DOMAIN_ID, else 0); Cyclone's configuration: CYCLONEDDS_URI");
  add_decoder_options(args);
  args.option("clock", "host|device", "host: map each device's timestamps onto this machine's clock; device: use them as they are", "host")
      .option("lpbus-config", "HEX", "the IMUs' LP-BUS configuration register until they send one (gyro, acc, quaternion, float32, 400 Hz)",
              "0x00041806")
      .option("reorder-window", "N", "armband frames held back to undo reordering (0: 8 for udp, 1 otherwise)", "0")
      .option("merge-wait", "SECONDS",
              "how long a sample may wait for a silent stream that could still send an older one (default: --watchdog; 0: arrival order, "
              "lowest latency, no longer identical to decode)")
      .option("duration", "SECONDS", "stop after this long (0: no limit)", "0")
      .option("max-windows", "N", "stop after this many window commands (0: no limit)", "0")
      .option("idle-exit", "SECONDS", "stop when every stream has been silent this long (for UDP, which has no end; 0: never)", "0")
      .option("freshness", "SECONDS",
              "with a key, over UDP: how far a frame's counter (its sender's clock) may lie from this machine's clock",
              format_number(online::kDefaultFreshnessS))
      .flag("quiet", "no status line every second");
  add_console_options(args, "also serve the operator's console: a live page of the decoding, and GET /status");
  add_key_options(args, {"emg", "hand-imu", "forearm-imu", "commands"});
  args.epilog(
      "Stops when every input stream has ended (its TCP link closed, its file read), or at --duration,\n"
      "--max-windows, --idle-exit, SIGINT or SIGTERM; then decodes what is left and prints one summary line\n"
      "of key=value pairs on stderr. Fields of the JSON lines: docs/protocols.md, \"Commands (JSON lines)\".\n"
      "--clock device suits senders that share one clock (midhmi replay, hardware-synchronised devices) and\n"
      "is needed with `midhmi replay --speed 0`, whose frames arrive faster than real time.\n"
      "Example, with midhmi replay --to tcp://127.0.0.1:7000 as the devices:\n"
      "  midhmi serve --model M --emg tcp-listen://127.0.0.1:7000 --hand-imu tcp-listen://127.0.0.1:7001 \\\n"
      "               --forearm-imu tcp-listen://127.0.0.1:7002 --commands tcp-listen://127.0.0.1:7100");
  if (!args.parse(argc, argv, std::cout)) return 0;

  DecoderOptions options = decoder_options(args);
  options.hand_pose = args.get_optional("hand-imu").has_value();
  online::RunLimits limits{.duration_s = args.get_double("duration"), .max_windows = args.get_int("max-windows"),
                           .idle_exit_s = args.get_double("idle-exit"), .stop = &stop_requested()};
  const long reorder = args.get_int("reorder-window");
  if (!(limits.duration_s >= 0) || !(limits.idle_exit_s >= 0) || limits.max_windows < 0)
    throw UsageError("--duration, --idle-exit and --max-windows must not be negative");
  if (reorder < 0 || reorder > 1024) throw UsageError("--reorder-window must be 0..1024");
  if (!(options.watchdog_s > 0)) throw UsageError("--watchdog must be positive");
  online::SessionOptions so;
  so.device_clock = args.get_choice("clock", {"host", "device"}) == "device";
  so.merge_wait_s = args.get_optional("merge-wait") ? args.get_double("merge-wait") : options.watchdog_s;
  if (!(so.merge_wait_s >= 0)) throw UsageError("--merge-wait must not be negative");
  Decoder d(models::Model<float>::load(args.get("model")), options);

  online::Session session(d, so);
  online::ReaderConfig rc = session.reader_config();
  rc.freshness_s = args.get_double("freshness");
  rc.lpbus_config = drivers::lpbus::Config::parse(args.get("lpbus-config"));
  rc.reorder_window = std::size_t(reorder);
  const auto commands_url = args.get_optional("commands");
  if (!commands_url && !args.has("ros2")) throw UsageError("give --commands URL, --ros2, or both");
  const std::optional<LinkKey> commands_key = link_key(args, "commands");
  std::unique_ptr<transport::ByteSink> sink = commands_url ? online::open_commands_sink(*commands_url, commands_key) : nullptr;
  std::optional<online::JsonLinesSink> commands;
  if (sink) session.add_sink(commands.emplace(*sink));
  std::optional<online::Ros2Output> ros2;
  if (args.has("ros2")) {
    const auto ros2_options = [&] {
      online::Ros2Options o;
      o.ns = args.get("ros2-namespace");
      o.frame_id = args.get("ros2-frame");
      if (auto domain = args.get_optional("ros2-domain")) o.domain = online::ros2_parse_domain(*domain, "--ros2-domain");
      return o;
    };
    if (!ros2.emplace(session, ros2_options, sink != nullptr).running())
      std::cerr << "midhmi serve: warning: the ROS 2 sink did not start, the JSON lines go on: " << ros2->not_started() << "\n";
  }
  std::unique_ptr<online::Console> console = open_console(
      args, "serve",
      {.mode = online::ConsoleMode::decode, .source = args.get("model"), .classes = d.class_names(),
       .layout = {}, .emg_channels = d.emg_channels(), .window_step_s = d.window_step_s()},
      link_key(args, "emg"));
  std::optional<online::ConsoleSink> console_sink;
  if (console) session.add_sink(console_sink.emplace(*console, d));
  std::vector<std::string> plain;  // input links without a key
  auto add = [&](online::StreamRole role, const std::string& url, const std::string& option) {
    online::ReaderConfig c = rc;
    c.key = link_key(args, option);
    if (!c.key) plain.push_back(online::role_name(role));
    session.add_stream(role, url, c);
  };
  add(online::StreamRole::emg, args.get("emg"), "emg");
  if (auto h = args.get_optional("hand-imu")) add(online::StreamRole::hand_imu, *h, "hand-imu");
  if (auto f = args.get_optional("forearm-imu")) add(online::StreamRole::forearm_imu, *f, "forearm-imu");
  if (const std::string w = online::unauthenticated_links_warning(plain, sink && !commands_key); !w.empty())
    std::cerr << "midhmi serve: " << w << "\n";  // once, at the start

  stop_on_signals();
  const bool quiet = args.has("quiet");
  double next_status = 1.0;
  session.start();
  const online::RunEnd end = session.run(limits, [&](online::Session& s) {
    for (const auto& m : s.take_messages()) std::cerr << "midhmi serve: warning: " << m << "\n";
    if ((!quiet || console) && s.now() >= next_status) {
      const online::SessionStatus st = s.status();
      if (console) console->publish_links(st);
      if (!quiet) std::cerr << "midhmi serve: " << online::status_line(st) << "\n";
      next_status = std::floor(s.now()) + 1.0;
    }
  });
  session.finish(end != online::RunEnd::max_windows);
  if (sink) sink->flush(std::chrono::seconds(2));  // what waits for a slow client: a bounded wait, then counted as dropped
  std::vector<std::pair<std::string, std::string>> extra = {{"commands_dropped_bytes", std::to_string(sink ? sink->dropped_bytes() : 0)},
                                                            {"commands_dropped", std::to_string(sink ? sink->dropped_messages() : 0)}};
  if (ros2)
    for (auto& field : ros2->summary_fields()) extra.push_back(std::move(field));
  std::cerr << "midhmi serve: " << online::summary_line(session.status(), extra) << "\n";
  return 0;
}

}  // namespace midhmi::cli
