// midhmi record: a guided recording of a new user (docs/console.md). The
// protocol's cues on the console and the terminal, the devices' streams to
// a recording file with the cues as its labels, and, as an option, the
// parent model adapted on it at once: an online::GuidedRecorder and
// train::train_model configured from the command line.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "console_options.hpp"
#include "stop_signal.hpp"
#include "link_auth.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/drivers/lpbus_config.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/online/guided_recorder.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::cli {
namespace {

// One line per cue for a person who follows the terminal.
void print_cue(const online::ConsoleCue& c) {
  using S = online::ConsoleCue::State;
  char head[32];
  std::snprintf(head, sizeof head, "[%2d/%2d] ", c.index, c.total);
  std::cerr << "midhmi record: " << head;
  switch (c.state) {
    case S::lead_in: std::cerr << "REST " << format_number(c.duration_s) << " s, then " << c.next; break;
    case S::hold: std::cerr << ">>> " << c.gesture << " <<< hold " << format_number(c.duration_s) << " s" << (c.next.empty() ? "" : ", next " + c.next); break;
    case S::rest: std::cerr << "REST " << format_number(c.duration_s) << " s" << (c.next.empty() ? "" : ", next " + c.next); break;
    case S::paused: std::cerr << "PAUSED: " << c.message; break;
    case S::done: std::cerr << "done: " << c.message; break;
  }
  std::cerr << "\n";
}

// The recipe docs/training.md recommends for adapting a parent on a
// user's labelled recording (`midhmi train --init`, its "Defaults, by
// measurement"): every tensor at the full rate, 30 epochs, light augmentation.
train::TrainConfig adaptation_recipe(train::ParentModel parent, int epochs, int threads) {
  train::TrainConfig c = train::inherit_from_parent(train::TrainConfig{}, parent);
  c.adf.optimiser.epochs = epochs;
  c.adf.augment.gain_sd = 0.2;
  c.adf.augment.electrode_shift = 0.3;
  c.adf.augment.noise_snr_db = 20;
  c.adf.augment.shift_s = 0.02;
  c.threads = threads;
  c.baselines = false;
  c.init = train::InitOptions{std::move(parent), false, true};
  return c;
}

}  // namespace

