// midhmi train: ADF-Net, the per-gesture MCF-Nets and the stationarity MLP
// from recordings, into one model file (docs/training.md). With --imu-csv,
// the stationarity MLP alone from IMU CSV trials with a label column.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "input_files.hpp"
#include "training_data.hpp"
#include "trial_selection.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/train/session_rows.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::cli {
namespace {

namespace fs = std::filesystem;

std::string duration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s / 60), int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s / 3600), int(s / 60) % 60);
  return buf;
}

void print_progress(const train::EpochReport& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-10s epoch %3d/%-3d loss %.4f  train %s %.3f  val %s %.3f  %.0f items/s  ETA %s%s\n",
                r.network.c_str(), r.epoch, r.epochs, r.loss, r.metric.c_str(), r.train_metric, r.metric.c_str(), r.val_metric,
                r.items_per_s, duration(r.eta_s).c_str(), r.best ? "  *" : "");
  std::cerr << buf;
}

// The model file (--out) and, with --metrics, its metrics.
void write_model(const Args& args, train::TrainedModel& m) {
  m.write(args.get("out"));
  if (auto path = args.get_optional("metrics")) {
    OutputFile mf(*path);
    mf.stream() << m.metrics.dump(2) << "\n";
    mf.commit();
  }
}

int train_from_imu_csv(const Args& args, const train::TrainConfig& c, const train::Progress& progress) {
  io::ImuCsvOptions o;
  o.stationary_column = args.get("label-column");
  o.require_stationary = true;
  auto read = [&](const std::vector<std::string>& files) {
    std::vector<io::ImuCsv> trials;
    for (const auto& f : files) trials.push_back(io::read_imu_csv(f, o));
    return trials;
  };
  auto paths = [](const std::vector<fs::path>& p) {
    std::vector<std::string> s;
    for (const auto& x : p) s.push_back(x.string());
    return s;
  };
  const std::string half = args.get_choice("half", {"all", "odd", "even"});
  const auto train_trials = read(paths(select_trials(args.get_list("imu-csv"), half, "--imu-csv")));
  const auto val_trials = args.has("val") ? read(paths(select_trials(args.get_list("val"), "all", "--val"))) : std::vector<io::ImuCsv>{};
  auto m = train::train_stationarity_model(train_trials, val_trials, c, progress);
  write_model(args, m);
  std::cerr << "midhmi train: wrote " << args.get("out") << " (zupt: validation accuracy "
            << m.metrics["stationarity"]["accuracy"].get<double>() << ")\n";
  return 0;
}

}  // namespace

