#pragma once
// Grasp force on real recordings (docs/evaluation.md): MYO sEMG with a grip
// force sensor, squeezes of a ball at three levels
// (../shared/data/myo-grip-force). Three protocols, each fold MCF-Net
// emg_only trained on some windows and run over the tested stretch as one
// sequence (as the Decoder runs it), beside ridge regression on per-channel
// features of the same windows; R2 and RMSE of the window-mean force:
//   squeeze      within a recording, one squeeze left out, tested on its own
//                windows, trained on the other squeezes' windows;
//   with-rest    within a recording, one squeeze left out with the rest
//                around it (from the midpoint after the previous squeeze to
//                the midpoint before the next; the first and the last reach
//                the recording's ends), trained on everything else, rest
//                included: what a robot hand receives;
//   across       one recording of a person (the files `v11` and `v11_2`) left
//                out whole, trained on the person's others whole.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "midhmi/io/recording.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::eval {

/// One recording of the data set: sEMG, the force (newtons where the file
/// has `force_n`, the sensor's ADC counts otherwise) and its squeezes.
struct GripRecording {
  std::string name;
  io::Recording recording;  ///< emg and force; labels set per fold
  std::string unit;         ///< "N" or "ADC"
  std::vector<std::pair<double, double>> squeezes;  ///< [start, end) in seconds
};

struct SqueezeOptions {
  double on_fraction = 0.1;  ///< force above this fraction of the recording's maximum is a squeeze
  double merge_s = 1.0;      ///< squeezes closer than this are one
  double min_s = 1.0;        ///< shorter ones are dropped
};

/// The intervals where the force is on.
std::vector<std::pair<double, double>> squeezes_of(const io::ForceStream& force, const SqueezeOptions& options);

/// Every recording_*.csv of the folder, in natural name order (the CSV
/// importer: t, emg0..emg7 at 200 Hz, force_n or force_adc).
std::vector<GripRecording> read_grip_force(const std::filesystem::path& folder, const SqueezeOptions& options = {});

/// How a fold is cut (the top of this file).
enum class ForceProtocol { squeeze, with_rest, across };
/// "squeeze", "with-rest", "across".
std::string_view protocol_name(ForceProtocol p) noexcept;
/// The inverse of protocol_name; ConfigError naming the known ones.
ForceProtocol protocol_from_name(std::string_view name);

struct ForceSetup {
  train::TrainConfig config;        ///< the window, the MCF-Net's sizes and training (emg_only)
  ForceProtocol protocol = ForceProtocol::with_rest;
  /// Ridge's per-channel features: feature groups of signal/features.hpp, comma-separated.
  std::string features = "RMS,WL";
  bool log_features = true;         ///< ridge on log(1 + feature): amplitude grows about exponentially with force
  double ridge_alpha = 1.0;
};

struct ForceFold {
  std::string recording, unit;      ///< the tested recording
  int squeeze = 0;                  ///< 1-based, in time order; 0 for a whole recording (across)
  std::size_t windows = 0;
  double r2_net = 0, rmse_net = 0, r2_ridge = 0, rmse_ridge = 0;
};

/// What one fold trains on (recordings and their "grasp" intervals, s) and tests.
struct ForceFoldPlan {
  std::vector<std::pair<const GripRecording*, std::vector<std::pair<double, double>>>> train;
  const GripRecording* test = nullptr;
  std::pair<double, double> tested;  ///< the tested stretch of `test`, [start, end) s
  int squeeze = 0;                   ///< 1-based; 0: the whole recording
  std::uint64_t seed = 0;            ///< the fold's index among its recording's (or person's) folds
};

/// The folds of a protocol. The training intervals keep `guard_s` (half a
/// window) away from the tested stretch, so that no training window, labelled
/// at its centre, reads a tested sample.
std::vector<ForceFoldPlan> plan_force_folds(const std::vector<GripRecording>& recordings, ForceProtocol protocol, double guard_s);

/// The person a recording of the data set is from, as its name says:
/// "recording_v11_2.csv" and "recording_v11.csv" are "v11".
std::string person_of(const std::string& recording_name);

/// The folds summarised: per recording (in fold order) and over all.
struct ForceSummary {
  struct Row {
    std::string recording, unit;
    std::size_t folds = 0;
    double r2_net = 0, r2_ridge = 0, rmse_net = 0, rmse_ridge = 0;  ///< medians over the folds
  };
  ForceProtocol protocol = ForceProtocol::with_rest;
  std::vector<Row> recordings;
  std::size_t folds = 0;
  double r2_net = 0, r2_ridge = 0;  ///< medians over every fold
  std::size_t net_above_ridge = 0;  ///< folds where MCF-Net's R2 is the higher
  std::vector<ForceFold> per_fold;

  /// The table `midhmi eval-force` prints (Markdown).
  std::string markdown() const;
  /// {"protocol", "folds", "median_r2": {"mcf", "ridge"}, "mcf_above_ridge", "per_fold": [...]}.
  nlohmann::json to_json() const;
};

/// InputError naming the protocol for no fold.
ForceSummary summarise_force(ForceProtocol protocol, std::vector<ForceFold> folds);

std::vector<ForceFold> run_force_evaluation(const std::vector<GripRecording>& recordings, const ForceSetup& setup,
                                            const std::function<void(const ForceFold&)>& progress = {});

}  // namespace midhmi::eval
