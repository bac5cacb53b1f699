#include "midhmi/eval/emg_baselines.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "midhmi/core/error.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/io/myo_dataset.hpp"
#include "midhmi/train/baselines.hpp"
#include "midhmi/train/per_recording.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::eval {

train::TrainData baseline_train_data(const BaselineSubject& subject) {
  train::TrainData data;
  data.train.recordings = {subject.train};
  data.train.sources = {subject.name + "/" + subject.train.session};
  for (const auto& t : subject.tests) {
    data.test.recordings.push_back(t);
    data.test.sources.push_back(subject.name + "/" + t.session);
  }
  return data;
}

std::vector<BaselineResult> run_baselines(const std::vector<BaselineSubject>& subjects, const BaselineSetup& setup) {
  train::BaselineOptions o;
  o.classifiers = setup.classifiers;
  o.features = setup.features;
  o.thresholds = setup.thresholds;
  std::vector<BaselineResult> out;
  for (const auto& subject : subjects) {
    if (!subject.train.labels) throw InputError(subject.name + "/" + subject.train.session + ": no labels to train on");
    // The dataset midhmi train would build (its windows, filters and labels), on every window of the training session.
    const train::TrainData data = baseline_train_data(subject);
    train::TrainConfig c;
    c.fusion = models::AdfFusion::emg_only;
    c.timing = setup.timing;
    c.validation_tail = 0;
    const train::Dataset d = train::build_training_dataset(data, c, false);
    const nlohmann::json r = train::classical_baselines(d, d.test, o);
    for (const auto& name : setup.classifiers)
      for (std::size_t k = 0; k < subject.tests.size(); ++k) {
        const auto& per = r.at(name).at("per_recording").at(train::recording_key(data.test.sources[k]));
        out.push_back({subject.name, name, subject.tests[k].session, per.at("CA").get<double>(), per.at("windows").get<std::size_t>()});
      }
  }
  return out;
}

std::vector<BaselineSubject> myo_dataset_subjects(const std::string& root) {
  std::map<std::string, BaselineSubject> by_subject;
  for (const auto& s : io::find_myo_sessions(root)) {
    BaselineSubject& b = by_subject[s.subject];
    b.name = s.subject;
    io::Recording r = io::read_myo_session(s.dir, s.subject, s.session);
    if (s.session == "training0") b.train = std::move(r);
    else b.tests.push_back(std::move(r));
  }
  std::vector<BaselineSubject> out;
  for (auto& [name, b] : by_subject) {
    if (!b.train.emg) throw InputError(root + "/" + name + ": no training0 session");
    out.push_back(std::move(b));
  }
  return out;
}

std::string baseline_table(const std::vector<BaselineResult>& results, const std::string& title) {
  // classifier -> test session -> accuracies over subjects
  std::map<std::string, std::map<std::string, std::vector<double>>> acc;
  std::vector<std::string> order;
  for (const auto& r : results) {
    if (!acc.count(r.classifier)) order.push_back(r.classifier);
    acc[r.classifier][r.test_session].push_back(r.accuracy);
  }
  std::ostringstream os;
  os << "| " << title << " | ";
  std::vector<std::string> sessions;
  if (!order.empty())
    for (const auto& [session, v] : acc[order.front()]) sessions.push_back(session);
  for (const auto& s : sessions) os << s << " CA (mean ± sd) | ";
  os << "subjects |\n|---|";
  for (std::size_t i = 0; i <= sessions.size(); ++i) os << "---:|";
  os << "\n";
  for (const auto& clf : order) {
    os << "| " << clf << " | ";
    std::size_t n = 0;
    for (const auto& s : sessions) {
      const auto& v = acc[clf][s];
      os << mean_sd(v).text(1, 100) << " % | ";
      n = v.size();
    }
    os << n << " |\n";
  }
  return os.str();
}

}  // namespace midhmi::eval
