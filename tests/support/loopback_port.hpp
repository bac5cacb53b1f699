#pragma once
// Loopback ports for the tests that open real sockets: the kernel picks a
// free ephemeral port when a socket binds to port 0; clients connect while
// the server under test is still starting.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <thread>

namespace midhmi::test {

/// Binds socket `s` to 127.0.0.1 and a port of the kernel's choosing;
/// returns that port, or -1 when the bind fails.
inline int bind_loopback(int s) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

/// A loopback port free now, for a socket of `type` (SOCK_STREAM: TCP, SOCK_DGRAM: UDP).
inline int free_port(int type = SOCK_STREAM) {
  const int s = ::socket(AF_INET, type, 0);
  const int port = bind_loopback(s);
  ::close(s);
  return port;
}

/// A TCP socket connected to 127.0.0.1:`port`, tried up to `attempts` times
/// 10 ms apart while the server starts; `rcvbuf` > 0 sets SO_RCVBUF before
/// connecting. -1 when no attempt connects.
inline int connect_loopback(int port, int attempts, int rcvbuf = 0) {
  for (int i = 0; i < attempts; ++i) {
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    if (rcvbuf > 0) ::setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) return s;
    ::close(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

/// Waits until some process has bound UDP port `port` on the loopback (a
/// server under test that is starting), up to `timeout`: a bind of our own
/// fails once it has. True when it has.
inline bool wait_udp_bound(int port, std::chrono::milliseconds timeout = std::chrono::milliseconds(30000)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool taken = ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0;
    ::close(s);
    if (taken) return true;
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace midhmi::test
