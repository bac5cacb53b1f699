// midhmi eval-ablation: the paper's ablation on simulated (or recorded)
// sessions: ADF-Net's gesture CA for every fusion with and without
// attention, and MCF-Net's force R2 for emg_only and dual with and without
// attention, per subject (train on all sessions but the last, test on the
// last), as mean and spread over subjects and seeds (docs/evaluation.md).
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "args.hpp"
#include "commands.hpp"
#include "input_files.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/io/recording_check.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::cli {
namespace {

struct Cell {
  std::vector<double> values;
  std::string text() const { return mean_sd(values).text(3); }
};

}  // namespace

int run_eval_ablation(int argc, char** argv) {
  Args args("eval-ablation",
            "Trains ADF-Net with each fusion (emg_only, data, feature, dual) with and without attention, and MCF-Net "
            "emg_only and dual with and without attention, per subject (all sessions but the last train, the last "
            "tests), and prints the mean and sample standard deviation over subjects and seeds.");
  args.required("data", "DIR", "recordings (e.g. from midhmi simulate), at least two sessions per subject")
      .option("seeds", "LIST", "training seeds", "1")
      .option("epochs", "N", "ADF-Net epochs", "6")
      .option("force-epochs", "N", "MCF-Net epochs", "6")
      .option("fe-blocks", "N", "residual blocks per feature extractor", "1")
      .option("threads", "N", "training threads", "2")
      .flag("no-force", "skip the MCF-Net part");
  if (!args.parse(argc, argv, std::cout)) return 0;
  // Recordings by subject.
  std::map<std::string, std::vector<std::pair<std::string, io::Recording>>> by_subject;
  // Sessions in natural order: the last of each subject is its test session.
  const auto files = expand_inputs({args.get("data")}, {".h5", ".hdf5"}, ".h5 recordings", "--data");
  for (const auto& f : files) {
    io::Recording r = io::read_untrusted_recording(f);
    by_subject[r.subject].emplace_back(f.string(), std::move(r));
  }
  for (const auto& [subject, sessions] : by_subject)
    if (sessions.size() < 2) throw InputError(args.get("data") + ": subject '" + subject + "' has one session; the ablation needs two or more");

  std::vector<std::uint64_t> seeds;
  for (const auto& s : args.get_list("seeds")) seeds.push_back(std::uint64_t(std::stoull(s)));
  auto split = [&](const std::vector<std::pair<std::string, io::Recording>>& sessions) {
    train::TrainData d;
    for (std::size_t i = 0; i + 1 < sessions.size(); ++i) {
      d.train.sources.push_back(sessions[i].first);
      d.train.recordings.push_back(sessions[i].second);
    }
    d.test.sources.push_back(sessions.back().first);
    d.test.recordings.push_back(sessions.back().second);
    return d;
  };
  train::TrainConfig base;
  base.fe_blocks = int(args.get_int("fe-blocks"));
  base.threads = int(args.get_int("threads"));
  base.adf.optimiser.epochs = int(args.get_int("epochs"));
  base.mcf.optimiser.epochs = int(args.get_int("force-epochs"));
  base.train_stationarity = false;

  const std::vector<models::AdfFusion> fusions = {models::AdfFusion::emg_only, models::AdfFusion::data, models::AdfFusion::feature,
                                                  models::AdfFusion::dual};
  std::map<std::pair<int, bool>, Cell> ca;
  for (const auto& [subject, sessions] : by_subject) {
    const auto data = split(sessions);
    for (std::size_t f = 0; f < fusions.size(); ++f)
      for (bool attention : {false, true})
        for (auto seed : seeds) {
          train::TrainConfig c = base;
          c.fusion = fusions[f];
          c.attention = attention;
          c.train_force = false;
          c.seed = seed;
          const auto m = train::train_model(data, c);
          ca[{int(f), attention}].values.push_back(m.metrics.at("gesture").at("CA").get<double>());
          std::cerr << "midhmi eval-ablation: " << subject << " ADF-Net " << models::to_string(fusions[f])
                    << (attention ? " +att" : " -att") << " seed " << seed << ": CA "
                    << m.metrics.at("gesture").at("CA").get<double>() << "\n";
        }
  }
  std::cout << "| ADF-Net fusion | CA without attention | CA with attention |\n|---|---:|---:|\n";
  for (std::size_t f = 0; f < fusions.size(); ++f)
    std::cout << "| " << models::to_string(fusions[f]) << " | " << ca[{int(f), false}].text() << " | " << ca[{int(f), true}].text()
              << " |\n";

  if (!args.has("no-force")) {
    std::map<std::pair<int, bool>, Cell> r2;
    const std::vector<models::McfFusion> mf = {models::McfFusion::emg_only, models::McfFusion::dual};
    for (const auto& [subject, sessions] : by_subject) {
      const auto data = split(sessions);
      for (std::size_t f = 0; f < mf.size(); ++f)
        for (bool attention : {false, true})
          for (auto seed : seeds) {
            train::TrainConfig c = base;
            c.fusion = models::AdfFusion::emg_only;  // the gesture network is not what this part measures
            c.adf.optimiser.epochs = 1;
            c.force_fusion = mf[f];
            c.attention = attention;
            c.seed = seed;
            const auto m = train::train_model(data, c);
            // R2 over all grasp gestures: the mean of the per-gesture R2.
            double sum = 0;
            int n = 0;
            for (const auto& [g, v] : m.metrics.at("force").items())
              if (v.contains("R2")) {
                sum += v.at("R2").get<double>();
                ++n;
              }
            if (n) r2[{int(f), attention}].values.push_back(sum / n);
            std::cerr << "midhmi eval-ablation: " << subject << " MCF-Net " << models::to_string(mf[f])
                      << (attention ? " +att" : " -att") << " seed " << seed << ": mean R2 " << (n ? sum / n : 0.0) << "\n";
          }
    }
    std::cout << "\n| MCF-Net inputs | force R2 without attention | force R2 with attention |\n|---|---:|---:|\n";
    for (std::size_t f = 0; f < mf.size(); ++f)
      std::cout << "| " << models::to_string(mf[f]) << " | " << r2[{int(f), false}].text() << " | " << r2[{int(f), true}].text()
                << " |\n";
  }
  return 0;
}

}  // namespace midhmi::cli