int run_train(int argc, char** argv) {
  Args args("train",
            "Trains ADF-Net, one MCF-Net per grasp gesture and the stationarity MLP on recordings, and writes one model "
            "file (safetensors, the contract of docs/model-file.md) that the Decoder and PyTorch load.");
  args.option("data", "DIRS_OR_FILES", "recordings, split 3:1:1 by session within each subject")
      .option("train", "FILES", "explicit training recordings (instead of --data)")
      .option("val", "FILES", "explicit validation recordings (default: a held-out tail of each training segment)")
      .option("test", "FILES", "explicit test recordings (metrics)")
      .option("imu-csv", "FILES_OR_DIRS", "train only the stationarity MLP on IMU CSV trials (midhmi pose format)")
      .option("label-column", "NAME", "with --imu-csv: the 0/1 stationarity column", "stationary")
      .option("half", "all|odd|even", "with --imu-csv: every trial, or every other one in natural name order (odd: 1st, 3rd, ...)", "all")
      .required("out", "MODEL.safetensors", "the model file to write")
      .option("metrics", "METRICS.json", "test (or validation) metrics: gesture CA, confusion, force R2, stationarity accuracy")
      .flag("no-force", "skip the MCF-Nets")
      .flag("no-stationarity", "skip the stationarity MLP")
      .flag("quiet", "no progress lines");
  add_training_options(args);
  add_adaptation_options(args);
  args.option("init", "PARENT.safetensors", "start from a trained model: its architecture, preprocessing and window, its "
              "weights; the new recordings adapt it");
  args.epilog(
      "Examples:\n"
      "  midhmi train --data recordings/ --out model.safetensors\n"
      "  midhmi train --train s1.h5,s2.h5,s3.h5 --val s4.h5 --test s5.h5 --fusion emg_only --out m.safetensors\n"
      "  midhmi train --imu-csv ../shared/data/pyshoe-vicon --half odd --label-column zv_vicon --out zupt.safetensors\n"
      "Progress (stderr): network, epoch, loss, train and validation CA (or R2), items/s, ETA; '*' marks a new best.");
  if (!args.parse(argc, argv, std::cout)) return 0;
  train::TrainConfig c = training_config(args);
  if (args.has("init")) {
    apply_parent(args, c, train::ParentModel::read(args.get("init")), "--init " + args.get("init"));
  } else {
    for (const char* o : {"keep-normalisation", "adapt", "feature-lr-scale"})
      if (args.has(o)) throw UsageError(std::string("--") + o + " adapts a parent model: it needs --init");
  }
  const bool quiet = args.has("quiet");
  const train::Progress progress = quiet ? train::Progress{} : train::Progress(print_progress);
  const train::Notice notice = [&](const std::string& s) {
    if (!quiet) std::cerr << "midhmi train: " << s << "\n";
  };

  const int sources = int(args.has("data")) + int(args.has("train")) + int(args.has("imu-csv"));
  if (sources != 1) throw UsageError("give exactly one of --data, --train or --imu-csv");
  if (args.has("imu-csv")) {
    if (args.has("test")) throw UsageError("--test is not used with --imu-csv");
    return train_from_imu_csv(args, c, progress);
  }

  train::TrainData data;
  if (!args.has("scratch")) {
    // More data than memory comfortably holds: the same model through a scratch file.
    std::uintmax_t bytes = 0;
    for (const char* o : {"data", "train", "val", "test"})
      if (args.has(o))
        for (const auto& f : expand_inputs(args.get_list(o), {".h5", ".hdf5"}, ".h5 recordings", std::string("--") + o))
          bytes += std::filesystem::file_size(f);
    if (const auto dir = train::automatic_scratch_dir(bytes)) {
      c.scratch_dir = *dir;
      char gb[32];
      std::snprintf(gb, sizeof gb, "%.1f", double(bytes) / 1e9);
      notice(std::string(gb) + " GB of recordings: training through a scratch file in " +
             c.scratch_dir.string() + " (the same model; --scratch DIR to choose the place, --scratch off to hold them in memory)");
    }
  }
  // With a scratch file the recordings' sEMG stays on disk until the dataset reads each in turn.
  const bool lazy = !c.scratch_dir.empty();
  if (args.has("data")) {
    if (args.has("val") || args.has("test")) throw UsageError("--val and --test go with --train, not --data");
    train::RecordingSet all = read_recordings(args.get_list("data"), "--data", lazy);
    data = train::split_by_subject(all);
  } else {
    data.train = read_recordings(args.get_list("train"), "--train", lazy);
    if (args.has("val")) data.validation = read_recordings(args.get_list("val"), "--val", lazy);
    if (args.has("test")) data.test = read_recordings(args.get_list("test"), "--test", lazy);
  }
  notice(std::to_string(data.train.recordings.size()) + " training, " + std::to_string(data.validation.recordings.size()) +
         " validation, " + std::to_string(data.test.recordings.size()) + " test recordings; " + std::to_string(c.threads) +
         " threads, seed " + std::to_string(c.seed));

  auto m = train::train_model(data, c, progress, notice);
  write_model(args, m);
  std::string summary = "wrote " + args.get("out");
  if (m.metrics.contains("gesture")) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "; %s gesture CA %.1f%%", m.metrics.value("split", std::string("test")).c_str(),
                  100.0 * m.metrics["gesture"]["CA"].get<double>());
    summary += buf;
    if (m.metrics.contains("baselines")) {
      std::string b;
      for (const auto& [name, r] : m.metrics["baselines"].items()) {
        if (!r.contains("CA")) continue;
        std::snprintf(buf, sizeof buf, "%s%s %.1f%%", b.empty() ? "" : ", ", name.c_str(), 100.0 * r["CA"].get<double>());
        b += buf;
      }
      if (!b.empty()) summary += " (" + b + " on the same windows)";
    }
  }
  std::cerr << "midhmi train: " << summary << "\n";
  return 0;
}

}  // namespace midhmi::cli
