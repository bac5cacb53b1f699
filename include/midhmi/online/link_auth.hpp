#pragma once
// Which authenticated link each of a session's streams is (docs/protocols.md,
// "Authenticated links"): its link id and payload protocol, its verifier,
// and a sink that signs every message it is given (the commands, replay's
// frames).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "midhmi/core/link_key.hpp"
#include "midhmi/drivers/auth_frame.hpp"
#include "midhmi/drivers/auth_verifier.hpp"
#include "midhmi/transport/byte_stream.hpp"

namespace midhmi::online {

/// The link id and payload protocol of a stream: "emg" (armband stream),
/// "hand" and "forearm" (LP-BUS), "commands" (JSON lines). ConfigError for
/// any other name.
struct LinkIdentity {
  /// The link id bound into every authenticated frame.
  std::uint32_t link;
  /// The payload protocol bound into every authenticated frame.
  drivers::auth::Content content;
};
/// The identity of stream name `stream`; ConfigError for an unknown name.
LinkIdentity link_identity(const std::string& stream);

/// A verifier for a stream's link; a datagram link accepts counters
/// reordered by up to 64 frames, a byte stream none.
drivers::auth::Verifier make_verifier(const LinkKey& key, const std::string& stream, bool datagrams);

/// What a session says once at its start when some links take frames
/// without a key: `plain_inputs` names the input streams without one,
/// `commands_unsigned` says the commands go out unsigned. Empty when every
/// link is authenticated.
std::string unauthenticated_links_warning(const std::vector<std::string>& plain_inputs, bool commands_unsigned);

/// Puts each message in one authenticated frame of its link, with counters
/// starting at the wall clock in microseconds (clock_counter_start), so that
/// a restarted sender never repeats one.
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
