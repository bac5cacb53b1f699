#include "outgoing_queue.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>

namespace midhmi::transport::detail {
namespace {

// Bytes the socket took without waiting; -1 when the connection failed.
long send_some(int fd, std::span<const std::uint8_t> b) {
  for (;;) {
    const ssize_t n = ::send(fd, b.data(), b.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n >= 0) return long(n);
    if (errno == EINTR) continue;
    return errno == EAGAIN || errno == EWOULDBLOCK ? 0 : -1;
  }
}

}  // namespace

bool OutgoingQueue::flush(int fd) {
  while (head_ < bytes_.size()) {
    const long n = send_some(fd, std::span(bytes_).subspan(head_));
    if (n < 0) return false;
    if (n == 0) return true;
    head_ += std::size_t(n);
  }
  clear();
  return true;
}

bool OutgoingQueue::drain(int fd, std::chrono::steady_clock::time_point deadline) {
  while (queued() > 0) {
    if (!flush(fd)) return false;
    if (queued() == 0) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, int(std::min<long long>(left, 100))) < 0 && errno != EINTR) return false;
  }
  return true;
}

OutgoingQueue::Result OutgoingQueue::write(int fd, std::span<const std::uint8_t> message) {
  if (!flush(fd)) return Result::broken;
  std::size_t sent = 0;
  if (queued() == 0) {
    const long n = send_some(fd, message);
    if (n < 0) return Result::broken;
    sent = std::size_t(n);
    if (sent == message.size()) return Result::sent;
  } else if (queued() + message.size() > limit_) {
    return Result::dropped;
  }
  if (head_ > 0) {  // keep the storage at its size: move what waits to the front
    bytes_.erase(bytes_.begin(), bytes_.begin() + std::ptrdiff_t(head_));
    head_ = 0;
  }
  bytes_.insert(bytes_.end(), message.begin() + std::ptrdiff_t(sent), message.end());
  return Result::queued;
}

bool send_all(int fd, std::span<const std::uint8_t> b) {
  std::size_t done = 0;
  while (done < b.size()) {
    const ssize_t n = ::send(fd, b.data() + done, b.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += std::size_t(n);
  }
  return true;
}

}  // namespace midhmi::transport::detail
