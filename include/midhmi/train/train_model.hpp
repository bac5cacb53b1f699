#pragma once
// A whole model file from recordings (docs/training.md): ADF-Net, one
// MCF-Net per grasp gesture, and the stationarity MLP, with the
// preprocessing, window, normalisation and class names the Decoder needs,
// and test metrics. `midhmi train` is this function and a command line.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/io/imu_csv.hpp"
#include "midhmi/io/recording.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/models/network_config.hpp"
#include "midhmi/train/baselines.hpp"
#include "midhmi/train/trainer.hpp"

namespace midhmi::train {

/// A trained model file to start from (`midhmi train --init`).
struct ParentModel {
  std::string name;    ///< its file name, for provenance
  std::string sha256;  ///< of its bytes
  io::SafetensorsFile file;
  models::ModelMetadata metadata;
  /// InputError naming the file when it cannot be read or is not a model file.
  static ParentModel read(const std::filesystem::path& path);
};

struct InitOptions {
  ParentModel parent;
  /// false (default): the normalisation is fitted on the new training
  /// recordings; true: the parent's norm.emg_min / emg_max are kept.
  bool keep_normalisation = false;
  /// For ring layouts ("1x8", "4x16"): the parent's sEMG channels turned
  /// first by the rotation under which it recognises the new training
  /// windows best (an armband worn turned against the parent's people);
  /// the turned parent is adapted beside the unturned one and kept when it
  /// validates better. Not with keep_normalisation (the parent's range
  /// belongs to its own channel order).
  bool align_electrodes = true;
};

struct TrainConfig {
  // The networks (the contract's config keys; defaults are the paper's).
  models::AdfFusion fusion = models::AdfFusion::dual;
  bool attention = true;
  std::optional<models::McfFusion> force_fusion;  ///< default: dual, or emg_only with fusion emg_only
  int kernel = 5, fe_blocks = 2, reduction = 4, hidden = 128, temporal_kernel = 7, lstm_hidden = 64;

  // The data.
  signal::WindowTiming timing;                         ///< 75 ms windows every 37.5 ms
  std::optional<nlohmann::json> preprocessing;         ///< nullopt: the paper's band-pass + notch at >= 1 kHz, none below
  double mains_hz = 50.0;                              ///< the notch of the default preprocessing (0: none)
  WristForm wrist = WristForm::relative;
  Quatd q_offset;                                      ///< calibration written to the file (midhmi calibrate)
  double validation_tail = 0.2;                        ///< without validation recordings: this tail of every labelled segment
  /// norm.emg_min / emg_max: these quantiles of the training sEMG per
  /// channel (0, 1: the minimum and maximum), recorded in the metadata.
  double norm_low_quantile = 0.0, norm_high_quantile = 1.0;
  bool per_recording_range = false;                    ///< DatasetOptions::per_recording_range (training on many people)
  /// Empty: the sessions' rows stay in memory. A directory: once a
  /// recording is aligned and cut into windows, its rows go to an unlinked
  /// scratch file there and are read back a window at a time (the same
  /// values: the same model, byte for byte; docs/training.md, "Memory").
  std::filesystem::path scratch_dir;

  // What to train, and how.
  bool train_force = true;                             ///< MCF-Nets, when the recordings have force
  bool train_stationarity = true;                      ///< the MLP, when they have motion capture or hand_stationary truth
  AdfTrainOptions adf;
  McfTrainOptions mcf;
  MlpTrainOptions mlp;
  std::uint64_t seed = 1;
  int threads = 1;
  std::optional<InitOptions> init;                     ///< start from a parent model (its architecture, its weights)
  /// Training on many people: each training recording's electrodes turned
  /// first to the ring rotation under which this model's ADF-Net
  /// recognises it best (the recordings' layout), recorded in the provenance.
  std::optional<ParentModel> align_to;
  bool baselines = true;                               ///< LDA and the random forest on the same windows, in the metrics
  BaselineOptions baseline{.max_train_windows = kBaselineWindowsBesideTraining};

