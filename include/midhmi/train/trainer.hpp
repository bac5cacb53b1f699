#pragma once
// Training the three networks of a model file on recordings
// (docs/training.md): ADF-Net with cross-entropy and model selection on
// validation accuracy; one MCF-Net per grasp gesture with the normalised
// force MSE over sequences of consecutive windows of that gesture; the
// stationarity MLP from motion-capture speed (or labels). Adam, a cosine
// or step schedule, gradient clipping; mini-batches split across threads
// with deterministic reductions, so that the same seed and thread count
// give the same model bit for bit.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <type_traits>
#include <string>
#include <vector>

#include "midhmi/io/imu_csv.hpp"
#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/augmentation.hpp"
#include "midhmi/train/mcfnet.hpp"
#include "midhmi/train/stationarity_mlp.hpp"
#include "midhmi/core/thread_pool.hpp"
#include "midhmi/train/dataset.hpp"
#include "midhmi/train/optimizer.hpp"
#include "midhmi/train/session_rows.hpp"

namespace midhmi::train {

struct OptimiserOptions {
  int epochs = 50;
  int batch = 32;                 ///< windows (ADF, MLP samples) or sequences (MCF) per step
  double lr = 1e-3;
  double min_lr = 1e-5;           ///< the cosine schedule's end
  Schedule::Kind schedule = Schedule::cosine;
  double weight_decay = 0.0;
  bool decoupled_weight_decay = true;
  double clip_norm = 1.0;         ///< 0: no clipping
  int patience = 0;               ///< early stopping after this many epochs without improvement; 0: off
};

struct AdfTrainOptions {
  OptimiserOptions optimiser;
  bool class_weights = true;      ///< inverse-frequency weights in the cross-entropy (rest dominates the data)
  double dropout = 0.0;           ///< before fc2
  /// The feature extraction's learning rate relative to the head's, for
  /// adapting a trained network: 1 adapts everything alike, 0 freezes the
  /// feature extractors and attention (they keep their bytes).
  double feature_lr_scale = 1.0;
  AugmentOptions augment;         ///< of the training windows (off by default)
};

struct McfTrainOptions {
  OptimiserOptions optimiser{30, 8};
  int sequence = 8;               ///< windows per training sequence: the truncated BPTT length
  double feature_lr_scale = 1.0;  ///< as AdfTrainOptions'
};

struct MlpTrainOptions {
  OptimiserOptions optimiser{20, 256};
  double stationary_speed_m_s = 0.02;  ///< from motion capture: stationary below this for all six samples
  double speed_span_s = 0.05;          ///< half-span of the central difference that estimates speed
};

/// One line of progress (a network, an epoch).
struct EpochReport {
  std::string network;
  int epoch = 0, epochs = 0;
  double loss = 0;
  double train_metric = 0, val_metric = 0;  ///< CA (classifiers) or R2 (force)
  std::string metric;                       ///< "CA" or "R2"
  double items_per_s = 0;                   ///< windows (or samples) per second
  double eta_s = 0;
  bool best = false;
};
using Progress = std::function<void(const EpochReport&)>;

struct NetworkReport {
  int best_epoch = -1;
  double best_val_metric = 0;
  long train_items = 0, val_items = 0;
  double seconds = 0;
};

/// Trains ADF-Net on the dataset's train split, selecting on validation CA
/// (the train split itself when there is no validation split).
NetworkReport train_adf(AdfNetTrain<float>& net, const Dataset& data, const AdfTrainOptions& o,
                        ThreadPool& pool, std::uint64_t seed, const Progress& progress = {});

/// Predictions of ADF-Net (eval mode) for every window of a split, in all_windows() order.
std::vector<int> predict_adf(AdfNetTrain<float>& net, const std::vector<WindowRef>& windows,
                             const signal::WindowSamples& samples);

/// ADF-Net's BatchNorm running statistics recomputed with its current
/// weights: every statistic reset, then the plain average over training-mode
/// forwards of the first `batches` batches of `batch` consecutive windows
/// (PyTorch's momentum=None); no weight changes, eval mode after. The
/// windows should be shuffled: each batch is normalised by its own
/// statistics on the way to the next BatchNorm, as in training.
void recompute_adf_statistics(AdfNetTrain<float>& net, const std::vector<WindowRef>& windows, std::size_t batches,
                              std::size_t batch, const signal::WindowSamples& samples);

/// Sequences of `length` consecutive windows of one gesture (consecutive
/// in time within one label interval), in time order.
std::vector<std::vector<WindowRef>> gesture_sequences(const std::vector<SessionData>& split, int gesture, int length);

/// Trains one MCF-Net on the sequences of its gesture; force_scale and
/// force_offset come from the training targets (std, at least 1 N; mean).
NetworkReport train_mcf(McfNetTrain<float>& net, const Dataset& data, int gesture, const McfTrainOptions& o,
                        ThreadPool& pool, std::uint64_t seed, const Progress& progress = {});

/// Force estimates (eval mode, zero state at each sequence start) and their targets.
void predict_mcf(McfNetTrain<float>& net, const std::vector<std::vector<WindowRef>>& sequences,
                 const signal::WindowSamples& samples, std::vector<double>& estimates, std::vector<double>& targets);

/// Samples for the stationarity MLP: the contract's 36 inputs and a label,
/// kept as the hand-IMU readings they are cut from (6 numbers a reading
/// instead of 36 a sample), in memory or in a scratch file (`midhmi train
/// --scratch`): sample i reads the readings newest[i], newest[i] - 1, ...,
/// newest[i] - 5. SampleInputs reads them.
struct StationaritySamples {
  Eigen::MatrixXd imu;                      ///< 6 x readings: acc (m/s^2), gyro (rad/s), parts one after another
  std::shared_ptr<const ScratchFile> file;  ///< or the readings there, 6 doubles each, from `offset`
  std::uint64_t offset = 0;                 ///< bytes
  Eigen::Index file_readings = 0;           ///< readings in the file
  std::vector<Eigen::Index> newest;         ///< per sample: the column of its newest reading
  std::vector<int> y;                       ///< 1 stationary, 0 moving
  std::string label_source;

