#pragma once
// Loopback ports for the tests that open real sockets: the kernel picks a
// free ephemeral port when a socket binds to port 0.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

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

}  // namespace midhmi::test
