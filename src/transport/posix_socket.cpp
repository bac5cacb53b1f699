#include "posix_socket.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "midhmi/core/error.hpp"

namespace midhmi::transport::detail {

std::string os_error(const std::string& what) { return what + ": " + std::strerror(errno); }

void Fd::reset() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

sockaddr_in resolve(const Endpoint& e) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  const std::string host = e.resolved_host();
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
    throw Error("endpoint '" + e.url + "': cannot resolve host '" + e.host + "'");
  sockaddr_in a = *reinterpret_cast<sockaddr_in*>(res->ai_addr);
  freeaddrinfo(res);
  a.sin_port = htons(std::uint16_t(e.port));
  return a;
}

bool readable(int fd, std::chrono::milliseconds timeout) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, int(timeout.count())) > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR));
}

void tune_tcp(int fd, std::chrono::milliseconds send_timeout) {
  const int one = 1, idle_s = 5, interval_s = 1, probes = 3;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  ::setsockopt(fd, SOL_SOCKET, SO_KEEPALIVE, &one, sizeof one);
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPIDLE, &idle_s, sizeof idle_s);
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPINTVL, &interval_s, sizeof interval_s);
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPCNT, &probes, sizeof probes);
  if (send_timeout.count() > 0) {
    const unsigned ms = unsigned(send_timeout.count());
    ::setsockopt(fd, IPPROTO_TCP, TCP_USER_TIMEOUT, &ms, sizeof ms);
  }
}

void bound_send_buffer(int fd) {
  const int size = kBoundedSendBuffer;
  ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
}

Fd tcp_listen(const Endpoint& e) {
  Fd s(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!s) throw Error(os_error("endpoint '" + e.url + "': socket"));
  const int one = 1;
  ::setsockopt(s.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const sockaddr_in a = resolve(e);
  if (::bind(s.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(s.get(), 16) != 0)
    throw Error(os_error("endpoint '" + e.url + "': cannot listen"));
  return s;
}

Fd accept_one(int listener, std::uint32_t& peer) {
  for (;;) {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    Fd c(::accept4(listener, reinterpret_cast<sockaddr*>(&a), &len, SOCK_CLOEXEC));
    if (c) {
      peer = a.sin_family == AF_INET ? ntohl(a.sin_addr.s_addr) : 0;
      return c;
    }
    // A connection reset while it waited is gone; try the next one.
    if (errno != ECONNABORTED && errno != EPROTO && errno != EINTR) return Fd();
  }
}

}  // namespace midhmi::transport::detail