int run_record(int argc, char** argv) {
  Args args("record",
            "A guided recording: shows a protocol's cues (the gesture to make, a countdown, the rest) on the console and the "
            "terminal, writes the device streams to a recording file as they arrive (SWMR: a crash loses at most the last "
            "second), and labels it from the cues. With --adapt, adapts a parent model on it once the protocol is done.");
  args.required("protocol", "P.json|NAME", "the protocol: gestures, repetitions, hold, rest and lead-in times; a file, or a shipped one "
                "by name: paper-grasps (the seven grasps), myo-dataset (the Myo Armband Dataset's gestures)")
      .required("emg", "URL", "the sEMG stream (armband protocol): tcp://, tcp-listen://, udp://, serial://, file://")
      .option("hand-imu", "URL", "the hand IMU (LP-BUS)")
      .option("forearm-imu", "URL", "the forearm IMU (LP-BUS)")
      .required("out", "FILE.h5", "the recording to write")
      .option("emg-channels", "N", "sEMG channels of the armband stream (default: the parent's with --adapt, else 64)")
      .option("emg-rate", "HZ", "the sEMG's nominal rate (default: the parent's with --adapt, else 2000)")
      .option("layout", "RxC", "the electrodes' grid written to the file (default: 4x16 for 64 channels, 1x8 for 8)")
      .option("imu-rate", "HZ", "the IMUs' nominal rate", "400")
      .option("lpbus-config", "HEX", "the IMUs' LP-BUS configuration register until they send one", "0x00041806")
      .option("pause-after", "SECONDS", "a stream silent this long pauses the cues (the cue in progress starts over)", "0.5")
      .flag("refine-onsets", "once closed, move each hold's start and end to where its sEMG energy rises and falls (near the cue)")
      .option("subject", "NAME", "who is recorded (the file's subject)", "")
      .option("session", "NAME", "which session (the file's session)", "")
      .option("adapt", "PARENT.safetensors", "after the last cue, adapt this model on the recording (docs/training.md's recipe)")
      .option("model-out", "FILE.safetensors", "with --adapt: where the adapted model goes")
      .option("epochs", "N", "with --adapt: ADF-Net's epochs", "30")
      .option("threads", "N", "with --adapt: training threads", "1");
  add_console_options(args, "also show the cues, the sEMG energy map and the links on the operator's console");
  add_key_options(args, {"emg", "hand-imu", "forearm-imu"});
  args.epilog(
      "Example, the paper's seven grasps once each (about 55 s) with the console:\n"
      "  midhmi record --protocol paper-grasps --emg tcp-listen://127.0.0.1:7000 \\\n"
      "      --hand-imu tcp-listen://127.0.0.1:7001 --forearm-imu tcp-listen://127.0.0.1:7002 --out me.h5 \\\n"
      "      --console 127.0.0.1:8080 --adapt models/default-midhmi.safetensors --model-out me.safetensors\n"
      "Ctrl-C (SIGINT, SIGTERM) stops early and leaves a valid file with the labels of the cues completed.");
  if (!args.parse(argc, argv, std::cout)) return 0;

  online::GuidedProtocol protocol = online::GuidedProtocol::find(args.get("protocol"));
  std::optional<train::ParentModel> parent;
  if (auto p = args.get_optional("adapt")) {
    if (!args.has("model-out")) throw UsageError("--adapt needs --model-out, where the adapted model goes");
    parent = train::ParentModel::read(*p);
  } else if (args.has("model-out")) {
    throw UsageError("--model-out needs --adapt PARENT");
  }
  const long epochs = args.get_int("epochs"), threads = args.get_int("threads");
  if (epochs < 1 || threads < 1) throw UsageError("--epochs and --threads must be at least 1");

  // A recording is never written over: what was recorded before is kept.
  if (std::error_code ec; std::filesystem::exists(args.get("out"), ec))
    throw UsageError("--out " + args.get("out") + " exists already: give a new name (a recording is never overwritten)");
  online::GuidedRecorderOptions o;
  o.emg_channels = 64;
  o.emg_rate_hz = 2000;
  std::vector<std::string> parent_classes;
  if (parent) {
    try {
      const auto adf = parent->metadata.networks.find("adf");
      if (adf == parent->metadata.networks.end()) throw UsageError("--adapt " + parent->name + ": it has no gesture network ('adf') to adapt");
      o.emg_channels = adf->value("emg_channels", 64);
      parent_classes = adf->at("classes").get<std::vector<std::string>>();
    } catch (const nlohmann::json::exception&) {
      throw UsageError("--adapt " + parent->name + ": its gesture network's configuration has no channel count or classes");
    }
    o.emg_rate_hz = parent->metadata.window.rate_hz;
  }
  if (args.has("emg-channels")) o.emg_channels = int(args.get_int("emg-channels"));
  if (args.has("emg-rate")) o.emg_rate_hz = args.get_double("emg-rate");
  if (o.emg_channels < 1 || o.emg_channels > 1024) throw UsageError("--emg-channels must be 1..1024");
  if (!(o.emg_rate_hz > 0 && o.emg_rate_hz <= 100000)) throw UsageError("--emg-rate must lie in (0, 100000] Hz");
  o.emg_layout = args.get_optional("layout").value_or(online::default_emg_layout(o.emg_channels));
  if (!o.emg_layout.empty()) {
    int rows = 0, columns = 0;
    char tail = 0;
    if (std::sscanf(o.emg_layout.c_str(), "%dx%d%c", &rows, &columns, &tail) != 2 || rows < 1 || columns < 1 || rows * columns != o.emg_channels)
      throw UsageError("--layout " + o.emg_layout + ": expected ROWSxCOLUMNS with " + std::to_string(o.emg_channels) + " electrodes in all");
  }
  o.imu_rate_hz = args.get_double("imu-rate");
  if (!(o.imu_rate_hz > 0 && o.imu_rate_hz <= 100000)) throw UsageError("--imu-rate must lie in (0, 100000] Hz");
  o.pause_after_s = args.get_double("pause-after");
  if (!(o.pause_after_s > 0 && o.pause_after_s <= 60)) throw UsageError("--pause-after must lie in (0, 60] s");
  o.reader.lpbus_config = drivers::lpbus::Config::parse(args.get("lpbus-config"));
  o.refine_onsets = args.has("refine-onsets");
  o.info.subject = args.get("subject");
  o.info.session = args.get("session");
  if (parent) {
    for (const auto& name : protocol.classes())
      if (std::find(parent_classes.begin(), parent_classes.end(), name) == parent_classes.end())
        throw UsageError("--adapt " + parent->name + ": the protocol's class '" + name + "' is not one of the model's " +
                         nlohmann::json(parent_classes).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    o.label_names = parent_classes;  // so that the file trains the parent
  }

  online::GuidedStreams streams{args.get("emg"), args.get_optional("hand-imu").value_or(""), args.get_optional("forearm-imu").value_or(""),
                                link_key(args, "emg"), link_key(args, "hand-imu"), link_key(args, "forearm-imu")};
  // The console first: a busy port or a bad token file stops here, before any file exists.
  std::unique_ptr<online::Console> console =
      open_console(args, "record",
                   {.mode = online::ConsoleMode::record, .source = args.get("protocol"), .classes = protocol.classes(),
                    .layout = o.emg_layout, .emg_channels = o.emg_channels, .window_step_s = 0.1},
                   streams.emg_key);
  online::GuidedRecorder recorder(protocol, streams, args.get("out"), o);
  if (console) recorder.attach_console(*console);
  online::ConsoleCue::State shown = online::ConsoleCue::State::done;
  int shown_index = -1;
  // A terminal gets a countdown on the cue's own line; a file or a pipe a line per cue.
  const bool tty = ::isatty(2) == 1;
  recorder.on_cue([&](const online::ConsoleCue& c) {
    const bool same = c.state == shown && c.index == shown_index;
    if (same && !tty) return;
    if (same) {
      if (c.state == online::ConsoleCue::State::hold || c.state == online::ConsoleCue::State::rest ||
          c.state == online::ConsoleCue::State::lead_in)
        std::cerr << "\r    " << format_number(std::round(c.remaining_s * 10) / 10) << " s left   " << std::flush;
      return;
    }
    if (tty && shown_index >= 0) std::cerr << "\n";
    shown = c.state;
    shown_index = c.index;
    print_cue(c);
  });
  recorder.on_message([](const std::string& m) { std::cerr << "midhmi record: warning: " << m << "\n"; });
  std::cerr << "midhmi record: " << protocol.name << ": " << protocol.holds() << " holds, about "
            << format_number(std::round(protocol.duration_s())) << " s; writing " << args.get("out") << "\n";
  stop_on_signals();
  const online::GuidedResult r = recorder.run(&stop_requested());
  std::cerr << "midhmi record: " << (r.completed ? "complete" : "stopped early") << ": labels=" << r.labels.size()
            << " gaps=" << r.gaps.size() << " emg_samples=" << r.emg_samples << " hand_imu_samples=" << r.hand_imu_samples
            << " forearm_imu_samples=" << r.forearm_imu_samples << " dropped=" << r.dropped << " file=" << args.get("out") << "\n";
  if (o.refine_onsets) {
    long moved = 0;
    double shift = 0;
    for (const auto& c : r.onsets)
      if (c.refined) {
        ++moved;
        shift += c.start_shift_s;
      }
    std::cerr << "midhmi record: onsets refined for " << moved << " of " << r.onsets.size() << " holds"
              << (moved ? ", the starts moved by " + format_number(std::round(shift / double(moved) * 1000)) + " ms on average" : "") << "\n";
  }
  for (const auto& g : r.gaps)
    std::cerr << "midhmi record: gap " << format_number(g.t_start) << "-" << format_number(g.t_end) << " s (" << g.cue << " started over)\n";
  if (!parent) return r.completed ? 0 : 130;
  if (!r.completed) {
    std::cerr << "midhmi record: the protocol was not completed: --adapt skipped\n";
    return 130;
  }
  train::TrainData data;
  data.train.recordings.push_back(io::read_recording(args.get("out")));
  data.train.sources.push_back(args.get("out"));
  const std::string parent_name = parent->name;
  train::TrainConfig config = adaptation_recipe(std::move(*parent), int(epochs), int(threads));
  std::cerr << "midhmi record: adapting " << parent_name << " on " << args.get("out") << " (" << epochs << " epochs)\n";
  train::TrainedModel model = train::train_model(data, config, {}, [](const std::string& n) { std::cerr << "midhmi record: " << n << "\n"; });
  model.write(args.get("model-out"));
  std::cerr << "midhmi record: wrote " << args.get("model-out") << "\n";
  return 0;
}

}  // namespace midhmi::cli
