#pragma once
// Grasp force on real recordings (docs/evaluation.md): MYO sEMG with a grip
// force sensor, squeezes of a ball at three levels
// (../shared/data/myo-grip-force). Within each recording, leave one squeeze
// out: MCF-Net emg_only trained on the other squeezes' windows and tested
// on the whole left-out squeeze as one sequence (as the Decoder runs it),
// beside ridge regression on per-channel amplitude features of the same
// windows. R2 and RMSE of the window-mean force.
#include <filesystem>
#include <functional>
#include <string>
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

struct ForceSetup {
  train::TrainConfig config;        ///< the window, the MCF-Net's sizes and training (emg_only)
  std::string features = "RMS";     ///< ridge's per-channel features (a feature group of signal/features.hpp)
  double ridge_alpha = 1.0;
};

struct ForceFold {
  std::string recording, unit;
  int squeeze = 0;                  ///< 1-based, in time order
  std::size_t windows = 0;
  double r2_net = 0, rmse_net = 0, r2_ridge = 0, rmse_ridge = 0;
};

std::vector<ForceFold> run_force_evaluation(const std::vector<GripRecording>& recordings, const ForceSetup& setup,
                                            const std::function<void(const ForceFold&)>& progress = {});

}  // namespace midhmi::eval
