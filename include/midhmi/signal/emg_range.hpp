#pragma once
// The per-channel range of preprocessed sEMG over the training split, for
// the networks' min-max normalisation buffers (norm.emg_min, norm.emg_max):
// the minimum and maximum, or robust percentiles so that one artefact does
// not set a channel's range; the filters' settling at the start of each
// session is left out.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace midhmi::signal {

struct AlignedSession;

/// The per-channel range of preprocessed sEMG: the networks' normalisation buffers.
struct EmgRange {
  /// Per channel, in the sEMG's units.
  ///@{
  Eigen::VectorXd min, max;
  ///@}
};

/// How a channel's range is taken: the extremes, or percentiles so that one artefact does not set it.
struct EmgRangeOptions {
  double low_quantile = 0.0;   ///< 0: the minimum (0.001: the 0.1th percentile)
  double high_quantile = 1.0;  ///< 1: the maximum
  std::size_t skip_samples = 0;  ///< left out at each session's start (Preprocessing::settling_samples), at most half of it
};

/// Over the valid samples of the given (training) sessions. A channel that
/// never varies gets max = min + 1, so that normalisation stays finite.
/// ConfigError for quantiles outside 0 <= low < high <= 1.
EmgRange fit_emg_range(const std::vector<const AlignedSession*>& training, const EmgRangeOptions& options = {});

}  // namespace midhmi::signal
