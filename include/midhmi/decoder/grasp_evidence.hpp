#pragma once
// The gesture decision by evidence over a grasp (GesturePolicy::evidence).
//
// Whether the hand grasps at all is decided window by window (the grasps'
// probabilities together above rest's, that is above 1/2) and debounced by
// `change` consecutive windows, as the paper debounces every change. Which
// grasp it holds is decided from every window since the grasp began: the
// grasp with the largest sum of log-probabilities, the most likely grasp
// of the whole hold if the windows were independent. A held grasp does not
// change as a person's sEMG wavers, the wrist turns or the force changes
// (a few windows leaning to a neighbouring grasp cannot outweigh the
// hold), while the first windows of a grasp, still rising, are corrected
// as the evidence grows.
//
// A change from a held grasp straight to another (no rest between) would
// need as many windows as the hold has lasted; after `restart` consecutive
// windows whose own most likely grasp is another, the evidence restarts
// from those windows alone. 0: never.
//
// Class 0 is rest, as in every model file (docs/models.md). The
// log-probabilities of one window differ from its logits by the same
// constant for every class, so the logits are summed. Memory is prepared
// in the constructor: update() allocates nothing.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace midhmi::decoder {

/// Windows the evidence decision counts.
struct EvidenceWindows {
  int change = 3;     ///< a change to or from rest (the paper's 3)
  int restart = 80;   ///< windows leaning to another grasp after which a held grasp is decided anew; 0: never
};

/// The gesture decision by evidence over a grasp (see above).
class GraspEvidence {
 public:
  /// `classes` logits per window, rest first; counts below 1 count as 1 (`restart` 0: never).
  explicit GraspEvidence(int classes = 1, EvidenceWindows windows = {})
      : change_(std::max(1, windows.change)),
        restart_(std::max(0, windows.restart)),
        grasps_(std::max(0, classes - 1)),
        held_(Eigen::VectorXd::Zero(grasps_)),
        leaning_(Eigen::VectorXd::Zero(grasps_)) {}

  /// Feeds one window's logits (all classes, rest first); returns the gesture.
  int update(const Eigen::Ref<const Eigen::VectorXf>& logits) noexcept {
    if (grasps_ == 0 || logits.size() != grasps_ + 1) return current_;
    const auto grasp = logits.tail(grasps_).cast<double>();
    const double top = grasp.maxCoeff();
    const double grasp_log_sum = top + std::log((grasp.array() - top).exp().sum());
    const bool grasping = grasp_log_sum > double(logits[0]);
    run_ = grasping == last_grasping_ ? run_ + 1 : 1;
    last_grasping_ = grasping;
    if (grasping != (current_ != 0) && run_ >= change_) {
      current_ = grasping ? 1 : 0;  // the grasp is named below, from this window on
      held_.setZero();
      forget_leaning();
    }
    if (current_ == 0) return current_;
    held_ += grasp;
    Eigen::Index held = 0, own = 0;
    held_.array() -= held_.maxCoeff(&held);  // only differences count: keep the sums bounded
    grasp.maxCoeff(&own);
    if (grasping && own != held) {
      leaning_ += grasp;
      if (restart_ > 0 && ++leaning_run_ >= restart_) {
        held_ = leaning_;
        held_.maxCoeff(&held);
        forget_leaning();
      }
    } else {
      forget_leaning();
    }
    current_ = int(held) + 1;
    return current_;
  }
  /// The decided gesture (0: rest).
  int current() const noexcept { return current_; }
  /// Back to rest, forgetting all evidence.
  void reset() noexcept {
    current_ = 0;
    run_ = 0;
    last_grasping_ = false;
    held_.setZero();
    forget_leaning();
  }

 private:
  void forget_leaning() noexcept {
    leaning_.setZero();
    leaning_run_ = 0;
  }

  int change_, restart_;
  Eigen::Index grasps_;
  Eigen::VectorXd held_;     ///< summed logits of the grasps since the grasp began (max 0)
  Eigen::VectorXd leaning_;  ///< summed logits of the current run of windows leaning to another grasp
  int current_ = 0, run_ = 0, leaning_run_ = 0;
  bool last_grasping_ = false;
};

}  // namespace midhmi::decoder
