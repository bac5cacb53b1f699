#pragma once
// Adapting a trained model to a new user without labels (`midhmi adapt`,
// docs/training.md): ADF-Net's BatchNorm statistics re-estimated on the
// user's own recordings (AdaBN: Li et al., "Revisiting Batch Normalization
// for Practical Domain Adaptation", 2016). A person's sEMG differs from the
// training people's mostly by how strong each electrode's signal is and how
// it mixes; the convolutions' responses shift and scale with it, and their
// BatchNorm statistics are what centres and scales them again. Nothing is
// learnt: every weight, the input normalisation, the MCF-Nets and the
// stationarity MLP keep their bytes, so the model stays the one its
// training validated, seen through the user's statistics.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"
#include "midhmi/io/safetensors.hpp"
#include "midhmi/train/train_model.hpp"

namespace midhmi::train {

struct StatisticsAdaptationOptions {
  std::uint64_t seed = 1;  ///< the shuffle of the windows into batches
  int threads = 1;
  int batch = AdfTrainOptions{}.optimiser.batch;  ///< windows per training-mode forward, as ADF-Net was trained
  /// At most this share of the windows the statistics see is rest (as the
  /// network adapted on every window reads them); more rest windows are left out.
  double max_rest_share = 0.3;
};

/// The adapted model file and what it was adapted on.
struct StatisticsAdaptation {
  io::SafetensorsWriter file;  ///< the parent's tensors and metadata, ADF-Net's BatchNorm statistics replaced
  long windows = 0;            ///< windows the statistics were estimated on
  double seconds = 0;          ///< of sEMG in those windows' recordings, after the filters' settling
  int batchnorms = 0;          ///< BatchNorm layers re-estimated
  double rest_share = 0;       ///< of the recordings' windows, read as rest by the network adapted on all of them
  long rest_left_out = 0;      ///< rest windows left out by max_rest_share
  double activity_ratio = 0;   ///< the 90th over the 10th percentile of the windows' sEMG RMS
};

/// Every window of every recording (labels are not read: unlabelled
/// recordings adapt as well as labelled ones), cut, filtered and aligned as
/// the parent's Decoder does, the filters' settling at each start left
/// out, windows touching a gap left out. The network adapted on all of
/// them reads which are rest; rest beyond options.max_rest_share of the
/// windows is left out and the statistics are estimated again. The
/// parent's metadata gains `statistics_adaptation` (the parent's file name
/// and SHA-256, the recordings' file names, windows, rest share, batch,
/// seed). InputError naming the recording when it has no sEMG, another
/// sEMG rate or channel count than the parent's, lacks the IMUs the
/// parent's fusion needs; naming the recordings when together they hold
/// fewer than two batches' windows (before or after the rest is left out)
/// or their sEMG barely varies (rest alone: nothing to adapt on); naming
/// the parent when it has no ADF-Net. ConfigError for a batch below 2 or
/// a max_rest_share outside (0, 1).
StatisticsAdaptation adapt_statistics(const ParentModel& parent, const RecordingSet& recordings,
                                      const StatisticsAdaptationOptions& options = {});

}  // namespace midhmi::train
