#pragma once
// What `midhmi train` and the evaluations that train or must see its very
// windows (eval-baselines --train, eval-transfer) share: the recordings of
// an option, read from files and folders; the options of the networks and
// their training; those that decide the windows (--window, --step,
// --preprocessing, --mains, --validation-tail); a parent model to adapt.
#include <string>
#include <vector>

#include "args.hpp"
#include "midhmi/signal/features.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::cli {

/// The .h5 recordings of an option's items (folders in natural order).
/// The recordings the items name (files, folders). With `leave_emg_on_disk`
/// their sEMG samples are read again when the dataset is built (--scratch).
train::RecordingSet read_recordings(const std::vector<std::string>& items, const std::string& option, bool leave_emg_on_disk = false);

/// The options that decide the networks and their training: sizes,
/// fusion, epochs, rates, normalisation, augmentation, seed and threads
/// (add_window_options included).
void add_training_options(Args& args);
train::TrainConfig training_config(const Args& args);

/// --keep-normalisation, --adapt, --feature-lr-scale: how a parent model is adapted.
void add_adaptation_options(Args& args);
/// `config` starting from `parent`: options that ask for another
/// architecture, preprocessing or window than the parent's are refused by
/// name (`what` names the parent's option and file in the message).
void apply_parent(const Args& args, train::TrainConfig& config, train::ParentModel parent, const std::string& what);

/// --zc-threshold and --ssc-threshold: the thresholds of the classical
/// baselines' ZC and SSC features (eval-baselines, eval-transfer).
void add_feature_threshold_options(Args& args);
signal::FeatureThresholds feature_thresholds(const Args& args);

void add_window_options(Args& args);
/// UsageError naming the option out of range; InputError for an unreadable --preprocessing file.
void apply_window_options(const Args& args, train::TrainConfig& config);

}  // namespace midhmi::cli
