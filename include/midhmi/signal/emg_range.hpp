#pragma once
// The per-channel range of preprocessed sEMG over the training split, for
// the networks' min-max normalisation buffers (norm.emg_min, norm.emg_max).
#include <Eigen/Core>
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

/// Over the valid samples of the given (training) sessions. A channel that
/// never varies gets max = min + 1, so that normalisation stays finite.
EmgRange fit_emg_range(const std::vector<const AlignedSession*>& training);

}  // namespace midhmi::signal