  models::McfFusion mcf_fusion() const {
    return force_fusion ? *force_fusion : fusion == models::AdfFusion::emg_only ? models::McfFusion::emg_only : models::McfFusion::dual;
  }
};

/// The sEMG filters of a model trained with `config` on sEMG at `rate_hz`:
/// config.preprocessing, or else the paper's band-pass and mains notch at
/// rates of 1 kHz and above, none below.
signal::Preprocessing resolve_preprocessing(const TrainConfig& config, double rate_hz);
/// TrainConfig::preprocessing as a word or a file names it: "auto" (nullopt),
/// "none" (no filters) or the path of a JSON file. InputError naming `what`
/// (the option) and the file when it cannot be opened or is not JSON.
std::optional<nlohmann::json> preprocessing_setting(const std::string& value, const std::string& what);

/// Recordings with the names they are reported under (their files).
struct RecordingSet {
  std::vector<io::Recording> recordings;
  std::vector<std::string> sources;
  /// Empty, or one file per recording whose samples were left there
  /// (drop_samples; an empty path: that recording is whole in memory):
  /// the dataset and the stationarity MLP read each file
  /// again when its turn comes, so that one recording's samples are in
  /// memory at a time.
  std::vector<std::filesystem::path> sample_files;
  /// What messages call recording i: its source, or else its subject/session.
  std::string name_of(std::size_t i) const {
    return i < sources.size() ? sources[i] : recordings[i].subject + "/" + recordings[i].session;
  }
};

struct TrainData {
  RecordingSet train, validation, test;
};

/// Frees a recording's samples of sEMG, IMUs, motion capture and ground
/// truth, keeping which streams it has, the sEMG's rate, layout and channel
/// count, the IMUs' rates, and its labels and force (small, and read before
/// the files are): RecordingSet::sample_files says where the samples are.
void drop_samples(io::Recording& recording);

/// What training made: the networks in training form, the file's metadata
/// and the metrics of the test split (the validation split without one).
struct TrainedModel {
  std::unique_ptr<AdfNetTrain<float>> adf;
  std::map<std::string, std::unique_ptr<McfNetTrain<float>>> mcf;  ///< by gesture name
  std::unique_ptr<StationarityMlpTrain<float>> zupt;
  models::ModelMetadata metadata;
  nlohmann::json metrics;
  std::vector<std::string> notices;  ///< what was skipped and why

  /// The model file's bytes (safetensors, the contract's names).
  std::vector<std::uint8_t> bytes();
  void write(const std::filesystem::path& path);
};

/// Notices (a network skipped, the split used) as they happen.
using Notice = std::function<void(const std::string&)>;

/// Trains every network the data allows. InputError for data that cannot
/// train (a stream missing, no windows of a gesture, channel counts that
/// differ), naming the recording.
TrainedModel train_model(const TrainData& data, const TrainConfig& config, const Progress& progress = {},
                         const Notice& notice = {});

/// The stationarity MLP alone, from IMU CSV trials with a stationarity
/// column (the PyShoe VICON trials' zv_vicon): a model file with only the
/// `zupt` network, for `midhmi pose --detector mlp`.
TrainedModel train_stationarity_model(const std::vector<io::ImuCsv>& train, const std::vector<io::ImuCsv>& validation,
                                      const TrainConfig& config, const Progress& progress = {});

/// `config` with what a parent model fixes: the networks' architecture
/// (ADF-Net's fusion, attention, kernel, blocks, reduction and hidden
/// width; the MCF-Nets' fusion, temporal kernel and LSTM width when it has
/// them), the preprocessing, the window, the wrist form, and its recorded
/// normalisation quantiles. InputError naming the file when it has no
/// ADF-Net.
TrainConfig inherit_from_parent(TrainConfig config, const ParentModel& parent);

/// The dataset train_model() trains on: the recordings aligned, filtered
/// and cut into windows with `config`'s settings (the sEMG rate of the
/// first training recording picks the automatic preprocessing), the
/// normalisation fitted on the training split.
Dataset build_training_dataset(const TrainData& data, const TrainConfig& config, bool with_force);

/// Recordings split 3:1:1 by session within each subject, as the paper
/// (sessions in natural order: "session2" before "session10"): indices
/// into the lists. InputError naming the
/// subject when it has fewer than three sessions.
struct SplitIndices {
  std::vector<std::size_t> train, validation, test;
};
SplitIndices split_by_subject(const std::vector<std::string>& subjects, const std::vector<std::string>& sessions);
/// The recordings themselves split so (`midhmi train --data`, the Python
/// train(data=)); a recording without a session name is ordered by its source.
TrainData split_by_subject(const RecordingSet& all);

}  // namespace midhmi::train
