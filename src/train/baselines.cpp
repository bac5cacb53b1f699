#include "midhmi/train/baselines.hpp"

#include <memory>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/classifiers/make_classifier.hpp"
#include "midhmi/signal/classifiers/standardised_classifier.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/train/per_recording.hpp"

namespace midhmi::train {

namespace {

// Test windows are featurised and scored this many at a time, so their
// feature rows never all wait in memory together.
constexpr std::size_t kScoreBlock = 4096;

FeatureRows feature_rows_of(const std::vector<WindowRef>& windows, std::size_t begin, std::size_t end,
                            const signal::WindowSamples& samples, const signal::FeatureExtractor& features) {
  FeatureRows f;
  if (end <= begin) return f;
  const int c = windows[begin].session->aligned->channels();
  f.x.resize(Eigen::Index(end - begin), features.size(c));
  io::Rows<float> rows;
  for (std::size_t i = begin; i < end; ++i) {
    const SessionData& s = *windows[i].session;
    const signal::Window& w = s.windows[windows[i].window];
    session_rows(s, w.first, std::size_t(samples.length), rows);
    const auto block = rows.leftCols(c).transpose();
    f.x.row(Eigen::Index(i - begin)) = features.extract(block.cast<double>()).transpose();
    f.y.push_back(w.gesture);
  }
  return f;
}

}  // namespace

std::vector<WindowRef> spread_windows(const std::vector<WindowRef>& windows, std::size_t max) {
  const std::size_t n = windows.size();
  if (max == 0 || n <= max) return windows;
  std::vector<WindowRef> out;
  out.reserve(max);
  // Window floor(i n / max): evenly over the split, so every recording and
  // class keeps its share; no random draw (i n stays far below 2^64 for
  // counts of windows that fit in memory).
  for (std::size_t i = 0; i < max; ++i) out.push_back(windows[i * n / max]);
  return out;
}

FeatureRows feature_rows(const std::vector<SessionData>& split, const signal::WindowSamples& samples,
                         const signal::FeatureExtractor& features) {
  const auto windows = all_windows(split);
  return feature_rows_of(windows, 0, windows.size(), samples, features);
}

nlohmann::json classical_baselines(const Dataset& d, const std::vector<SessionData>& scored, const BaselineOptions& o) {
  const signal::FeatureExtractor fx(o.features, o.thresholds);
  const auto fit_windows = spread_windows(all_windows(d.train), o.max_train_windows);
  FeatureRows train = feature_rows_of(fit_windows, 0, fit_windows.size(), d.samples, fx);
  if (train.y.empty()) throw InputError("baselines: no training window");
  const int classes = int(d.classes.size());
  // One z-scored copy of the training rows, made in place, for every classifier.
  signal::Standardiser z;
  z.fit(train.x);
  z.transform_rows_in_place(train.x);
  std::vector<std::unique_ptr<signal::StandardisedClassifier>> fitted;
  for (const auto& name : o.classifiers) {
    fitted.push_back(std::make_unique<signal::StandardisedClassifier>(signal::make_classifier(name)));
    fitted.back()->fit_standardised(z, train.x, train.y, classes);
  }
  train = {};

  const auto windows = all_windows(scored);
  std::vector<int> truth;
  std::vector<std::vector<int>> predicted(fitted.size());
  for (std::size_t b = 0; b < windows.size(); b += kScoreBlock) {
    const FeatureRows test = feature_rows_of(windows, b, std::min(windows.size(), b + kScoreBlock), d.samples, fx);
    truth.insert(truth.end(), test.y.begin(), test.y.end());
    for (std::size_t k = 0; k < fitted.size(); ++k)
      for (Eigen::Index i = 0; i < test.x.rows(); ++i) predicted[k].push_back(fitted[k]->predict(test.x.row(i).transpose()));
  }
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t k = 0; k < fitted.size(); ++k) {
    nlohmann::json r = {{"windows", truth.size()}, {"train_windows", fit_windows.size()}};
    if (!truth.empty()) {
      r["CA"] = signal::classification_accuracy(truth, predicted[k]);
      r["macro_F1"] = signal::macro_f1(signal::confusion_matrix(truth, predicted[k], classes));
      r["per_recording"] = per_recording_ca(windows, truth, predicted[k]);
    }
    out[o.classifiers[k]] = r;
  }
  return out;
}

}  // namespace midhmi::train
