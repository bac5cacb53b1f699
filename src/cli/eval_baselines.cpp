// midhmi eval-baselines: classical HTD baselines on the Myo Armband
// Dataset (train on training0, test on Test0 and Test1), the table of
// docs/evaluation.md.
#include <algorithm>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "midhmi/eval/emg_baselines.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::cli {

int run_eval_baselines(int argc, char** argv) {
  Args args("eval-baselines",
            "Trains LDA, KNN and random forest on HTD features of each subject's training0 session of the Myo Armband "
            "Dataset and tests them on Test0 and Test1, at the paper's 75 ms / 37.5 ms windows and the data set's "
            "customary 260 ms windows (25 ms step).");
  args.required("data", "DIR", "the data set (e.g. ../shared/data/myo-armband-evaluation)")
      .option("classifiers", "LIST", "comma-separated: LDA, KNN, DT, RF", "LDA,KNN,RF")
      .option("zc-threshold", "UNITS", "ZC threshold in the recording's units", "1")
      .option("ssc-threshold", "UNITS2", "SSC threshold in squared units", "1")
      .flag("per-subject", "also print every subject's accuracies")
      .option("subjects", "LIST", "only these subjects (e.g. Female0,Male3)")
      .flag("adf", "also ADF-Net (emg_only) trained per subject by midhmi train's code, validation from segment tails")
      .option("adf-epochs", "N", "ADF-Net epochs", "30")
      .option("seed", "N", "ADF-Net's seed", "1")
      .option("threads", "N", "ADF-Net's training threads", "2");
  if (!args.parse(argc, argv, std::cout)) return 0;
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
    setup.thresholds = {args.get_double("zc-threshold"), args.get_double("ssc-threshold")};
    auto results = eval::run_baselines(subjects, setup);
    if (args.has("adf")) {
      train::TrainConfig c;
      c.fusion = models::AdfFusion::emg_only;
      c.timing = timing;
      c.train_force = c.train_stationarity = false;
      c.adf.optimiser.epochs = int(args.get_int("adf-epochs"));
      c.seed = std::uint64_t(args.get_int("seed"));
      c.threads = int(args.get_int("threads"));
      for (const auto& b : subjects) {
        train::TrainData data;
        data.train.recordings = {b.train};
        data.train.sources = {b.name + "/" + b.train.session};
        for (const auto& t : b.tests) {
          data.test.recordings.push_back(t);
          data.test.sources.push_back(b.name + "/" + t.session);
        }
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
