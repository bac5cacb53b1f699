// midhmi eval-baselines: the classical HTD baselines, on the Myo Armband
// Dataset's layout (train on training0, test on Test0 and Test1; the table
// of docs/evaluation.md) or on any recordings (--train, --test) with the
// very windows, filters and labels `midhmi train` uses.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "training_data.hpp"
#include "midhmi/eval/emg_baselines.hpp"
#include "midhmi/train/baselines.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::cli {
namespace {

// --train / --test: one table of the classifiers on the test recordings.
int baselines_on_recordings(const Args& args) {
  if (!args.has("test")) throw UsageError("--train needs --test: the recordings the classifiers are scored on");
  train::TrainData data;
  data.train = read_recordings(args.get_list("train"), "--train");
  if (args.has("val")) data.validation = read_recordings(args.get_list("val"), "--val");
  data.test = read_recordings(args.get_list("test"), "--test");
  train::TrainConfig c;
  c.fusion = models::AdfFusion::emg_only;  // the baselines read sEMG alone
  apply_window_options(args, c);
  const train::Dataset d = train::build_training_dataset(data, c, false);
  train::BaselineOptions o;
  o.classifiers = args.get_list("classifiers");
  o.thresholds = feature_thresholds(args);
  const nlohmann::json r = train::classical_baselines(d, d.test, o);
  std::cout << "| classifier | test CA | macro F1 | windows |\n|---|---:|---:|---:|\n";
  for (const auto& name : o.classifiers) {
    const auto& x = r.at(name);
    char buf[128];
    std::snprintf(buf, sizeof buf, "| %s | %.1f %% | %.3f | %zu |\n", name.c_str(), 100 * x.at("CA").get<double>(),
                  x.at("macro_F1").get<double>(), x.at("windows").get<std::size_t>());
    std::cout << buf;
  }
  if (args.has("per-subject")) {
    std::cout << "\n";
    for (const auto& name : o.classifiers)
      for (const auto& [source, x] : r.at(name).at("per_recording").items())
        std::cout << name << "," << source << "," << x.at("CA").get<double>() << "," << x.at("windows").get<std::size_t>() << "\n";
  }
  std::cerr << "midhmi eval-baselines: " << all_windows(d.train).size() << " training windows of "
            << data.train.recordings.size() << " recordings (" << d.samples.length << " samples every " << d.samples.step << ")\n";
  return 0;
}

}  // namespace

int run_eval_baselines(int argc, char** argv) {
  Args args("eval-baselines",
            "Classical baselines (LDA, KNN, random forest on Hudgins' time-domain features). With --data: the Myo Armband "
            "Dataset's protocol, each subject's training0 session against Test0 and Test1, at the paper's 75 ms / 37.5 ms "
            "windows and the data set's customary 260 ms windows (25 ms step). With --train and --test: any recordings, with "
            "the windows, filters and labels `midhmi train` uses for the same options.");
  args.option("data", "DIR", "the Myo Armband Dataset (e.g. ../shared/data/myo-armband-evaluation)")
      .option("train", "FILES", "training recordings (files or folders of .h5)")
      .option("val", "FILES", "validation recordings (as midhmi train: without them, segment tails are held out)")
      .option("test", "FILES", "test recordings")
      .option("classifiers", "LIST", "comma-separated: LDA, KNN, DT, RF", "LDA,KNN,RF");
  add_feature_threshold_options(args);
  args.flag("per-subject", "also print every subject's (every test recording's) accuracies")
      .option("subjects", "LIST", "with --data: only these subjects (e.g. Female0,Male3)")
      .flag("adf", "with --data: also ADF-Net (emg_only) trained per subject by midhmi train's code, validation from segment tails")
      .option("adf-epochs", "N", "ADF-Net epochs", "30")
      .option("seed", "N", "ADF-Net's seed", "1")
      .option("threads", "N", "ADF-Net's training threads", "2");
  add_window_options(args);
  if (!args.parse(argc, argv, std::cout)) return 0;
  if (args.has("data") == args.has("train")) throw UsageError("give exactly one of --data (the Myo Armband Dataset) or --train");
  if (args.has("train")) return baselines_on_recordings(args);
  auto subjects = eval::myo_dataset_subjects(args.get("data"));
  if (args.has("subjects")) {
    const auto wanted = args.get_list("subjects");
    std::erase_if(subjects, [&](const eval::BaselineSubject& b) { return std::find(wanted.begin(), wanted.end(), b.name) == wanted.end(); });
    if (subjects.empty()) throw UsageError("--subjects: none of them is in the data set");
  }
  for (const auto& [label, timing] : {std::pair<std::string, signal::WindowTiming>{"75 ms / 37.5 ms windows", {0.075, 0.0375}},
                                      std::pair<std::string, signal::WindowTiming>{"260 ms / 25 ms windows", {0.26, 0.025}}}) {
    eval::BaselineSetup setup;
    setup.label = label;
    setup.timing = timing;
    setup.classifiers = args.get_list("classifiers");
    setup.thresholds = feature_thresholds(args);
    auto results = eval::run_baselines(subjects, setup);
    if (args.has("adf")) {
      train::TrainConfig c;
      c.fusion = models::AdfFusion::emg_only;
      c.timing = timing;
      c.train_force = c.train_stationarity = false;
      c.baselines = false;
      c.adf.optimiser.epochs = int(args.get_int("adf-epochs"));
      c.seed = std::uint64_t(args.get_int("seed"));
      c.threads = int(args.get_int("threads"));
      for (const auto& b : subjects) {
        const train::TrainData data = eval::baseline_train_data(b);
        const auto m = train::train_model(data, c);
        for (std::size_t i = 0; i < b.tests.size(); ++i) {
          const auto& r = m.metrics.at("gesture").at("per_recording").at(data.test.sources[i]);
          results.push_back({b.name, "ADF-Net emg_only", b.tests[i].session, r.at("CA").get<double>(),
                             r.at("windows").get<std::size_t>()});
        }
        std::cerr << "midhmi eval-baselines: " << label << ": ADF-Net trained for " << b.name << "\n";
      }
    }
    std::cout << eval::baseline_table(results, label) << "\n";
    if (args.has("per-subject")) {
      for (const auto& r : results)
        std::cout << r.subject << "," << r.classifier << "," << r.test_session << "," << r.accuracy << "," << r.windows << "\n";
      std::cout << "\n";
    }
  }
  return 0;
}

}  // namespace midhmi::cli
