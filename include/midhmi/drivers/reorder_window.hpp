#pragma once
// Puts the frames of one stream back in sequence order, as UDP may deliver
// them late, twice or not at all. Sequence numbers are 32-bit and wrap;
// "after" is serial-number arithmetic (the signed 32-bit difference).
//
// With a window of W, the frame `next` (the lowest not yet delivered or
// given up) is delivered as soon as it arrives, and with it every buffered
// frame that follows without a gap. A frame up to W - 1 ahead of `next` is
// buffered. A frame W or more ahead moves the window: the missing frames it
// leaves behind are given up (lost) and the buffered ones delivered. So a
// gap costs at most W - 1 frames of latency, and W = 1 never buffers (the
// right choice for TCP, where a gap is always a loss).
//
// The first frame of a stream (and the first after a restart) sets where
// its sequence starts: a lower number arriving after it is late.
//
// Counting:
//   delivered   frames handed out, in order;
//   lost        sequence numbers given up;
//   duplicates  a frame already delivered (among the last 64) or buffered: dropped;
//   reordered   a frame that arrived after one with a higher number, still delivered in order;
//   late        a frame behind `next` that was not delivered before (given up, or older
//               than the last 64): dropped;
//   restarts    a jump of at least restart_gap either way (the sender restarted):
//               the buffer is flushed and counting starts again from that frame, no loss counted.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace midhmi::drivers {

/// What a reorder window did (the top of this file defines each count).
struct ReorderCounters {
  /// Frames delivered, lost, duplicated, reordered, late, and sender restarts.
  ///@{
  std::uint64_t delivered = 0, lost = 0, duplicates = 0, reordered = 0, late = 0, restarts = 0;
  ///@}
  /// Field-wise equality (tests compare whole counter sets).
  friend bool operator==(const ReorderCounters&, const ReorderCounters&) = default;
  /// Adds `o` field by field (totals over streams).
  ReorderCounters& operator+=(const ReorderCounters& o) noexcept {
    delivered += o.delivered, lost += o.lost, duplicates += o.duplicates;
    reordered += o.reordered, late += o.late, restarts += o.restarts;
    return *this;
  }
};

/// Puts one stream's frames back in sequence order with W slots (W = 1: no buffering).
class ReorderWindow {
 public:
  /// `window` >= 1 slots of `max_frame` bytes each, allocated here once;
  /// ConfigError for a zero window or a restart_gap not above the window.
  ReorderWindow(std::size_t window, std::size_t max_frame, std::uint32_t restart_gap = 1u << 16);

  /// Accepts frame `sequence` (`bytes.size()` <= max_frame) and calls
  /// deliver(span) for every frame it releases, in order. A released span
  /// is valid during its call.
  template <class Deliver>
  void push(std::uint32_t sequence, std::span<const std::uint8_t> bytes, Deliver&& deliver);
  /// The end of the stream: delivers every buffered frame (gaps between them are lost).
  template <class Deliver>
  void flush(Deliver&& deliver);

  const ReorderCounters& counters() const noexcept { return counters_; }  ///< since construction
  std::size_t window() const noexcept { return slots_.size(); }  ///< slots, W
  std::size_t buffered() const noexcept { return buffered_; }  ///< frames held now

 private:
  [[noreturn]] void throw_too_large(std::size_t size) const;
  struct Slot {
    bool full = false;
    std::size_t size = 0;
  };
  std::span<const std::uint8_t> slot_bytes(std::size_t i) const noexcept {
    return {storage_.data() + i * max_frame_, slots_[i].size};
  }
  // The slot of a sequence number in [next_, next_ + window): slots form a
  // ring starting at head_, the slot of next_ (so wrapping sequence
  // numbers never collide, whatever the window).
  std::size_t index(std::uint32_t sequence) const noexcept {
    return (head_ + static_cast<std::size_t>(sequence - next_)) % slots_.size();
  }
  // Steps `next_` by one: the frame there is delivered (if buffered) or lost.
  template <class Deliver>
  void advance(Deliver& deliver);
  void mark(bool delivered) noexcept {
    history_ = (history_ << 1) | (delivered ? 1u : 0u);
    ++next_;
    head_ = (head_ + 1) % slots_.size();
  }

  std::size_t max_frame_;
  std::uint32_t restart_gap_;
  std::vector<Slot> slots_;
  std::vector<std::uint8_t> storage_;
  std::size_t buffered_ = 0;
  bool started_ = false;
  std::uint32_t next_ = 0;      // lowest sequence not yet delivered or given up
  std::size_t head_ = 0;        // its slot
  std::uint32_t highest_ = 0;   // highest sequence accepted
  std::uint64_t history_ = 0;   // bit k: next_ - 1 - k was delivered
  ReorderCounters counters_;
};

template <class Deliver>
void ReorderWindow::advance(Deliver& deliver) {
  const std::size_t i = head_;
  Slot& s = slots_[i];
  if (s.full) {
    s.full = false;
    --buffered_;
    ++counters_.delivered;
    mark(true);
    deliver(slot_bytes(i));
  } else {
    ++counters_.lost;
    mark(false);
  }
}

template <class Deliver>
void ReorderWindow::flush(Deliver&& deliver) {
  while (buffered_ > 0) advance(deliver);
}

template <class Deliver>
void ReorderWindow::push(std::uint32_t sequence, std::span<const std::uint8_t> bytes, Deliver&& deliver) {
  if (bytes.size() > max_frame_) throw_too_large(bytes.size());
  const auto window = static_cast<std::int64_t>(slots_.size());
  if (started_) {
    const std::int64_t d = static_cast<std::int32_t>(sequence - next_);
    if (d <= -static_cast<std::int64_t>(restart_gap_) || d >= restart_gap_) {
      flush(deliver);
      ++counters_.restarts;
      started_ = false;
    } else if (d < 0) {
      const std::int64_t k = -d - 1;  // sequence == next_ - 1 - k
      if (k < 64 && ((history_ >> k) & 1u)) ++counters_.duplicates;
      else ++counters_.late;
      return;
    }
  }
  if (!started_) {
    started_ = true;
    next_ = highest_ = sequence;
    head_ = 0;
    history_ = 0;
  }
  // Move the window until `sequence` falls inside it.
  while (static_cast<std::int32_t>(sequence - next_) >= window) {
    if (buffered_ == 0) {  // nothing to deliver on the way: jump
      const std::uint32_t jump = (sequence - next_) - static_cast<std::uint32_t>(window - 1);
      counters_.lost += jump;
      history_ = jump >= 64 ? 0 : history_ << jump;
      next_ += jump;
      head_ = (head_ + jump) % slots_.size();
      break;
    }
    advance(deliver);
  }
  const std::size_t at = index(sequence);
  Slot& slot = slots_[at];
  if (slot.full) {  // inside the window a slot holds only its own sequence number
    ++counters_.duplicates;
    return;
  }
  if (static_cast<std::int32_t>(sequence - highest_) < 0) ++counters_.reordered;
  else highest_ = sequence;
  if (sequence != next_) {
    slot.full = true;
    slot.size = bytes.size();
    std::copy(bytes.begin(), bytes.end(), storage_.begin() + static_cast<std::ptrdiff_t>(at * max_frame_));
    ++buffered_;
  } else {
    ++counters_.delivered;
    mark(true);
    deliver(bytes);
  }
  // Release what now follows without a gap (also after the window moved).
  while (slots_[head_].full) advance(deliver);
}

}  // namespace midhmi::drivers
