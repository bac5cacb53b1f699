#pragma once
// HMAC-SHA-256 (RFC 2104, FIPS 180-4) with one fixed key, for the
// authenticated framing (auth_frame.hpp). The computation is libsodium's
// (crypto_auth_hmacsha256), never midhmi's own. The keyed state is computed
// once, at construction; each message then starts from a copy of it, so a
// tag costs two SHA-256 compressions less and allocates nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

namespace midhmi::drivers {

/// HMAC-SHA-256 with one fixed key (libsodium's), the keyed state computed once.
class HmacSha256 {
 public:
  static constexpr std::size_t kSize = 32;  ///< bytes of a tag
  using Tag = std::array<std::uint8_t, kSize>;  ///< a full tag

  /// A key of any length (RFC 2104: longer than 64 bytes, it is hashed first).
  explicit HmacSha256(std::span<const std::uint8_t> key);
  ~HmacSha256();  // wipes the keyed state
  /// Moves the keyed state; the moved-from object may only be destroyed or assigned.
  HmacSha256(HmacSha256&&) noexcept;
  /// Moves the keyed state; the moved-from object may only be destroyed or assigned.
  HmacSha256& operator=(HmacSha256&&) noexcept;

  /// Another key, in the state this object holds: no allocation (a
  /// receiver that meets a new session re-keys in place).
  void rekey(std::span<const std::uint8_t> key) noexcept;

  /// The HMAC of `message`.
  Tag mac(std::span<const std::uint8_t> message) const noexcept;
  /// True when `tag` (1..32 bytes) equals the first tag.size() bytes of
  /// mac(message); the comparison takes the same time wherever they differ.
  bool verify(std::span<const std::uint8_t> message, std::span<const std::uint8_t> tag) const noexcept;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace midhmi::drivers
