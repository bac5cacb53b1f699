#pragma once
// The socket pieces every transport of this folder shares: an owned file
// descriptor, address resolution, waiting for input, TCP settings.
#include <netinet/in.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "midhmi/transport/endpoint.hpp"

namespace midhmi::transport::detail {

using Clock = std::chrono::steady_clock;

/// "what: strerror(errno)".
std::string os_error(const std::string& what);

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = o.fd_;
      o.fd_ = -1;
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  void reset() noexcept;
  int get() const noexcept { return fd_; }
  explicit operator bool() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// The IPv4 address and port of an endpoint ("" is the loopback, "*" every interface).
sockaddr_in resolve(const Endpoint& e);

/// Waits up to `timeout` for input (or a hang-up) on `fd`.
bool readable(int fd, std::chrono::milliseconds timeout);

/// Small messages leave at once (no Nagle delay), and keepalive probes end
/// a connection whose peer vanished: after 5 s of silence, 3 probes 1 s
/// apart. `send_timeout`: data unacknowledged that long ends it too
/// (TCP_USER_TIMEOUT), for connections that are written to.
void tune_tcp(int fd, std::chrono::milliseconds send_timeout = std::chrono::milliseconds(0));

/// The kernel's send buffer of a connection whose writer must not wait
/// (a sink with a queue): fixed instead of growing to megabytes for a
/// client that does not read, so that the memory a slow client costs is
/// bounded by this plus the queue.
inline constexpr int kBoundedSendBuffer = 64 * 1024;
void bound_send_buffer(int fd);

/// A listening TCP socket (non-blocking, so that accepting never waits).
Fd tcp_listen(const Endpoint& e);

/// The next waiting connection of a non-blocking listener, or an empty Fd;
/// `peer` gets the client's IPv4 address (host byte order).
Fd accept_one(int listener, std::uint32_t& peer);

}  // namespace midhmi::transport::detail
