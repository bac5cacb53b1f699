#pragma once
// The one queue between two threads: a fixed ring of slots shared by one
// producer thread and one consumer thread, without a lock. RingBuffer is
// its single-threaded sibling (it overwrites when full, which two threads
// could not agree on); this one never overwrites: the producer asks for a
// slot, fills it in place and publishes it, and when the ring is full it
// is told so and decides (wait, or drop and count).
//
// Slots are allocated once, each a copy of a prototype, so slots that own
// storage (a channel vector) keep it and neither side ever allocates.
//
// Indices only grow: `produced()` counts every publish since construction,
// `consumed()` every pop; the slot of index i is i % capacity. The producer
// writes the tail with release after filling the slot, the consumer reads
// it with acquire before reading the slot (and the same the other way for
// the head), so a slot is never read while written.
#include <atomic>
#include <cstddef>
#include <vector>

namespace midhmi {

/// Lock-free fixed-capacity FIFO for exactly one producer and one consumer thread.
template <class T>
class SpscRing {
 public:
  /// `capacity` slots (at least one), each a copy of `prototype`.
  explicit SpscRing(std::size_t capacity, const T& prototype = T{}) : slots_(capacity == 0 ? 1 : capacity, prototype) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Slots, fixed at construction.
  std::size_t capacity() const noexcept { return slots_.size(); }

  // Producer side.
  /// The next free slot to fill in place (it holds what it held before), or
  /// nullptr when the ring is full. Nothing is visible before publish().
  T* try_slot() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= slots_.size()) return nullptr;
    return &slots_[tail % slots_.size()];
  }
  /// Makes the slot try_slot() gave visible to the consumer.
  void publish() noexcept { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  // Consumer side.
  /// The oldest published slot, or nullptr when none is.
  const T* front() const noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[head % slots_.size()];
  }
  /// Releases the slot front() gave (there must be one).
  void pop() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  // Either side (a snapshot: the other thread may move it at once).
  /// Publishes since construction.
  std::size_t produced() const noexcept { return tail_.load(std::memory_order_acquire); }
  /// Pops since construction.
  std::size_t consumed() const noexcept { return head_.load(std::memory_order_acquire); }
  /// Published and not yet popped.
  std::size_t size() const noexcept {
    const std::size_t head = consumed();  // first: the tail read after it is never behind it
    return produced() - head;
  }
  /// Nothing published is waiting.
  bool empty() const noexcept { return size() == 0; }

 private:
  std::vector<T> slots_;
  // Each index on its own cache line: the two threads each write one.
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace midhmi
