#pragma once
// The gesture debounce: a transition to a new gesture only after the
// classifier has predicted it in enough consecutive windows. The paper's
// debounce asks the same number for every change. A hand lets go of one
// grasp before it takes another, so once a grasp is held, a change straight
// to another grasp is more often the classifier confusing two grasps that
// share muscles (or the same grasp with the wrist turned) than an intention:
// such a change may ask for more windows. The first windows of a grasp,
// while its force rises, are the ones most often decoded as a neighbouring
// grasp, so for `onset` windows after a change from rest a correction to
// another grasp takes only the `change` count. Changes to and from rest keep
// the paper's delays. Until the first decision the output is `rest`. After a
// gap in the windows (interrupt()) the person may hold another grasp than
// before it: the windows after a gap are onset windows too.
namespace midhmi::decoder {

/// Windows of the same prediction a gesture change needs.
struct DebounceWindows {
  int change = 3;   ///< a change to or from rest (the paper's 3)
  int regrasp = 0;  ///< a change from a held grasp straight to another; below `change`: `change` (the paper's)
  int onset = 0;    ///< windows after a change from rest during which a grasp-to-grasp change needs only `change`
};

/// The gesture debounce: a new gesture only after enough consecutive windows predict it.
class Debouncer {
 public:
  /// Counts below 1 count as 1; `rest` is the gesture before any transition (0, rest).
  explicit Debouncer(DebounceWindows windows = {}, int rest = 0) noexcept
      : change_(windows.change < 1 ? 1 : windows.change),
        regrasp_(windows.regrasp < change_ ? change_ : windows.regrasp),
        onset_(windows.onset < 0 ? 0 : windows.onset),
        current_(rest),
        rest_(rest) {}

  /// Feeds one window's prediction; returns the debounced gesture.
  int update(int predicted) noexcept {
    if (predicted != current_) consider(predicted);
    else run_ = 0;
    if (held_ < onset_) ++held_;
    return current_;
  }
  /// The debounced gesture.
  int current() const noexcept { return current_; }
  /// Windows are missing (a gap): the gesture stays, and for the next
  /// `onset` windows a change to another grasp needs only `change`.
  void interrupt() noexcept { held_ = 0; }
  /// Back to rest, forgetting any candidate run.
  void reset() noexcept {
    current_ = rest_;
    candidate_ = -1;
    run_ = 0;
    held_ = onset_;
  }

 private:
  void consider(int predicted) noexcept {
    if (predicted == candidate_) ++run_;
    else {
      candidate_ = predicted;
      run_ = 1;
    }
    const bool plain = candidate_ == rest_ || current_ == rest_ || held_ < onset_;
    if (run_ < (plain ? change_ : regrasp_)) return;
    if (current_ == rest_) held_ = 0;  // a grasp begins: its onset windows start now
    current_ = candidate_;
    run_ = 0;
  }

  int change_, regrasp_, onset_, current_, rest_;
  int candidate_ = -1, run_ = 0;
  int held_ = onset_;  ///< windows since the last change from rest, up to `onset_`
};

}  // namespace midhmi::decoder
