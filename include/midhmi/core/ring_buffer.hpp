#pragma once
// The one ring buffer of midhmi: a FIFO of a fixed number of slots,
// allocated once at construction, so that pushing and popping never
// allocate (the real-time rule of the decode path). Every slot starts as a
// copy of a prototype, so slots that own storage (an Eigen vector of the
// channel count, a row of samples) keep it for the buffer's life and a
// push only assigns into it.
//
// When the buffer is full, push_back() overwrites the oldest slot and
// counts it in overwritten(); callers that must not lose anything check
// full() first (and wait, or drop the newest and count it themselves).
//
// Every push has an absolute index (0, 1, 2, ...): the slots held are the
// indices [first_index(), next_index()), so that a stream's samples can be
// addressed by their position in the stream while only the newest are kept.
#include <cstddef>
#include <vector>

namespace midhmi {

template <class T>
class RingBuffer {
 public:
  RingBuffer() = default;
  /// `capacity` slots (at least one), each a copy of `prototype`.
  explicit RingBuffer(std::size_t capacity, const T& prototype = T{}) : slots_(capacity == 0 ? 1 : capacity, prototype) {}

  std::size_t capacity() const noexcept { return slots_.size(); }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == slots_.size(); }
  /// Slots overwritten by a push into a full buffer, since construction.
  long overwritten() const noexcept { return overwritten_; }

  /// A new slot at the back, to be assigned by the caller; over the oldest
  /// one when full. The slot holds whatever it held before.
  T& push_back() noexcept {
    if (full()) {
      head_ = wrap(head_ + 1);
      --size_;
      ++overwritten_;
    }
    T& slot = slots_[wrap(head_ + size_)];
    ++size_;
    ++next_index_;
    return slot;
  }
  void push_back(const T& value) { push_back() = value; }

  /// Removes the oldest slot (the buffer must not be empty).
  void pop_front() noexcept {
    head_ = wrap(head_ + 1);
    --size_;
  }
  /// Removes every slot; the absolute indices go on from where they were.
  void clear() noexcept {
    head_ = 0;
    size_ = 0;
  }
  /// Removes every slot and starts the absolute indices again at 0.
  void reset() noexcept {
    clear();
    next_index_ = 0;
    overwritten_ = 0;
  }

  T& front() noexcept { return slots_[head_]; }
  const T& front() const noexcept { return slots_[head_]; }
  T& back() noexcept { return slots_[wrap(head_ + size_ - 1)]; }
  const T& back() const noexcept { return slots_[wrap(head_ + size_ - 1)]; }
  /// The i-th oldest slot held (0 = front), i < size().
  T& operator[](std::size_t i) noexcept { return slots_[wrap(head_ + i)]; }
  const T& operator[](std::size_t i) const noexcept { return slots_[wrap(head_ + i)]; }
  /// The k-th newest slot held (0 = back), k < size().
  T& from_back(std::size_t k) noexcept { return (*this)[size_ - 1 - k]; }
  const T& from_back(std::size_t k) const noexcept { return (*this)[size_ - 1 - k]; }

  /// The absolute index the next push gets (the count of pushes so far).
  long next_index() const noexcept { return next_index_; }
  /// The absolute index of the front slot.
  long first_index() const noexcept { return next_index_ - long(size_); }
  bool holds(long index) const noexcept { return index >= first_index() && index < next_index_; }
  /// The slot of absolute index `index` (holds(index) must be true).
  T& at_index(long index) noexcept { return (*this)[std::size_t(index - first_index())]; }
  const T& at_index(long index) const noexcept { return (*this)[std::size_t(index - first_index())]; }

 private:
  std::size_t wrap(std::size_t i) const noexcept { return i % slots_.size(); }

  std::vector<T> slots_ = std::vector<T>(1);
  std::size_t head_ = 0, size_ = 0;
  long next_index_ = 0, overwritten_ = 0;
};

}  // namespace midhmi
