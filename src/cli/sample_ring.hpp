#pragma once
// A FIFO of fixed-width rows of doubles for `midhmi serve`'s samples on
// their way from a reader thread to the Decoder. It grows by doubling and
// never shrinks, so once the largest burst has been seen nothing is
// allocated any more.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace midhmi::cli {

class SampleRing {
 public:
  explicit SampleRing(std::size_t width = 1) : w_(width) {}

  std::size_t width() const noexcept { return w_; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }

  /// A new row at the back, to be filled by the caller.
  double* push() {
    if (size_ == cap_) grow();
    double* row = &data_[((head_ + size_) % cap_) * w_];
    ++size_;
    return row;
  }
  const double* front() const noexcept { return &data_[head_ * w_]; }
  void pop() noexcept {
    head_ = (head_ + 1) % cap_;
    --size_;
  }
  /// Moves every row of `other` (same width) to the back of this one.
  void take_all(SampleRing& other) {
    while (!other.empty()) {
      std::copy_n(other.front(), w_, push());
      other.pop();
    }
  }

 private:
  void grow() {
    const std::size_t cap = std::max<std::size_t>(64, cap_ * 2);
    std::vector<double> d(cap * w_);
    for (std::size_t i = 0; i < size_; ++i) std::copy_n(&data_[((head_ + i) % cap_) * w_], w_, &d[i * w_]);
    data_.swap(d);
    cap_ = cap;
    head_ = 0;
  }

  std::size_t w_, head_ = 0, size_ = 0, cap_ = 0;
  std::vector<double> data_;
};

}  // namespace midhmi::cli
