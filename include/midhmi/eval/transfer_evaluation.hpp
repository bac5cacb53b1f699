#pragma once
// Learning from other people, adapting to a new one (docs/evaluation.md):
// on the Myo Armband Dataset's evaluation group, per subject, ADF-Net
//   1. trained from scratch on training0;
//   2. pre-trained on the pre-training group (the parent), adapted on training0;
//   3. pre-trained only: a new user with no calibration at all;
//   4. adapted on the first cycle of training0 only (its first repetitions),
//   5. the parent's BatchNorm statistics re-estimated on training0, its
//      labels unread (train::adapt_statistics: a new user without labels),
// beside the classical baselines on the same windows (on all of training0,
// and on the same first cycle), each tested on Test0 and Test1.
#include <functional>
#include <string>
#include <vector>

#include "midhmi/eval/emg_baselines.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::eval {

struct TransferSetup {
  /// The training options of rows 1, 2 and 4; the architecture, the window
  /// and the preprocessing are the parent's (init set: rows 2 and 4 start
  /// from it with its adaptation options; row 1 ignores it).
  train::TrainConfig config;
  int scratch_epochs = 0;                      ///< row 1 (0: config's)
  int adapt_epochs = 0;                        ///< rows 2 and 4 (0: config's)
  int first_cycle = 7;                         ///< row 4: the repetitions of training0 it sees
  std::vector<int> rows = {1, 2, 3, 4, 5};
  std::vector<std::string> classifiers = {"LDA", "RF"};
  signal::FeatureThresholds thresholds{1.0, 1.0};
};

/// The names of the rows and baselines in the results, as in the tables.
inline const char* kScratch = "1. ADF-Net from scratch";
inline const char* kAdapted = "2. pre-trained + adapted on training0";
inline const char* kPretrainedOnly = "3. pre-trained only";
inline const char* kFirstCycle = "4. adapted on the first cycle";
inline const char* kStatistics = "5. pre-trained, statistics of training0 (no labels)";

/// The first `repetitions` labelled intervals of a recording and its samples
/// up to the end of the last of them. InputError when it has fewer.
io::Recording first_repetitions(const io::Recording& r, int repetitions);

/// Every row asked for, per subject and test session; `progress` hears one
/// line per subject and row.
std::vector<BaselineResult> run_transfer(const std::vector<BaselineSubject>& subjects, const TransferSetup& setup,
                                         const std::function<void(const std::string&)>& progress = {});

}  // namespace midhmi::eval
