#pragma once
// The classical baselines beside every trained network (docs/baselines.md):
// Hudgins' time-domain features of the same windows the network sees
// (the dataset's filters, windows and labels), z-scored on the training
// windows, then LDA, the random forest or any classifier of
// signal::make_classifier, scored on the same test windows as the network.
#include <cstddef>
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
  /// At most this many training windows, spread evenly over the split
  /// (spread_windows); 0: all.
  std::size_t max_train_windows = 0;
};

/// The baselines beside a trained model (`midhmi train`): at most this
/// many training windows, so that they cost the same whatever the number
/// of people: at 64 channels 100 MB of feature rows and two minutes of a
/// forest (on the 297 600 windows of sixty people a forest took 16 minutes
/// and its rows 600 MB), about ten people's worth, a reference that tells
/// the classical methods' accuracy as well as all of them would.
inline constexpr std::size_t kBaselineWindowsBesideTraining = 50000;

/// At most `max` of `windows` (all of them for max 0 or fewer windows):
/// window floor(i n / max) for i < max, so each recording and class keeps its share.
std::vector<WindowRef> spread_windows(const std::vector<WindowRef>& windows, std::size_t max);

/// The feature rows of every window of a split (all_windows() order) and their labels.
struct FeatureRows {
  Eigen::MatrixXd x;
  std::vector<int> y;
};
FeatureRows feature_rows(const std::vector<SessionData>& split, const signal::WindowSamples& samples,
                         const signal::FeatureExtractor& features);

/// Per classifier: {"CA", "macro_F1", "windows", "train_windows", "per_recording": {recording_key(source): {"CA", "windows"}}},
/// trained on the dataset's training windows (at most options.max_train_windows) and scored on `scored`.
/// InputError when the training split has no window.
nlohmann::json classical_baselines(const Dataset& d, const std::vector<SessionData>& scored, const BaselineOptions& options);

}  // namespace midhmi::train
