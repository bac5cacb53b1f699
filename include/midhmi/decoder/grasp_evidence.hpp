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
// A gap in the windows (interrupt(): the Decoder calls it on a window it
// cannot trust, a stream that stopped or a recording's join) ends the
// evidence of the hold: the person may have changed their grasp while no
// window was seen, so the next window that leans to a grasp names it
// afresh. Whether the hand grasps at all is kept, and still needs `change`
// windows to change.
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

/// The evidence decision's counts and threshold.
struct EvidenceOptions {
  int change = 3;       ///< windows for a change to or from rest (the paper's 3)
  int restart = 80;     ///< windows leaning to another grasp after which a held grasp is decided anew; 0: never
  double margin = 4.0;  ///< nats by which another grasp's evidence must exceed the held one's to take its place; 0: none
};

/// The gesture decision by evidence over a grasp (see above).
class GraspEvidence {
 public:
  /// `classes` logits per window, rest first; counts below 1 count as 1
  /// (`restart` 0: never), a negative or NaN margin as 0.
  explicit GraspEvidence(int classes = 1, EvidenceOptions options = {})
      : change_(std::max(1, options.change)),
        restart_(std::max(0, options.restart)),
        margin_(options.margin > 0 ? options.margin : 0.0),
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
    const bool onset = grasping != (current_ != 0) && run_ >= change_;
    if (onset) current_ = grasping ? 1 : 0;  // the grasp is named below, from this window on
    if (current_ == 0) {
      interrupted_ = false;
      return current_;
    }
    // After a gap, the first window that leans to a grasp names it.
    const bool afresh = onset || (interrupted_ && grasping);
    if (grasping) interrupted_ = false;
    if (afresh) {
      held_.setZero();
      forget_leaning();
    }
    held_ += grasp;
    Eigen::Index best = 0, own = 0;
    const double best_sum = held_.maxCoeff(&best);
    // The first window of a hold (or after a gap) names the grasp; later
    // another must outweigh the held one by the margin.
    Eigen::Index held = afresh ? best : Eigen::Index(current_ - 1);
    if (best != held && best_sum - held_[held] > margin_) held = best;
    held_.array() -= best_sum;  // only differences count: keep the sums bounded
    grasp.maxCoeff(&own);
    if (grasping && own != held) {
      leaning_ += grasp;
      if (restart_ > 0 && ++leaning_run_ >= restart_) {
        held_ = leaning_;
        held_.array() -= held_.maxCoeff(&held);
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
  /// Windows are missing (a gap): the decision stays as it is, and the
  /// next window that leans to a grasp names the grasp afresh.
  void interrupt() noexcept { interrupted_ = true; }
  /// Back to rest, forgetting all evidence.
  void reset() noexcept {
    current_ = 0;
    run_ = 0;
    last_grasping_ = false;
    interrupted_ = false;
    held_.setZero();
    forget_leaning();
  }

 private:
  void forget_leaning() noexcept {
    leaning_.setZero();
    leaning_run_ = 0;
  }

  int change_, restart_;
  double margin_;
  Eigen::Index grasps_;
  Eigen::VectorXd held_;     ///< summed logits of the grasps since the grasp began (max 0)
  Eigen::VectorXd leaning_;  ///< summed logits of the current run of windows leaning to another grasp
  int current_ = 0, run_ = 0, leaning_run_ = 0;
  bool last_grasping_ = false, interrupted_ = false;
};

}  // namespace midhmi::decoder
