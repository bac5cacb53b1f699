#pragma once
// What the grip force command does with MCF-Net's per-window estimates.
//  - latch (the paper's): after a transition into a grasp, the estimate is
//    averaged over the first `latch_windows` windows, then held while the
//    gesture is unchanged, so that the robot's grip does not wobble with
//    the sEMG;
//  - continuous: every window's estimate is the command.
// At rest, or for a gesture without a force network, the command is 0 N.
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"

namespace midhmi::decoder {

/// What the grip command does with MCF-Net's per-window force estimates.
enum class ForcePolicy { latch, continuous };

/// "latch" or "continuous"; ConfigError naming the text and the choices.
inline ForcePolicy parse_force_policy(std::string_view s) {
  if (s == "latch") return ForcePolicy::latch;
  if (s == "continuous") return ForcePolicy::continuous;
  throw ConfigError("unknown force policy '" + std::string(s) + "' (expected latch or continuous)");
}

/// The grip force command of one grasp, N: latched after the first windows, or continuous.
class ForceLatch {
 public:
  /// `latch_windows` below 1 count as 1.
  explicit ForceLatch(ForcePolicy policy = ForcePolicy::latch, int latch_windows = 3) noexcept
      : policy_(policy), latch_windows_(latch_windows < 1 ? 1 : latch_windows) {}

  /// A new gesture started (the network's state was reset).
  void transition() noexcept {
    seen_ = 0;
    sum_ = 0;
    held_ = 0;
  }
  /// This window's estimate; returns the command.
  double update(double estimate) noexcept {
    if (policy_ == ForcePolicy::continuous) return held_ = estimate;
    if (seen_ < latch_windows_) {
      sum_ += estimate;
      ++seen_;
      held_ = sum_ / seen_;
    }
    return held_;
  }
  /// Newtons, the latest command.
  double command() const noexcept { return held_; }
  /// The latch average is complete and held.
  bool latched() const noexcept { return policy_ == ForcePolicy::latch && seen_ >= latch_windows_; }

 private:
  ForcePolicy policy_;
  int latch_windows_;
  int seen_ = 0;
  double sum_ = 0, held_ = 0;
};

}  // namespace midhmi::decoder
