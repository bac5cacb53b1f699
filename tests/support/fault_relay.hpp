#pragma once
// A loopback relay for tests, between a sender (replay, a device) and its
// receiver (serve), that does to the link what a bad network does, on a
// schedule: drops, delays, duplicates, reorders and corrupts what it
// forwards, stalls, and disconnects. Over TCP it relays both directions
// (a receiver's session challenge goes back to the sender) and accepts the
// sender again after a disconnect; over UDP it forwards datagrams. It
// captures what the sender sent, byte for byte, before any fault, so that
// a test can send the same bytes again later (a captured session).
//
// The schedule's times are seconds from the first unit the sender sent (a
// TCP chunk as recv() returned it, or a datagram); each fault applies to
// the units that arrive within [at_s, at_s + for_s).
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace midhmi::test {

/// One fault of a relay's schedule.
struct Fault {
  /// What happens to the units in the fault's time.
  enum class Kind {
    drop,        ///< a unit is not forwarded (with probability `rate`)
    delay,       ///< each unit leaves `delay_s` late (TCP keeps the order)
    duplicate,   ///< a unit is forwarded twice (with probability `rate`)
    reorder,     ///< UDP: a unit is held back and sent after the next one
    corrupt,     ///< one byte of a unit is flipped (with probability `rate`)
    stall,       ///< nothing is forwarded until the fault's time ends, then all of it at once
    disconnect,  ///< TCP: both connections close at at_s; the sender is refused until at_s + for_s
  };
  Kind kind = Kind::drop;  ///< what happens
  double at_s = 0;         ///< from the first unit
  double for_s = 0;        ///< how long
  double rate = 1;         ///< drop, duplicate, corrupt: the share of units hit
  double delay_s = 0;      ///< delay: how late
};

/// What a relay did.
struct RelayCounts {
  long units = 0, dropped = 0, duplicated = 0, reordered = 0, corrupted = 0, delayed = 0, disconnects = 0, connections = 0;
};

/// A TCP or UDP relay on the loopback with a schedule of faults.
class FaultRelay {
 public:
  enum class Protocol { tcp, udp };
  /// Relays to the loopback port `to_port`; `seed` draws the units that rates hit.
  FaultRelay(Protocol protocol, int to_port, std::vector<Fault> schedule = {}, std::uint64_t seed = 1);
  ~FaultRelay();
  FaultRelay(const FaultRelay&) = delete;
  FaultRelay& operator=(const FaultRelay&) = delete;

  int port() const { return port_; }  ///< where the sender connects or sends
  /// What the sender sent towards the receiver, before any fault.
  std::vector<std::uint8_t> captured() const;
  RelayCounts counts() const;
  /// Ends the relay: closes every socket, joins its thread.
  void stop();

 private:
  void run();
  void run_tcp();
  void run_udp();

  Protocol protocol_;
  int to_port_, port_ = 0, listener_ = -1;
  std::vector<Fault> schedule_;
  std::uint64_t seed_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<std::uint8_t> captured_;
  RelayCounts counts_;
  std::thread thread_;
};

}  // namespace midhmi::test
