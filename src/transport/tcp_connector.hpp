#pragma once
// The one connect-and-retry of tcp:// sources and sinks. Attempts are
// non-blocking and at most every 200 ms, so an unreachable host costs a
// caller at most the `wait` it gives, never the kernel's minutes of SYN
// retries, and a receiver that starts later is found once it listens.
#include <chrono>

#include "posix_socket.hpp"

namespace midhmi::transport::detail {

class TcpConnector {
 public:
  /// `send_timeout`: see tune_tcp (0 for a connection that is only read);
  /// `bounded`: the connection's writer must not wait (bound_send_buffer).
  TcpConnector(const Endpoint& e, std::chrono::milliseconds send_timeout, bool bounded = false);

  /// True when connected. Otherwise starts an attempt (if the last one is
  /// 200 ms old) or goes on with one, waiting for it up to `wait`.
  bool ensure(std::chrono::milliseconds wait);
  /// Closes the connection; ensure() connects again later.
  void drop() noexcept;

  bool connected() const noexcept { return bool(s_) && !connecting_; }
  int fd() const noexcept { return s_.get(); }
  /// Connections made so far.
  long connects() const noexcept { return connects_; }
  /// When the present connection was made.
  Clock::time_point connected_at() const noexcept { return connected_at_; }
  /// When the next attempt may start (now, if it may).
  Clock::time_point next_attempt() const noexcept { return next_attempt_; }

 private:
  bool start(Clock::time_point now);
  bool complete();

  sockaddr_in addr_;
  std::chrono::milliseconds send_timeout_;
  bool bounded_;
  Fd s_;
  bool connecting_ = false;
  long connects_ = 0;
  Clock::time_point next_attempt_{}, give_up_at_{}, connected_at_{};
};

}  // namespace midhmi::transport::detail
