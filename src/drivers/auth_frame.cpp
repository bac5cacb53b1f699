// The authenticated framing: header fields, sessions and the signing side.
#include "midhmi/drivers/auth_frame.hpp"

#include <sodium.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/byte_order.hpp"

namespace midhmi::drivers::auth {

std::string_view to_string(Content content) noexcept {
  switch (content) {
    case Content::armband: return "armband";
    case Content::myo_bridge: return "myo-bridge";
    case Content::lpbus: return "lpbus";
    case Content::json_lines: return "json-lines";
  }
  return "";
}

Header read_header(std::span<const std::uint8_t, kHeaderSize> b) noexcept {
  Header h;
  h.version = b[4];
  h.content = b[5];
  h.payload_size = load_u16(b.data() + 6);
  h.link = load_u32(b.data() + 8);
  h.session = load_u64(b.data() + 12);
  h.counter = load_u64(b.data() + 20);
  return h;
}

std::uint64_t wall_clock_us() noexcept {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count();
  return us > 0 ? std::uint64_t(us) : 0;
}

std::uint64_t new_session_id() {
  if (sodium_init() < 0) throw Error("authenticated framing: libsodium could not be initialised");
  std::uint64_t id = 0;
  while (id == 0) randombytes_buf(&id, sizeof id);
  return id;
}

LinkKey session_key(const LinkKey& key, std::uint64_t session) { return key.derive(session, "mdlinkv2"); }

std::array<std::uint8_t, Challenge::kSize> Challenge::encode() const noexcept {
  std::array<std::uint8_t, kSize> b{};
  std::copy(kMagic.begin(), kMagic.end(), b.begin());
  b[4] = kVersion;
  b[5] = static_cast<std::uint8_t>(content);
  store_u32(b.data() + 8, link);
  store_u64(b.data() + 12, session);
  return b;
}

Challenge Challenge::decode(std::span<const std::uint8_t> b) {
  const auto fail = [](std::size_t offset, const std::string& what) {
    throw InputError("session challenge, byte " + std::to_string(offset) + ": " + what);
  };
  if (b.size() != kSize) fail(0, std::to_string(b.size()) + " bytes; a challenge has " + std::to_string(kSize));
  for (std::size_t i = 0; i < kMagic.size(); ++i)
    if (b[i] != kMagic[i]) fail(i, "not the magic \"MHSC\" (the receiver does not speak sessions)");
  if (b[4] != kVersion) fail(4, "version " + std::to_string(b[4]) + "; this sender speaks " + std::to_string(kVersion));
  if (to_string(Content(b[5])).empty()) fail(5, "unknown content " + std::to_string(b[5]));
  for (std::size_t i = 6; i < 8; ++i)
    if (b[i] != 0) fail(i, "a reserved byte that is not 0");
  Challenge c;
  c.content = Content(b[5]);
  c.link = load_u32(b.data() + 8);
  c.session = load_u64(b.data() + 12);
  if (c.session == 0) fail(12, "session id 0");
  return c;
}

Signer::Signer(const LinkKey& key, std::uint32_t link, Content content, std::uint64_t session, Counting counting,
               std::uint64_t first_counter)
    : hmac_(session_key(key, session).bytes()), link_(link), content_(content), session_(session), counting_(counting), counter_(first_counter) {
  if (to_string(content).empty()) throw ConfigError("authenticated framing: unknown content " + std::to_string(int(content)));
  if (session == 0) throw ConfigError("authenticated framing: session id 0");
}

void Signer::sign(std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& frame) {
  if (payload.empty() || payload.size() > kMaxPayload)
    throw ConfigError("authenticated framing: a payload has 1 to 65535 bytes, not " + std::to_string(payload.size()));
  if (counter_ == std::numeric_limits<std::uint64_t>::max())
    throw ConfigError("authenticated framing: the counter of link " + std::to_string(link_) + " is exhausted; begin a new session");
  if (counting_ == Counting::wall_clock_us) counter_ = std::max(counter_, wall_clock_us());
  frame.resize(kOverhead + payload.size());
  std::uint8_t* p = frame.data();
  std::copy(kMagic.begin(), kMagic.end(), p);
  p[4] = kVersion;
  p[5] = static_cast<std::uint8_t>(content_);
  store_u16(p + 6, static_cast<std::uint16_t>(payload.size()));
  store_u32(p + 8, link_);
  store_u64(p + 12, session_);
  store_u64(p + 20, counter_);
  std::copy(payload.begin(), payload.end(), p + kHeaderSize);
  const std::size_t body = kHeaderSize + payload.size();
  const HmacSha256::Tag tag = hmac_.mac(std::span<const std::uint8_t>(p, body));
  std::copy_n(tag.begin(), kTagSize, p + body);
  ++counter_;
}

std::vector<std::uint8_t> Signer::sign(std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> frame;
  sign(payload, frame);
  return frame;
}

}  // namespace midhmi::drivers::auth
