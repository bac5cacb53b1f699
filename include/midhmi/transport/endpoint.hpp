#pragma once
// Where bytes come from or go to, as a URL (docs/protocols.md, "Endpoints"):
//   tcp://host:port           connect to a server (reconnects when the link drops)
//   tcp-listen://host:port    accept clients (a source serves one at a time)
//   udp://host:port           receive: bind to host:port; send: to host:port
//   serial:///dev/ttyUSB0?baud=921600   a serial port (LP-BUS over USB or Bluetooth RFCOMM)
//   file:///path/to/capture.bin         a file (read) or created file (write)
// An empty host (tcp-listen://:7000) is the loopback, 127.0.0.1: a port is
// open to other machines only when an address says so (0.0.0.0 or * for
// every interface, or one interface's address). Options follow a '?',
// separated by '&':
//   allow=ADDR[/BITS],...  tcp-listen, udp: only these IPv4 sources (others are refused and counted)
//   pending=N              tcp-listen source: connections kept waiting while one is served (default 4)
//   clients=N              tcp-listen sink: clients served at once (default 4)
//   idle=SECONDS           tcp, tcp-listen source: close a connection silent this long (default 0: never)
//   queue=BYTES            tcp, tcp-listen sink: bytes held per client that reads slowly; more are dropped
//                          (0: wait for the client instead; the default is the program's)
//   baud=N                 serial
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace midhmi::transport {

/// An IPv4 network: the addresses whose first `prefix_bits` bits equal `network`'s.
struct AddressRange {
  std::uint32_t network = 0;  ///< host byte order
  int prefix_bits = 32;
  bool contains(std::uint32_t address) const noexcept;
};

struct Endpoint {
  enum class Kind { tcp, tcp_listen, udp, serial, file };
  Kind kind = Kind::tcp;
  std::string host;   ///< tcp, tcp-listen, udp, as written ("" = the loopback)
  int port = 0;
  std::string path;   ///< serial, file
  int baud = 921600;  ///< serial
  std::vector<AddressRange> allow;   ///< tcp-listen, udp: accepted sources; empty: any
  int pending = 4;                   ///< tcp-listen source
  int clients = 4;                   ///< tcp-listen sink
  double idle_s = 0;                 ///< tcp, tcp-listen source
  std::optional<std::size_t> queue;  ///< tcp, tcp-listen sink
  std::string url;    ///< as given

  /// ConfigError naming the URL and what is wrong.
  static Endpoint parse(const std::string& url);
  /// Whether a connection or datagram from `address` (IPv4, host byte order) is accepted.
  bool allows(std::uint32_t address) const noexcept;
  /// The host as it is resolved: "127.0.0.1" for "", "0.0.0.0" for "*".
  std::string resolved_host() const;
};

}  // namespace midhmi::transport
