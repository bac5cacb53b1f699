#pragma once
// The mean of the class probabilities of the last `windows` windows, for
// the gesture decision: a person's sEMG wavers inside a held grasp, and a
// few windows that lean to a neighbouring grasp (CG and HG share their
// finger flexors) are enough to break a debounced hold. Averaging the
// softmax over overlapping windows is the test-time averaging of EMG
// decoders; it delays a transition by about (windows - 1) / 2 steps.
// `windows` = 1 is the window's own probabilities. Memory is prepared up
// front: update() allocates nothing.
#include <Eigen/Core>
#include <algorithm>

namespace midhmi::decoder {

/// The mean class probabilities of the last windows (see above).
class ProbabilityAverage {
 public:
  /// `classes` probabilities per window, `windows` windows averaged (at least 1 each).
  ProbabilityAverage(int classes = 1, int windows = 1)
      : history_(Eigen::MatrixXf::Zero(std::max(1, classes), std::max(1, windows))),
        mean_(Eigen::VectorXf::Zero(std::max(1, classes))) {}

  /// This window's probabilities in; the mean over the last `windows`
  /// windows (fewer at the start, after reset()) out.
  const Eigen::VectorXf& update(const Eigen::VectorXf& p) noexcept {
    history_.col(next_) = p;
    next_ = (next_ + 1) % history_.cols();
    filled_ = std::min<Eigen::Index>(filled_ + 1, history_.cols());
    mean_.setZero();
    for (Eigen::Index k = 0; k < filled_; ++k) mean_ += history_.col(k);
    mean_ /= float(filled_);
    return mean_;
  }
  /// Forgets the windows seen (a new session).
  void reset() noexcept {
    next_ = 0;
    filled_ = 0;
  }
  /// The windows averaged.
  int windows() const noexcept { return int(history_.cols()); }

 private:
  Eigen::MatrixXf history_;  // classes x windows, a ring over the columns
  Eigen::VectorXf mean_;
  Eigen::Index next_ = 0, filled_ = 0;
};

}  // namespace midhmi::decoder
