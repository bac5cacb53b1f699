#pragma once
// The newest orientations of one IMU, for slerp at sEMG sample times as
// they arrive: the streaming form of resample_slerp, with the same rule for
// gaps (signal/resample.hpp, interpolation_fraction). Fixed capacity, so a
// push never allocates.
#include <cstddef>

#include "midhmi/core/ring_buffer.hpp"
#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/signal/resample.hpp"

namespace midhmi::signal {

class QuaternionHistory {
 public:
  /// How a time is covered by the history.
  enum class Cover {
    yes,      ///< interpolated (or on a sample)
    not_yet,  ///< after the newest sample: a later one may still come
    gap,      ///< between two samples further apart than the gap limit
    lost,     ///< before the oldest sample still held
  };

  explicit QuaternionHistory(std::size_t capacity = 512) : ring_(capacity) {}

  /// false (and nothing kept) for a time not after the newest one.
  bool push(double t, const Quatd& q) noexcept {
    if (!ring_.empty() && !(t > ring_.back().t)) return false;
    ring_.push_back(Timed{t, q});
    return true;
  }
  void clear() noexcept { ring_.clear(); }
  bool empty() const noexcept { return ring_.empty(); }
  double newest_t() const noexcept { return ring_.back().t; }

  /// The orientation at t, as resample_slerp computes it offline.
  Cover at(double t, double max_gap_s, Quatd& out) const noexcept {
    if (ring_.empty() || t > ring_.back().t) return Cover::not_yet;
    if (t < ring_.front().t) return Cover::lost;
    std::size_t k = 0;  // k-th newest; walk back to the first sample at or before t
    while (k + 1 < ring_.size() && ring_.from_back(k).t > t) ++k;
    const Timed& before = ring_.from_back(k);
    const Timed& after = k > 0 ? ring_.from_back(k - 1) : before;  // k == 0 only when t is the newest time
    const auto a = interpolation_fraction(t, before.t, after.t, max_gap_s);
    if (!a) return Cover::gap;
    out = *a == 0.0 ? before.q : slerp(before.q, after.q, *a);
    return Cover::yes;
  }

 private:
  struct Timed {
    double t = 0;
    Quatd q;
  };
  RingBuffer<Timed> ring_;
};

}  // namespace midhmi::signal
