#include "midhmi/online/command_reader.hpp"

#include "midhmi/online/link_auth.hpp"
#include "midhmi/transport/endpoint.hpp"

namespace midhmi::online {

CommandReader::CommandReader(const std::string& url, std::optional<LinkKey> key)
    : url_(url), source_(transport::open_source(transport::Endpoint::parse(url))), buffer_(1 << 14) {
  if (key) verifier_ = std::make_unique<drivers::auth::Verifier>(make_verifier(*key, "commands", carrier_of(transport::Endpoint::parse(url))));
}

// A new TCP connection with a key: its session's challenge goes to serve
// first, and serve sends this connection nothing before it.
void CommandReader::greet() {
  if (!verifier_ || !verifier_->challenged()) return;
  if (!source_->connected() || source_->reconnects() == greeted_connection_) return;
  greeted_connection_ = source_->reconnects();
  pending_.clear();
  source_->reply(verifier_->begin_session());
}

CommandReader::~CommandReader() = default;
CommandReader::CommandReader(CommandReader&&) noexcept = default;
CommandReader& CommandReader::operator=(CommandReader&&) noexcept = default;

bool CommandReader::read(std::chrono::milliseconds timeout, const std::function<void(std::string_view)>& line) {
  greet();
  const std::size_t n = source_->read(buffer_, timeout);
  greet();  // a connection the read made
  const std::span<const std::uint8_t> bytes(buffer_.data(), n);
  const auto take = [&](const drivers::auth::VerifiedFrame& f) {
    pending_.append(reinterpret_cast<const char*>(f.payload.data()), f.payload.size());
  };
  if (!verifier_) pending_.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  else if (source_->datagrams()) verifier_->feed_datagram(bytes, take);
  else verifier_->feed(bytes, take);
  std::size_t from = 0, end;
  while ((end = pending_.find('\n', from)) != std::string::npos) {
    line(std::string_view(pending_).substr(from, end - from));
    from = end + 1;
  }
  pending_.erase(0, from);
  if (was_connected_ && !source_->connected()) {  // a new connection starts at a frame boundary
    if (verifier_ && !source_->datagrams()) verifier_->finish(take);
    pending_.clear();
    greeted_connection_ = -1;
  }
  was_connected_ = source_->connected();
  return !source_->finished();
}

bool CommandReader::connected() const noexcept {
  if (!source_->connected()) return false;
  const bool challenged = verifier_ && verifier_->challenged();
  return !challenged || greeted_connection_ == source_->reconnects();
}

drivers::auth::VerifierCounters CommandReader::auth_counters() const {
  return verifier_ ? verifier_->counters() : drivers::auth::VerifierCounters{};
}

}  // namespace midhmi::online
