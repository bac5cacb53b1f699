#include "midhmi/online/link_auth.hpp"

#include <cmath>
#include <optional>

#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"

namespace midhmi::online {

namespace auth = drivers::auth;

LinkIdentity link_identity(const std::string& stream) {
  if (stream == "emg") return {auth::links::emg, auth::Content::armband};
  if (stream == "hand_imu") return {auth::links::hand_imu, auth::Content::lpbus};
  if (stream == "forearm_imu") return {auth::links::forearm_imu, auth::Content::lpbus};
  if (stream == "commands") return {auth::links::commands, auth::Content::json_lines};
  throw ConfigError("no authenticated link for stream '" + stream + "'");
}

Carrier carrier_of(const transport::Endpoint& e) {
  using K = transport::Endpoint::Kind;
  if (e.kind == K::tcp || e.kind == K::tcp_listen) return Carrier::connection;
  return e.kind == K::udp ? Carrier::datagrams : Carrier::recording;
}

auth::Verifier make_verifier(const LinkKey& key, const std::string& stream, Carrier carrier, double freshness_s) {
  if (!(freshness_s > 0) || !std::isfinite(freshness_s) || freshness_s > 1e6)
    throw ConfigError("the freshness bound of an authenticated link must be 0 < s <= 1e6 seconds, not " + format_number(freshness_s));
  const LinkIdentity id = link_identity(stream);
  using S = auth::VerifierOptions::Sessions;
  return auth::Verifier(key, auth::VerifierOptions{
                                 .link = id.link,
                                 .content = id.content,
                                 .replay_window = carrier == Carrier::datagrams ? 64u : 1u,
                                 .sessions = carrier == Carrier::connection ? S::challenged : S::announced,
                                 .freshness_us = carrier == Carrier::datagrams ? std::uint64_t(std::llround(freshness_s * 1e6)) : 0u,
                             });
}

namespace {

// One TCP connection's session on the sending side: the receiver's
// challenge names the session; each message is then signed in it.
class ChallengedSession final : public transport::ConnectionSession {
 public:
  ChallengedSession(const LinkKey& key, LinkIdentity id) : key_(key), id_(id) {}
  std::size_t greeting_size() const noexcept override { return auth::Challenge::kSize; }
  std::string accept_greeting(std::span<const std::uint8_t> greeting) override {
    try {
      const auth::Challenge c = auth::Challenge::decode(greeting);
      if (c.link != id_.link || c.content != id_.content)
        return "the receiver takes link " + std::to_string(c.link) + " (" + std::string(auth::to_string(c.content)) + "), this is link " +
               std::to_string(id_.link) + " (" + std::string(auth::to_string(id_.content)) + ")";
      signer_.emplace(key_, id_.link, id_.content, c.session, auth::Counting::sequence);
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  }
  std::span<const std::uint8_t> frame(std::span<const std::uint8_t> message) override {
    signer_->sign(message, frame_);
    return frame_;
  }

 private:
  LinkKey key_;
  LinkIdentity id_;
  std::optional<auth::Signer> signer_;
  std::vector<std::uint8_t> frame_;
};

}  // namespace

std::unique_ptr<transport::ByteSink> open_signed_sink(const transport::Endpoint& e, const LinkKey& key, const std::string& stream,
                                                      transport::SinkOptions options) {
  const LinkIdentity id = link_identity(stream);
  if (carrier_of(e) != Carrier::connection) return std::make_unique<SigningSink>(transport::open_sink(e, options), key, stream);
  options.sessions = [key, id] { return std::make_unique<ChallengedSession>(key, id); };
  return transport::open_sink(e, options);
}

std::unique_ptr<transport::ByteSink> open_commands_sink(const std::string& url, const std::optional<LinkKey>& key) {
  transport::SinkOptions queue;
  queue.queue_bytes = 1 << 20;
  const transport::Endpoint e = transport::Endpoint::parse(url);
  return key ? open_signed_sink(e, *key, "commands", queue) : transport::open_sink(e, queue);
}

SigningSink::SigningSink(std::unique_ptr<transport::ByteSink> inner, const LinkKey& key, const std::string& stream)
    : inner_(std::move(inner)),
      signer_(key, link_identity(stream).link, link_identity(stream).content, auth::new_session_id(), auth::Counting::wall_clock_us) {}

void SigningSink::write(std::span<const std::uint8_t> bytes) {
  signer_.sign(bytes, frame_);
  inner_->write(frame_);
}

std::string rejection_fields(const std::string& p, const auth::VerifierCounters& c) {
  return " " + p + "_authenticated=" + std::to_string(c.accepted) + " " + p + "_bad_tag=" + std::to_string(c.bad_tag) + " " + p +
         "_replayed=" + std::to_string(c.replayed) + " " + p + "_wrong_link=" + std::to_string(c.wrong_link) + " " + p +
         "_wrong_version=" + std::to_string(c.wrong_version) + " " + p + "_malformed=" + std::to_string(c.malformed) + " " + p +
         "_unauthenticated=" + std::to_string(c.unauthenticated) + " " + p + "_wrong_session=" + std::to_string(c.wrong_session) + " " + p +
         "_stale=" + std::to_string(c.stale);
}

std::string unauthenticated_links_warning(const std::vector<std::string>& plain_inputs, bool commands_unsigned) {
  if (plain_inputs.empty() && !commands_unsigned) return "";
  std::string names;
  for (const auto& n : plain_inputs) names += (names.empty() ? "" : ", ") + n;
  std::string w = "authentication is off";
  if (!plain_inputs.empty()) w += " for " + names + ": frames from any host that reaches these links are decoded as the operator's";
  if (commands_unsigned)
    w += std::string(plain_inputs.empty() ? " for the commands" : "; for the commands too") + ": a client cannot tell them from forged ones";
  return w + " (--key FILE; docs/protocols.md, \"Authenticated links\")";
}

}  // namespace midhmi::online
