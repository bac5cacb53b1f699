#include "midhmi/online/link_auth.hpp"

#include "midhmi/core/error.hpp"

namespace midhmi::online {

namespace auth = drivers::auth;

LinkIdentity link_identity(const std::string& stream) {
  if (stream == "emg") return {auth::links::emg, auth::Content::armband};
  if (stream == "hand") return {auth::links::hand_imu, auth::Content::lpbus};
  if (stream == "forearm") return {auth::links::forearm_imu, auth::Content::lpbus};
  if (stream == "commands") return {auth::links::commands, auth::Content::json_lines};
  throw ConfigError("no authenticated link for stream '" + stream + "'");
}

auth::Verifier make_verifier(const LinkKey& key, const std::string& stream, bool datagrams) {
  const LinkIdentity id = link_identity(stream);
  return auth::Verifier(key, auth::VerifierOptions{.link = id.link, .content = id.content, .replay_window = datagrams ? 64u : 1u});
}

SigningSink::SigningSink(std::unique_ptr<transport::ByteSink> inner, const LinkKey& key, const std::string& stream)
    : inner_(std::move(inner)),
      signer_(key, link_identity(stream).link, link_identity(stream).content, auth::clock_counter_start()) {}

void SigningSink::write(std::span<const std::uint8_t> bytes) {
  signer_.sign(bytes, frame_);
  inner_->write(frame_);
}

std::string rejection_fields(const std::string& p, const auth::VerifierCounters& c) {
  return " " + p + "_authenticated=" + std::to_string(c.accepted) + " " + p + "_bad_tag=" + std::to_string(c.bad_tag) + " " + p +
         "_replayed=" + std::to_string(c.replayed) + " " + p + "_wrong_link=" + std::to_string(c.wrong_link) + " " + p +
         "_wrong_version=" + std::to_string(c.wrong_version) + " " + p + "_malformed=" + std::to_string(c.malformed) + " " + p +
         "_unauthenticated=" + std::to_string(c.unauthenticated);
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
