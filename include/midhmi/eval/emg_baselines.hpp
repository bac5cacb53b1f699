#pragma once
// Classical sEMG baselines on recorded sessions, as the literature reports
// them (docs/evaluation.md): per subject, a classifier on Hudgins' time
// domain features (HTD) trained on one session and tested on others.
#include <map>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"
#include "midhmi/signal/features.hpp"
#include "midhmi/signal/windows.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::eval {

struct BaselineSetup {
  std::string label;                       ///< e.g. "75 ms / 37.5 ms"
  signal::WindowTiming timing;
  std::vector<std::string> classifiers = {"LDA", "KNN", "RF"};
  signal::FeatureThresholds thresholds{1.0, 1.0};  ///< in the recording's units (ZC) and their square (SSC)
  std::string features = "HTD";
};

/// One subject: the training session and the sessions it is tested on.
struct BaselineSubject {
  std::string name;
  io::Recording train;
  std::vector<io::Recording> tests;
};

struct BaselineResult {
  std::string subject, classifier, test_session;
  double accuracy = 0;  ///< CA over the test session's windows
  std::size_t windows = 0;
};

/// Windows that straddle a label change are left out of training and test.
/// The subject's sessions as training takes them: its training session, and
/// its test sessions, each named "subject/session" (the per_recording keys
/// of the metrics).
train::TrainData baseline_train_data(const BaselineSubject& subject);

std::vector<BaselineResult> run_baselines(const std::vector<BaselineSubject>& subjects, const BaselineSetup& setup);

/// The Myo Armband Dataset's protocol: train on training0, test on Test0 and Test1.
std::vector<BaselineSubject> myo_dataset_subjects(const std::string& root);

/// Mean and sample standard deviation over subjects, per classifier and test session, as a table.
std::string baseline_table(const std::vector<BaselineResult>& results, const std::string& title);

}  // namespace midhmi::eval
