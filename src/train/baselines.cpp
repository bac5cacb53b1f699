#include "midhmi/train/baselines.hpp"

#include "midhmi/core/error.hpp"
#include "midhmi/signal/classifiers/make_classifier.hpp"
#include "midhmi/signal/classifiers/standardised_classifier.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/train/per_recording.hpp"

namespace midhmi::train {

FeatureRows feature_rows(const std::vector<SessionData>& split, const signal::WindowSamples& samples,
                         const signal::FeatureExtractor& features) {
  const auto windows = all_windows(split);
  FeatureRows f;
  if (windows.empty()) return f;
  const int c = windows.front().session->aligned->channels();
  f.x.resize(Eigen::Index(windows.size()), features.size(c));
  io::Rows<float> rows;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const SessionData& s = *windows[i].session;
    const signal::Window& w = s.windows[windows[i].window];
    session_rows(s, w.first, std::size_t(samples.length), rows);
    const auto block = rows.leftCols(c).transpose();
    f.x.row(Eigen::Index(i)) = features.extract(block.cast<double>()).transpose();
    f.y.push_back(w.gesture);
  }
  return f;
}

nlohmann::json classical_baselines(const Dataset& d, const std::vector<SessionData>& scored, const BaselineOptions& o) {
  const signal::FeatureExtractor fx(o.features, o.thresholds);
  const FeatureRows train = feature_rows(d.train, d.samples, fx);
  if (train.y.empty()) throw InputError("baselines: no training window");
  const FeatureRows test = feature_rows(scored, d.samples, fx);
  const auto windows = all_windows(scored);
  const int classes = int(d.classes.size());
  nlohmann::json out = nlohmann::json::object();
  for (const auto& name : o.classifiers) {
    signal::StandardisedClassifier clf(signal::make_classifier(name));
    clf.fit(train.x, train.y, classes);
    std::vector<int> predicted(test.y.size());
    for (Eigen::Index i = 0; i < test.x.rows(); ++i) predicted[std::size_t(i)] = clf.predict(test.x.row(i).transpose());
    nlohmann::json r = {{"windows", test.y.size()}};
    if (!test.y.empty()) {
      r["CA"] = signal::classification_accuracy(test.y, predicted);
      r["macro_F1"] = signal::macro_f1(signal::confusion_matrix(test.y, predicted, classes));
      r["per_recording"] = per_recording_ca(windows, test.y, predicted);
    }
    out[name] = r;
  }
  return out;
}

}  // namespace midhmi::train
