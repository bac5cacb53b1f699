#pragma once
// Byte sources and sinks over POSIX sockets, serial ports and files, for
// the device drivers and `midhmi serve` / `midhmi replay`.
//
// Under load and faults (docs/protocols.md, "Endpoints"): every TCP socket
// has keepalive probes, so a half-open connection (a peer that vanished
// without closing) ends within about 8 s; `idle=` closes a connection that
// stays silent; a tcp-listen source serves one client and keeps at most
// `pending=` others waiting, refusing the rest; `allow=` refuses other
// sources; a sink with a queue never waits for a slow client: what does
// not fit is dropped, whole messages at a time, and counted.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "midhmi/transport/endpoint.hpp"

namespace midhmi::transport {

/// What an endpoint refused or closed, for the status of a program.
struct LinkCounters {
  long refused_sources = 0;      ///< connections or datagrams from outside the allow-list
  long refused_connections = 0;  ///< connections beyond the ones served and kept waiting
  long idle_closed = 0;          ///< connections closed after `idle` seconds of silence
  long closed_by_request = 0;    ///< connections closed by close_connection()
  /// Sink connections closed because the peer's greeting did not come in
  /// time or was refused (ConnectionSession)
  long refused_greetings = 0;
};

/// Where bytes come from: a TCP client or listener, a UDP socket, a serial port or a file.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Reads what is available into `buffer`, waiting at most `timeout`;
  /// returns the byte count (0: nothing arrived). A dropped TCP link is
  /// reconnected inside (counted in reconnects()); a file at its end
  /// returns 0 and sets finished().
  virtual std::size_t read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) = 0;
  virtual bool finished() const noexcept { return false; }  ///< a file source has been read to its end
  virtual bool connected() const noexcept = 0;  ///< a peer is connected now (always true for files and UDP)
  virtual long reconnects() const noexcept { return 0; }  ///< times a dropped TCP link was reconnected
  virtual const std::string& name() const noexcept = 0;  ///< the endpoint's URL
  /// True when every read() returns exactly one datagram (UDP).
  virtual bool datagrams() const noexcept { return false; }
  /// Ends the current connection (e.g. a client that sends nothing that
  /// verifies): a tcp-listen source serves the next waiting client, a tcp
  /// client reconnects later. No effect on other kinds.
  virtual void close_connection() {}
  virtual LinkCounters link_counters() const noexcept { return {}; }  ///< what the endpoint refused or closed so far
  /// Sends `bytes` back to the present peer (a receiver's session challenge):
  /// a TCP connection's; false when there is none to send on (other kinds,
  /// no client now) or it failed.
  virtual bool reply(std::span<const std::uint8_t> bytes) {
    (void)bytes;
    return false;
  }
};

/// The framing of one connection of a TCP sink whose peer speaks first: a
/// receiver that sends a greeting (a session challenge, docs/protocols.md
/// "Sessions") before it takes anything. Until the greeting has come and
/// been accepted, the connection is sent nothing; each message is then
/// framed for that connection alone.
class ConnectionSession {
 public:
  virtual ~ConnectionSession() = default;
  /// Bytes of the peer's greeting.
  virtual std::size_t greeting_size() const noexcept = 0;
  /// The peer's greeting: "" when it is accepted, otherwise why not (the
  /// connection is closed and counted in refused_greetings).
  virtual std::string accept_greeting(std::span<const std::uint8_t> greeting) = 0;
  /// `message` as it goes to this connection; valid until the next call.
  virtual std::span<const std::uint8_t> frame(std::span<const std::uint8_t> message) = 0;
};

/// Where bytes go: a TCP client or listener (one or more clients), a UDP socket, a serial port or a file.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  /// Sends one message (a UDP sink: one datagram). A TCP sink whose peer is
  /// gone drops it, counts it and reconnects on a later write; with a queue,
  /// a message that does not fit a slow client's queue is dropped for that
  /// client (never a part of one: each client gets whole messages).
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  virtual long dropped_bytes() const noexcept { return 0; }  ///< bytes of dropped messages
  /// Messages dropped, counted per client that missed them.
  virtual long dropped_messages() const noexcept { return 0; }
  virtual const std::string& name() const noexcept = 0;  ///< the endpoint's URL
  virtual LinkCounters link_counters() const noexcept { return {}; }  ///< what the endpoint refused or closed so far
  /// Sends what still waits in the queues for slow clients, waiting up to
  /// `timeout` (at the end of a session, so that the last messages are
  /// not lost with the process); what is left then is dropped and counted.
  /// true when nothing was left.
  virtual bool flush(std::chrono::milliseconds timeout) {
    (void)timeout;
    return true;
  }
};

/// How a sink treats clients that read slowly.
struct SinkOptions {
  /// Bytes held per TCP client that does not keep up; messages that do not
  /// fit are dropped. 0: write() waits until the client took the bytes (the
  /// sender is slowed to the receiver's pace). The URL's `queue=` wins.
  std::size_t queue_bytes = 0;
  /// TCP: a session for each connection, whose peer must greet first (see
  /// ConnectionSession); empty: connections are sent the bytes as written.
  std::function<std::unique_ptr<ConnectionSession>()> sessions;
  /// How long a connection may take to greet before it is closed (and counted).
  std::chrono::milliseconds greeting_timeout{5000};
};

/// midhmi::Error naming the endpoint when it cannot be opened (a TCP
/// client keeps retrying instead, see ByteSource::read).
std::unique_ptr<ByteSource> open_source(const Endpoint& e);
/// midhmi::Error naming the endpoint when it cannot be opened (a TCP client keeps retrying instead).
std::unique_ptr<ByteSink> open_sink(const Endpoint& e, const SinkOptions& options = {});

}  // namespace midhmi::transport