  std::size_t size() const noexcept { return y.size(); }
  Eigen::Index readings() const noexcept { return file ? file_readings : imu.cols(); }
};

/// The inputs of StationaritySamples' samples, [a(k), w(k), a(k-1), w(k-1),
/// ..., a(k-5), w(k-5)] (k = newest[i]), from memory or from the scratch
/// file: `sequential` reads a block of readings at a time (samples asked in
/// order), otherwise the six readings each sample needs.
class SampleInputs {
 public:
  static constexpr Eigen::Index kBlock = 1 << 14;  ///< readings per read in sequential order

  SampleInputs(const StationaritySamples& s, bool sequential) : s_(s), sequential_(sequential) {}

  template <class Vector>
  void input(std::size_t i, Vector&& x) {
    using Scalar = typename std::decay_t<Vector>::Scalar;
    const double* r = readings(s_.newest[i] - 5);  // readings k-5 .. k, 6 doubles each
    for (Eigen::Index j = 0; j < 6; ++j)
      x.template segment<6>(6 * j) = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(r + 6 * (5 - j)).template cast<Scalar>();
  }

 private:
  const double* readings(Eigen::Index first) {
    if (!s_.file) return s_.imu.col(first).data();
    if (first < lo_ || first + 6 > lo_ + block_.cols()) {
      const Eigen::Index n = sequential_ ? std::min(kBlock, s_.readings() - first) : 6;
      block_.resize(6, n);
      s_.file->read(s_.offset + std::uint64_t(first) * 6 * sizeof(double), block_.data(), std::size_t(6 * n));
      lo_ = first;
    }
    return block_.col(first - lo_).data();
  }

  const StationaritySamples& s_;
  bool sequential_;
  Eigen::MatrixXd block_;
  Eigen::Index lo_ = 0;
};

/// From a recording's hand IMU, labelled by motion-capture speed, or by the
/// `hand_stationary` series of its ground truth when it has no motion
/// capture. nullopt when neither exists.
std::optional<StationaritySamples> stationarity_samples(const io::Recording& r, const MlpTrainOptions& o);
/// From an IMU CSV with a stationarity column (e.g. the PyShoe trials' zv_vicon).
StationaritySamples stationarity_samples(const io::ImuCsv& trial);

NetworkReport train_mlp(StationarityMlpTrain<float>& net, const StationaritySamples& train,
                        const StationaritySamples* validation, const MlpTrainOptions& o, ThreadPool& pool,
                        std::uint64_t seed, const Progress& progress = {});

/// Accuracy of the MLP's decisions on samples.
double mlp_accuracy(StationarityMlpTrain<float>& net, const StationaritySamples& s);

}  // namespace midhmi::train
