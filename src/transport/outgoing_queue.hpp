#pragma once
// Bytes on their way to one TCP client that may read slowly, so that the
// writer never waits for it: what the socket does not take at once waits
// here, up to a limit; a message that does not fit is dropped whole. A
// message partly sent is always completed first, so the client receives
// whole messages only (with gaps where messages were dropped).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace midhmi::transport::detail {

class OutgoingQueue {
 public:
  enum class Result { sent, queued, dropped, broken };

  /// Holds up to `limit` bytes (plus the rest of one message that had begun to leave).
  explicit OutgoingQueue(std::size_t limit) : limit_(limit) {}

  /// Sends what waits, then `message`, as far as the socket takes them
  /// without blocking. `broken`: the connection failed (close it).
  Result write(int fd, std::span<const std::uint8_t> message);
  std::size_t queued() const noexcept { return bytes_.size() - head_; }
  /// Sends what waits, waiting for the socket until `deadline`; false when
  /// something is left (the connection failed or the deadline passed).
  bool drain(int fd, std::chrono::steady_clock::time_point deadline);
  void clear() noexcept {
    bytes_.clear();
    head_ = 0;
  }

 private:
  bool flush(int fd);

  std::size_t limit_;
  std::vector<std::uint8_t> bytes_;
  std::size_t head_ = 0;
};

/// Sends all of `bytes`, waiting as long as it takes; false when the connection failed.
bool send_all(int fd, std::span<const std::uint8_t> bytes);

}  // namespace midhmi::transport::detail
