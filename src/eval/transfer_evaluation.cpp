#include "midhmi/eval/transfer_evaluation.hpp"

#include <chrono>
#include <cstdio>
#include <optional>

#include "midhmi/core/error.hpp"
#include "midhmi/train/baselines.hpp"
#include "midhmi/train/per_recording.hpp"
#include "midhmi/train/export.hpp"
#include "midhmi/train/statistics_adaptation.hpp"

namespace midhmi::eval {
namespace {

using nlohmann::json;

train::TrainData data_of(const BaselineSubject& b, const io::Recording& train_session) {
  train::TrainData d;
  d.train.recordings = {train_session};
  d.train.sources = {b.name + "/" + train_session.session};
  for (const auto& t : b.tests) {
    d.test.recordings.push_back(t);
    d.test.sources.push_back(b.name + "/" + t.session);
  }
  return d;
}

void add_per_recording(std::vector<BaselineResult>& out, const BaselineSubject& b, const std::string& method,
                       const train::TrainData& data, const json& per_recording) {
  for (std::size_t k = 0; k < b.tests.size(); ++k) {
    const json& r = per_recording.at(train::recording_key(data.test.sources[k]));
    out.push_back({b.name, method, b.tests[k].session, r.at("CA").get<double>(), r.at("windows").get<std::size_t>()});
  }
}

// LDA and the other classifiers on every window of the training session
// (no tails are needed without model selection), scored on the tests.
void baselines(std::vector<BaselineResult>& out, const BaselineSubject& b, const train::TrainData& data,
               const train::TrainConfig& config, const TransferSetup& s, const std::string& suffix) {
  train::TrainConfig c = config;
  c.init.reset();
  c.validation_tail = 0;
  const train::Dataset d = train::build_training_dataset(data, c, false);
  train::BaselineOptions o;
  o.classifiers = s.classifiers;
  o.thresholds = s.thresholds;
  const json r = train::classical_baselines(d, d.test, o);
  for (const auto& name : s.classifiers) add_per_recording(out, b, name + suffix, data, r.at(name).at("per_recording"));
}

// The subject's windows as the parent cuts them, for rows 3 and 5.
train::Dataset parent_windows(const train::TrainData& data, const train::TrainConfig& c) {
  train::TrainConfig dc = c;
  dc.validation_tail = 0;
  return train::build_training_dataset(data, dc, false);
}

// Rows 3 and 5: a model's ADF-Net as it is (the parent's, or the parent's
// with the subject's statistics), on the subject's test windows `d`.
void as_it_is(std::vector<BaselineResult>& out, const BaselineSubject& b, const train::Dataset& d,
              const train::TrainConfig& c, const io::SafetensorsFile& file, const char* row) {
  const train::ParentModel& parent = c.init->parent;
  train::AdfNetTrain<float> net(models::AdfConfig::from_json(parent.metadata.networks.at("adf"), "adf"), 1);
  train::read_tensors(file, net.state_dict());
  const auto windows = train::all_windows(d.test);
  const auto predicted = train::predict_adf(net, windows, d.samples);
  for (std::size_t k = 0; k < d.test.size(); ++k) {
    long right = 0, n = 0;
    for (std::size_t i = 0; i < windows.size(); ++i) {
      if (windows[i].session != &d.test[k]) continue;
      right += predicted[i] == windows[i].session->windows[windows[i].window].gesture;
      ++n;
    }
    out.push_back({b.name, row, b.tests[k].session, n ? double(right) / double(n) : 0.0, std::size_t(n)});
  }
}

bool wants(const TransferSetup& s, int row) { return std::find(s.rows.begin(), s.rows.end(), row) != s.rows.end(); }

}  // namespace

io::Recording first_repetitions(const io::Recording& r, int n) {
  if (!r.labels || !r.emg || int(r.labels->size()) < n || n < 1)
    throw InputError(r.subject + "/" + r.session + ": fewer than " + std::to_string(n) + " labelled repetitions");
  io::Recording out = r;
  const double t_end = r.labels->t_end[std::size_t(n - 1)];
  io::LabelStream& l = *out.labels;
  l.t_start.resize(std::size_t(n));
  l.t_end.resize(std::size_t(n));
  l.gesture.resize(std::size_t(n));
  io::EmgStream& e = *out.emg;
  std::size_t keep = 0;
  while (keep < e.t.size() && e.t[keep] < t_end) ++keep;
  e.t.resize(keep);
  e.data.conservativeResize(Eigen::Index(keep), e.data.cols());
  return out;
}

std::vector<BaselineResult> run_transfer(const std::vector<BaselineSubject>& subjects, const TransferSetup& s,
                                         const std::function<void(const std::string&)>& progress) {
  if (!s.config.init) throw ConfigError("the transfer evaluation needs the pre-trained parent model");
  const train::TrainConfig arch = train::inherit_from_parent(s.config, s.config.init->parent);
  std::vector<BaselineResult> out;
  auto tell = [&](const std::string& line) {
    if (progress) progress(line);
  };
  for (const auto& b : subjects) {
    const train::TrainData full = data_of(b, b.train);
    baselines(out, b, full, arch, s, "");
    if (wants(s, 1)) {
      const auto t0 = std::chrono::steady_clock::now();
      train::TrainConfig c = arch;
      c.init.reset();
      c.baselines = false;
      c.adf.feature_lr_scale = c.mcf.feature_lr_scale = 1.0;
      if (s.scratch_epochs > 0) c.adf.optimiser.epochs = s.scratch_epochs;
      const auto m = train::train_model(full, c);
      add_per_recording(out, b, kScratch, full, m.metrics.at("gesture").at("per_recording"));
      tell(b.name + ": row 1 in " + std::to_string(int(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())) + " s");
    }
    train::TrainConfig adapt = arch;
    adapt.baselines = false;
    if (s.adapt_epochs > 0) adapt.adf.optimiser.epochs = s.adapt_epochs;
    if (wants(s, 2)) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto m = train::train_model(full, adapt);
      add_per_recording(out, b, kAdapted, full, m.metrics.at("gesture").at("per_recording"));
      tell(b.name + ": row 2 in " + std::to_string(int(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())) + " s");
    }
    const std::optional<train::Dataset> windows =
        wants(s, 3) || wants(s, 5) ? std::optional<train::Dataset>(parent_windows(full, arch)) : std::nullopt;
    if (wants(s, 3)) as_it_is(out, b, *windows, arch, arch.init->parent.file, kPretrainedOnly);
    if (wants(s, 5)) {
      train::StatisticsAdaptationOptions o;
      o.seed = arch.seed;
      o.threads = arch.threads;
      const auto adapted = io::SafetensorsFile::parse(train::adapt_statistics(arch.init->parent, full.train, o).file.bytes(),
                                                      b.name + " (statistics adapted)");
      as_it_is(out, b, *windows, arch, adapted, kStatistics);
    }
    if (wants(s, 4)) {
      const auto t0 = std::chrono::steady_clock::now();
      const train::TrainData cycle = data_of(b, first_repetitions(b.train, s.first_cycle));
      const auto m = train::train_model(cycle, adapt);
      add_per_recording(out, b, kFirstCycle, cycle, m.metrics.at("gesture").at("per_recording"));
      baselines(out, b, cycle, arch, s, " on the first cycle");
      tell(b.name + ": row 4 in " + std::to_string(int(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())) + " s");
    }
  }
  return out;
}

}  // namespace midhmi::eval
