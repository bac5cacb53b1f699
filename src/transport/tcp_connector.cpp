#include "tcp_connector.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>

#include <cerrno>

namespace midhmi::transport::detail {
namespace {

constexpr std::chrono::milliseconds kRetry{200};
// An attempt that has not completed in this time is given up (a host that does not answer).
constexpr std::chrono::milliseconds kConnectTimeout{3000};

}  // namespace

TcpConnector::TcpConnector(const Endpoint& e, std::chrono::milliseconds send_timeout, bool bounded)
    : addr_(resolve(e)), send_timeout_(send_timeout), bounded_(bounded) {}

bool TcpConnector::ensure(std::chrono::milliseconds wait) {
  if (connected()) return true;
  const auto now = Clock::now();
  if (!s_) {
    if (now < next_attempt_) return false;
    if (!start(now)) return false;
    if (!connecting_) return true;
  }
  pollfd p{s_.get(), POLLOUT, 0};
  const int ready = ::poll(&p, 1, int(wait.count()));
  if (ready > 0) return complete();
  if (Clock::now() >= give_up_at_) drop();
  return false;
}

bool TcpConnector::start(Clock::time_point now) {
  next_attempt_ = now + kRetry;
  give_up_at_ = now + kConnectTimeout;
  s_ = Fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!s_) return false;
  if (bounded_) bound_send_buffer(s_.get());
  if (::connect(s_.get(), reinterpret_cast<const sockaddr*>(&addr_), sizeof addr_) == 0) {
    connecting_ = true;  // completed at once: complete() finishes the set-up
    return complete();
  }
  if (errno != EINPROGRESS) {
    s_.reset();
    return false;
  }
  connecting_ = true;
  return true;
}

bool TcpConnector::complete() {
  int error = 0;
  socklen_t len = sizeof error;
  if (::getsockopt(s_.get(), SOL_SOCKET, SO_ERROR, &error, &len) != 0 || error != 0) {
    drop();
    return false;
  }
  // Blocking from here: reads wait in poll first; writes that must not wait say so per call.
  const int flags = ::fcntl(s_.get(), F_GETFL);
  ::fcntl(s_.get(), F_SETFL, flags & ~O_NONBLOCK);
  tune_tcp(s_.get(), send_timeout_);
  connecting_ = false;
  ++connects_;
  connected_at_ = Clock::now();
  return true;
}

void TcpConnector::drop() noexcept {
  s_.reset();
  connecting_ = false;
}

}  // namespace midhmi::transport::detail
