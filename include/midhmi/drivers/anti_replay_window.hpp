#pragma once
// The anti-replay window of an authenticated link (RFC 4303 section 3.4.3,
// RFC 6347 section 4.1.2.6: IPsec's and DTLS's): which 64-bit counters are
// accepted. With the highest counter accepted so far H and a window of W:
//   c > H                 accepted (the window moves on; any jump forward is fine);
//   H - W < c <= H        accepted once: a frame that datagrams reordered;
//   c <= H - W            rejected: too old to tell whether it was seen.
// W = 1 accepts only counters above every earlier one: right for byte
// streams (TCP), which never reorder, so any older counter is a replay.
// The first counter of a link is accepted whatever it is (see
// docs/protocols.md, "What is protected").
//
// Only frames whose tag verified may move the window (accept()); otherwise
// a forger could push it forward and lock the sender out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi::drivers::auth {

class AntiReplayWindow {
 public:
  static constexpr std::size_t kMaxSize = 64;

  /// `size` counters, 1 .. 64; ConfigError otherwise.
  explicit AntiReplayWindow(std::size_t size) : size_(size) {
    if (size < 1 || size > kMaxSize)
      throw ConfigError("anti-replay window: " + std::to_string(size) + " counters; it holds 1 to 64");
  }

  /// Whether `counter` would be accepted; changes nothing.
  bool fresh(std::uint64_t counter) const noexcept {
    if (!started_ || counter > highest_) return true;
    const std::uint64_t behind = highest_ - counter;
    return behind < size_ && ((seen_ >> behind) & 1u) == 0;
  }

  /// Records `counter` as seen; call only for a fresh() counter of a verified frame.
  void accept(std::uint64_t counter) noexcept {
    if (!started_) {
      started_ = true;
      highest_ = counter;
      seen_ = 1;
    } else if (counter > highest_) {
      const std::uint64_t ahead = counter - highest_;
      seen_ = ahead >= 64 ? 0 : seen_ << ahead;
      seen_ |= 1;
      highest_ = counter;
    } else {
      seen_ |= std::uint64_t{1} << (highest_ - counter);
    }
    if (size_ < 64) seen_ &= (std::uint64_t{1} << size_) - 1;
  }

  std::size_t size() const noexcept { return size_; }
  bool started() const noexcept { return started_; }
  /// The highest counter accepted (meaningful once started()).
  std::uint64_t highest() const noexcept { return highest_; }

 private:
  std::size_t size_;
  bool started_ = false;
  std::uint64_t highest_ = 0;
  std::uint64_t seen_ = 0;  // bit k: counter highest_ - k was accepted
};

}  // namespace midhmi::drivers::auth
