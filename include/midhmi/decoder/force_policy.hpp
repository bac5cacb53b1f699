#pragma once
// What the grip force command does with MCF-Net's per-window estimates
// (docs/decoder.md, "Force"):
//  - latch (the paper's): after a transition into a grasp, the mean of the
//    first `latch_windows` estimates, then held while the gesture is
//    unchanged, so that the robot's grip does not wobble with the sEMG; the
//    first windows of a grasp are still rising, so the held value is low;
//  - settled: the command follows the estimate after a transition until
//    the estimate has settled (its last `settle_windows` values within
//    `settle_band_n` of each other), or for at most `settle_max_windows`,
//    then holds the mean of those last values: a latch on the plateau;
//  - continuous: every window's estimate is the command;
//  - smoothed: an exponential moving average of the estimates with the
//    time constant `smoothing_windows` (restarted at each transition).
// At rest, or for a gesture without a force network, the command is 0 N.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"

namespace midhmi::decoder {

/// What the grip command does with MCF-Net's per-window force estimates.
enum class ForcePolicy { latch, settled, continuous, smoothed };

/// "latch", "settled", "continuous", "smoothed".
inline std::string_view to_string(ForcePolicy p) noexcept {
  switch (p) {
    case ForcePolicy::latch: return "latch";
    case ForcePolicy::settled: return "settled";
    case ForcePolicy::continuous: return "continuous";
    case ForcePolicy::smoothed: return "smoothed";
  }
  return "?";
}

/// ConfigError naming the text and the choices.
inline ForcePolicy parse_force_policy(std::string_view s) {
  for (ForcePolicy p : {ForcePolicy::latch, ForcePolicy::settled, ForcePolicy::continuous, ForcePolicy::smoothed})
    if (s == to_string(p)) return p;
  throw ConfigError("unknown force policy '" + std::string(s) + "' (expected latch, settled, continuous or smoothed)");
}

/// A force policy and its parameters, in windows (one window step each) and newtons.
struct ForcePolicyParams {
  ForcePolicy policy = ForcePolicy::smoothed;  ///< the Decoder's default (docs/decoder.md)
  int latch_windows = 3;          ///< latch: estimates averaged before the command is held
  int settle_windows = 4;         ///< settled: the last estimates that must agree (at most kMaxSettleWindows)
  double settle_band_n = 1.0;     ///< settled: how far apart they may be (max - min, newtons)
  int settle_max_windows = 27;    ///< settled: the longest wait before holding anyway (about 1 s of 37.5 ms steps)
  /// smoothed: the moving average's time constant, in windows. 2 (75 ms at
  /// the 37.5 ms step) keeps the command's R2 per grasp within 0.02 of the
  /// estimate's at 40 % of the continuous command's jerk; 4 trailed it by up
  /// to 0.09 at 18 % (docs/evaluation.md).
  double smoothing_windows = 2;
};

/// The grip force command of one session, N, window by window.
class ForceCommand {
 public:
  /// The longest run of estimates `settled` compares.
  static constexpr int kMaxSettleWindows = 16;

  /// Parameters out of range are brought into it (at least one window).
  explicit ForceCommand(const ForcePolicyParams& p = {}) noexcept : p_(p) {
    p_.latch_windows = std::max(1, p_.latch_windows);
    p_.settle_windows = std::clamp(p_.settle_windows, 1, kMaxSettleWindows);
    p_.settle_max_windows = std::max(p_.settle_windows, p_.settle_max_windows);
    p_.smoothing_windows = std::max(1.0, p_.smoothing_windows);
  }

  /// A new gesture started (the network's state was reset).
  void transition() noexcept {
    seen_ = 0;
    sum_ = 0;
    held_ = 0;
    latched_ = false;
  }

  /// This window's estimate; returns the command.
  double update(double estimate) noexcept {
    ++seen_;
    switch (p_.policy) {
      case ForcePolicy::continuous: return held_ = estimate;
      case ForcePolicy::smoothed:
        held_ = seen_ == 1 ? estimate : held_ + (estimate - held_) / p_.smoothing_windows;
        return held_;
      case ForcePolicy::latch:
        if (seen_ <= p_.latch_windows) {
          sum_ += estimate;
          held_ = sum_ / seen_;
          latched_ = seen_ == p_.latch_windows;
        }
        return held_;
      case ForcePolicy::settled: return settle(estimate);
    }
    return held_;
  }

  /// Newtons, the latest command.
  double command() const noexcept { return held_; }
  /// The command is held (latch, settled) until the next transition.
  bool latched() const noexcept { return latched_; }
  /// The parameters in use (after bringing them into range).
  const ForcePolicyParams& params() const noexcept { return p_; }

 private:
  double settle(double estimate) noexcept {
    if (latched_) return held_;
    recent_[std::size_t(seen_ - 1) % recent_.size()] = estimate;
    held_ = estimate;  // until it settles, the command follows the estimate
    if (seen_ < p_.settle_windows) return held_;
    double lo = INFINITY, hi = -INFINITY, sum = 0;
    for (int k = 0; k < p_.settle_windows; ++k) {
      const double v = recent_[std::size_t(seen_ - 1 - k) % recent_.size()];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
    }
    if (hi - lo <= p_.settle_band_n || seen_ >= p_.settle_max_windows) {
      held_ = sum / p_.settle_windows;
      latched_ = true;
    }
    return held_;
  }

  ForcePolicyParams p_;
  int seen_ = 0;
  double sum_ = 0, held_ = 0;
  bool latched_ = false;
  std::array<double, kMaxSettleWindows> recent_{};
};

}  // namespace midhmi::decoder
