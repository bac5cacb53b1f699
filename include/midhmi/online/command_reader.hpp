#pragma once
// The receiving side of serve's commands link (docs/protocols.md,
// "Commands (JSON lines)"): reads an endpoint, verifies its authenticated
// frames when there is a key, and hands over each complete JSON line. What
// a robot-side program (examples/teleop_client.cpp) and `midhmi console
// --commands` read the commands with.
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "midhmi/core/link_key.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/transport/byte_stream.hpp"

namespace midhmi::online {

/// Reads the commands link's JSON lines from a URL, verified with its key
/// when given. One thread uses a reader (its read() and the rest).
class CommandReader {
 public:
  /// Opens `url` (a TCP client keeps reconnecting; midhmi::Error naming the
  /// URL when it cannot be opened). With `key`, only lines in frames that
  /// verify are handed over; the rest are counted (auth_counters()).
  CommandReader(const std::string& url, std::optional<LinkKey> key = std::nullopt);
  ~CommandReader();
  /// Moves the open source; the moved-from reader may only be destroyed or assigned.
  CommandReader(CommandReader&&) noexcept;
  /// Moves the open source; the moved-from reader may only be destroyed or assigned.
  CommandReader& operator=(CommandReader&&) noexcept;

  /// Waits up to `timeout` for bytes and calls `line` with each complete
  /// line (without its newline). A line cut off by a dropped connection is
  /// discarded: the next connection starts at a line's beginning. Returns
  /// false once a file source has been read to its end.
  bool read(std::chrono::milliseconds timeout, const std::function<void(std::string_view)>& line);
  /// Whether the link is up now (a TCP link with a key: and serve has been
  /// sent this connection's challenge, so that the next command is signed for it).
  bool connected() const noexcept;
  /// The verifier's counters (all zero without a key).
  drivers::auth::VerifierCounters auth_counters() const;
  /// The source's URL.
  const std::string& url() const noexcept { return url_; }

 private:
  void greet();
  std::string url_;
  std::unique_ptr<transport::ByteSource> source_;
  std::unique_ptr<drivers::auth::Verifier> verifier_;
  long greeted_connection_ = -1;  // the source's reconnects() when this connection's challenge went out
  std::vector<std::uint8_t> buffer_;
  std::string pending_;
  bool was_connected_ = false;
};

}  // namespace midhmi::online
