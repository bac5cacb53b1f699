// The authenticated framing: header fields and the signing side.
#include "midhmi/drivers/auth_frame.hpp"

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
  h.counter = load_u64(b.data() + 12);
  return h;
}

std::uint64_t clock_counter_start() noexcept {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count();
  return us > 0 ? std::uint64_t(us) : 0;
}

Signer::Signer(const LinkKey& key, std::uint32_t link, Content content, std::uint64_t first_counter)
    : hmac_(key.bytes()), link_(link), content_(content), counter_(first_counter) {
  if (to_string(content).empty()) throw ConfigError("authenticated framing: unknown content " + std::to_string(int(content)));
}

void Signer::sign(std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& frame) {
  if (payload.empty() || payload.size() > kMaxPayload)
    throw ConfigError("authenticated framing: a payload has 1 to 65535 bytes, not " + std::to_string(payload.size()));
  if (counter_ == std::numeric_limits<std::uint64_t>::max())
    throw ConfigError("authenticated framing: the counter of link " + std::to_string(link_) + " is exhausted; use a new key");
  frame.resize(kOverhead + payload.size());
  std::uint8_t* p = frame.data();
  std::copy(kMagic.begin(), kMagic.end(), p);
  p[4] = kVersion;
  p[5] = static_cast<std::uint8_t>(content_);
  store_u16(p + 6, static_cast<std::uint16_t>(payload.size()));
  store_u32(p + 8, link_);
  store_u64(p + 12, counter_);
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
