#pragma once
// Which authenticated link each of a session's streams is (docs/protocols.md,
// "Authenticated links"): its link id and payload protocol, its verifier,
// and a sink that signs every message it is given (the commands, replay's
// frames).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/core/link_key.hpp"
#include "midhmi/drivers/auth_frame.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/transport/byte_stream.hpp"
#include "midhmi/transport/endpoint.hpp"

namespace midhmi::online {

/// The link id and payload protocol of a stream: "emg" (armband stream),
/// "hand_imu" and "forearm_imu" (LP-BUS), "commands" (JSON lines). ConfigError for
/// any other name.
struct LinkIdentity {
  /// The link id bound into every authenticated frame.
  std::uint32_t link;
  /// The payload protocol bound into every authenticated frame.
  drivers::auth::Content content;
};
/// The identity of stream name `stream`; ConfigError for an unknown name.
LinkIdentity link_identity(const std::string& stream);

/// How a link carries its frames, which decides how its session is set
/// (docs/protocols.md, "Sessions").
enum class Carrier : std::uint8_t {
  connection,  ///< TCP: the receiver sends each connection a challenge with a fresh session
  datagrams,   ///< UDP: the sender announces its session; frames are held to the freshness bound
  recording,   ///< a file (or a serial line): the sender announces its session; no freshness bound
};
/// The carrier of an endpoint: tcp and tcp-listen are connections, udp datagrams, the rest recordings.
Carrier carrier_of(const transport::Endpoint& endpoint);

/// Seconds by which an announced session's frame (UDP) may lie from the
/// receiver's clock, either way, before it is stale: the sender's and the
/// receiver's clocks must agree better than this, less the link's delay.
inline constexpr double kDefaultFreshnessS = 2.0;

/// A verifier for a stream's link: challenged for a connection, announced
/// otherwise (datagrams: with `freshness_s`, reordered by up to 64 frames;
/// a byte stream: none reordered). ConfigError for an unknown stream or a
/// freshness that is not positive and finite.
drivers::auth::Verifier make_verifier(const LinkKey& key, const std::string& stream, Carrier carrier,
                                      double freshness_s = kDefaultFreshnessS);

/// A sink whose every message goes in an authenticated frame of stream
/// `stream`'s link: over TCP in the session each connection's receiver
/// chose (its challenge comes first; until then the connection is sent
/// nothing), otherwise in a session this sink announces (a random id,
/// counting in wall-clock microseconds). midhmi::Error as open_sink;
/// ConfigError for an unknown stream.
std::unique_ptr<transport::ByteSink> open_signed_sink(const transport::Endpoint& endpoint, const LinkKey& key, const std::string& stream,
                                                      transport::SinkOptions options = {});

/// Where a session's commands go (`serve --commands`): a sink that never
/// holds up decoding, with a queue of 1 MiB (a client that reads slowly,
/// or not at all, misses whole commands, counted as dropped), signed as
/// open_signed_sink() signs when there is a key, plain otherwise.
/// midhmi::Error as open_sink.
std::unique_ptr<transport::ByteSink> open_commands_sink(const std::string& url, const std::optional<LinkKey>& key);

/// What a session says once at its start when some links take frames
/// without a key: `plain_inputs` names the input streams without one,
/// `commands_unsigned` says the commands go out unsigned. Empty when every
/// link is authenticated.
std::string unauthenticated_links_warning(const std::vector<std::string>& plain_inputs, bool commands_unsigned);

/// Puts each message in one authenticated frame of its link, in a session
/// it announces: a random session id, counting in wall-clock microseconds
/// (for sinks that cannot hear their receiver: UDP, files; open_signed_sink
/// chooses).
class SigningSink final : public transport::ByteSink {
 public:
  /// Signs what is written with `key` for stream `stream` (ConfigError for an unknown name) and writes to `inner`.
  SigningSink(std::unique_ptr<transport::ByteSink> inner, const LinkKey& key, const std::string& stream);
  void write(std::span<const std::uint8_t> bytes) override;
  /// Of the inner sink.
  long dropped_bytes() const noexcept override { return inner_->dropped_bytes(); }
  long dropped_messages() const noexcept override { return inner_->dropped_messages(); }
  /// The inner sink's.
  const std::string& name() const noexcept override { return inner_->name(); }
  /// The inner sink's.
  transport::LinkCounters link_counters() const noexcept override { return inner_->link_counters(); }
  bool flush(std::chrono::milliseconds timeout) override { return inner_->flush(timeout); }

 private:
  std::unique_ptr<transport::ByteSink> inner_;
  drivers::auth::Signer signer_;
  std::vector<std::uint8_t> frame_;
};

/// " <p>_authenticated=N <p>_bad_tag=N <p>_replayed=N ..." for a summary line: every rejection reason.
std::string rejection_fields(const std::string& prefix, const drivers::auth::VerifierCounters& c);

}  // namespace midhmi::online
