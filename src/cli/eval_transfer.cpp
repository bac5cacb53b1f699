// midhmi eval-transfer: per subject of the Myo Armband Dataset's evaluation
// group, ADF-Net from scratch, pre-trained and adapted, pre-trained only,
// and adapted on the first cycle of training0, beside LDA and the random
// forest; tested on Test0 and Test1 (docs/evaluation.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "training_data.hpp"
#include "midhmi/eval/emg_baselines.hpp"
#include "midhmi/eval/transfer_evaluation.hpp"

namespace midhmi::cli {

int run_eval_transfer(int argc, char** argv) {
  Args args("eval-transfer",
            "The Myo Armband Dataset's evaluation group, per subject: ADF-Net (1) trained from scratch on training0, (2) "
            "pre-trained (--parent) and adapted on training0, (3) pre-trained only, (4) adapted on the first cycle of "
            "training0, (5) pre-trained with its BatchNorm statistics re-estimated on training0 without its labels (midhmi adapt), beside LDA and the random forest on the same windows (on training0, and on its first cycle); each "
            "tested on Test0 and Test1. The architecture, window and preprocessing are the parent's (scripts/pretrain-myo.sh "
            "builds one per window setting).");
  args.required("data", "DIR", "the evaluation group (e.g. ../shared/data/myo-armband-evaluation)")
      .required("parent", "MODEL.safetensors", "the pre-trained model")
      .option("rows", "LIST", "which of the rows 1-5", "1,2,3,4,5")
      .option("subjects", "LIST", "only these subjects (e.g. Female0,Male3)")
      .option("scratch-epochs", "N", "row 1's epochs (default: --epochs)")
      .option("adapt-epochs", "N", "rows 2 and 4's epochs (default: --epochs)")
      .option("first-cycle", "N", "row 4: the first N repetitions of training0 (one cycle of the 7 gestures)", "7")
      .option("classifiers", "LIST", "the baselines", "LDA,RF");
  add_feature_threshold_options(args);
  args.flag("per-subject", "also print every subject's accuracies (subject,method,session,CA,windows)");
  add_training_options(args);
  add_adaptation_options(args);
  if (!args.parse(argc, argv, std::cout)) return 0;

  eval::TransferSetup s;
  s.config = training_config(args);
  s.config.train_force = s.config.train_stationarity = false;
  apply_parent(args, s.config, train::ParentModel::read(args.get("parent")), "--parent " + args.get("parent"));
  if (args.has("scratch-epochs")) s.scratch_epochs = int(args.get_int("scratch-epochs"));
  if (args.has("adapt-epochs")) s.adapt_epochs = int(args.get_int("adapt-epochs"));
  s.first_cycle = int(args.get_int("first-cycle"));
  if (s.first_cycle < 1) throw UsageError("--first-cycle must be at least 1");
  s.rows.clear();
  for (const auto& r : args.get_list("rows")) {
    if (r.size() != 1 || r[0] < '1' || r[0] > '5') throw UsageError("--rows: '" + r + "' is not one of 1, 2, 3, 4, 5");
    s.rows.push_back(std::stoi(r));
  }
  s.classifiers = args.get_list("classifiers");
  s.thresholds = feature_thresholds(args);

  auto subjects = eval::myo_dataset_subjects(args.get("data"));
  if (args.has("subjects")) {
    const auto wanted = args.get_list("subjects");
    std::erase_if(subjects, [&](const eval::BaselineSubject& b) { return std::find(wanted.begin(), wanted.end(), b.name) == wanted.end(); });
    if (subjects.empty()) throw UsageError("--subjects: none of them is in the data set");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto results = eval::run_transfer(subjects, s, [&](const std::string& line) { std::cerr << "midhmi eval-transfer: " << line << "\n"; });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The window as the parent was trained with it (75 ms / 37.5 ms), else in samples.
  const models::WindowSpec& w = s.config.init->parent.metadata.window;
  double length_s = w.length / w.rate_hz, step_s = w.step / w.rate_hz;
  const auto& training = s.config.init->parent.metadata.extra.value("training", nlohmann::json::object());
  if (training.contains("window_s") && training.at("window_s").size() == 2) {
    length_s = training.at("window_s").at(0).get<double>();
    step_s = training.at("window_s").at(1).get<double>();
  }
  char title[128];
  std::snprintf(title, sizeof title, "%g ms / %g ms windows", 1000.0 * length_s, 1000.0 * step_s);
  std::cout << eval::baseline_table(results, title) << "\n";
  if (args.has("per-subject")) {
    for (const auto& r : results)
      std::cout << r.subject << "," << r.classifier << "," << r.test_session << "," << r.accuracy << "," << r.windows << "\n";
    std::cout << "\n";
  }
  std::cerr << "midhmi eval-transfer: " << subjects.size() << " subjects in " << int(seconds) << " s (parent "
            << s.config.init->parent.name << ")\n";
  return 0;
}

}  // namespace midhmi::cli
