#pragma once
// The paper's debounce of the gesture decision: a transition to a new
// gesture only after the classifier has predicted it in `windows`
// consecutive windows. Until the first decision the output is `initial`.
namespace midhmi::decoder {

/// The paper's gesture debounce: a new gesture only after `windows` consecutive windows predict it.
class Debouncer {
 public:
  /// `windows` below 1 count as 1; `initial` is the gesture before any transition (0, rest).
  explicit Debouncer(int windows = 3, int initial = 0) noexcept : need_(windows < 1 ? 1 : windows), current_(initial), initial_(initial) {}

  /// Feeds one window's prediction; returns the debounced gesture.
  int update(int predicted) noexcept {
    if (predicted == current_) {
      run_ = 0;
      return current_;
    }
    if (predicted == candidate_) ++run_;
    else {
      candidate_ = predicted;
      run_ = 1;
    }
    if (run_ >= need_) {
      current_ = candidate_;
      run_ = 0;
    }
    return current_;
  }
  /// The debounced gesture.
  int current() const noexcept { return current_; }
  /// Back to `initial`, forgetting any candidate run.
  void reset() noexcept {
    current_ = initial_;
    candidate_ = -1;
    run_ = 0;
  }

 private:
  int need_, current_, initial_;
  int candidate_ = -1, run_ = 0;
};

}  // namespace midhmi::decoder
