#pragma once
// The classical baselines beside every trained network (docs/baselines.md):
// Hudgins' time-domain features of the same windows the network sees
// (the dataset's filters, windows and labels), z-scored on the training
// windows, then LDA, the random forest or any classifier of
// signal::make_classifier, scored on the same test windows as the network.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "midhmi/signal/features.hpp"
#include "midhmi/train/dataset.hpp"

namespace midhmi::train {

struct BaselineOptions {
  std::vector<std::string> classifiers = {"LDA", "RF"};
  std::string features = "HTD";
  /// ZC and SSC thresholds in the recordings' units (uV, or the MYO's raw
  /// units) and their square: about the quantisation step or the noise.
  signal::FeatureThresholds thresholds{1.0, 1.0};
};

/// The feature rows of every window of a split (all_windows() order) and their labels.
struct FeatureRows {
  Eigen::MatrixXd x;
  std::vector<int> y;
};
FeatureRows feature_rows(const std::vector<SessionData>& split, const signal::WindowSamples& samples,
                         const signal::FeatureExtractor& features);

/// Per classifier: {"CA", "macro_F1", "windows", "per_recording": {recording_key(source): {"CA", "windows"}}},
/// trained on the dataset's training windows and scored on `scored`.
/// InputError when the training split has no window.
nlohmann::json classical_baselines(const Dataset& d, const std::vector<SessionData>& scored, const BaselineOptions& options);

}  // namespace midhmi::train
