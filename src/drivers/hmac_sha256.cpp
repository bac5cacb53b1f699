// HMAC-SHA-256 by libsodium; the only file of midhmi that includes it.
#include "midhmi/drivers/hmac_sha256.hpp"

#include <sodium.h>

#include "midhmi/core/error.hpp"

namespace midhmi::drivers {

struct HmacSha256::State {
  crypto_auth_hmacsha256_state keyed;
};

HmacSha256::HmacSha256(std::span<const std::uint8_t> key) : state_(std::make_unique<State>()) {
  // sodium_init() is idempotent and thread-safe; HMAC-SHA-256 would work
  // without it, but the library documents it as required before any call.
  if (sodium_init() < 0) throw Error("HMAC-SHA-256: libsodium could not be initialised");
  crypto_auth_hmacsha256_init(&state_->keyed, key.data(), key.size());
}

void HmacSha256::rekey(std::span<const std::uint8_t> key) noexcept {
  sodium_memzero(&state_->keyed, sizeof state_->keyed);
  crypto_auth_hmacsha256_init(&state_->keyed, key.data(), key.size());
}

HmacSha256::~HmacSha256() {
  if (state_) sodium_memzero(&state_->keyed, sizeof state_->keyed);
}

HmacSha256::HmacSha256(HmacSha256&&) noexcept = default;
HmacSha256& HmacSha256::operator=(HmacSha256&& o) noexcept {
  if (this != &o) {
    if (state_) sodium_memzero(&state_->keyed, sizeof state_->keyed);
    state_ = std::move(o.state_);
  }
  return *this;
}

HmacSha256::Tag HmacSha256::mac(std::span<const std::uint8_t> message) const noexcept {
  crypto_auth_hmacsha256_state s = state_->keyed;
  crypto_auth_hmacsha256_update(&s, message.data(), message.size());
  Tag tag;
  crypto_auth_hmacsha256_final(&s, tag.data());
  sodium_memzero(&s, sizeof s);
  return tag;
}

bool HmacSha256::verify(std::span<const std::uint8_t> message, std::span<const std::uint8_t> tag) const noexcept {
  if (tag.empty() || tag.size() > kSize) return false;
  Tag full = mac(message);
  const bool same = sodium_memcmp(full.data(), tag.data(), tag.size()) == 0;
  sodium_memzero(full.data(), full.size());
  return same;
}

}  // namespace midhmi::drivers
