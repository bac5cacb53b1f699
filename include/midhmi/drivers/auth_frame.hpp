#pragma once
// The authenticated framing: one envelope for every link of midhmi (the
// armband stream, the MYO bridge, LP-BUS from a bridge, the JSON-lines
// commands), so that only holders of the link's key can send frames that
// are decoded, and a recorded frame can neither be replayed nor moved to
// another link (docs/protocols.md, "Authenticated links"). All fields
// little-endian:
//
//   offset size type    meaning
//   0      4    u8[4]   magic "MHAU" (0x4D 0x48 0x41 0x55)
//   4      1    u8      version, 1
//   5      1    u8      content: the protocol of the payload (Content)
//   6      2    u16     payload length n, 1 .. 65535
//   8      4    u32     link id: which link of the deployment this frame belongs to
//   12     8    u64     counter: +1 per frame of the link, never repeated under one key
//   20     n    u8[n]   payload: whole frames of the content's protocol (the
//                       device frame as it is, or one JSON line)
//   20+n   16   u8[16]  tag: HMAC-SHA-256(key, bytes 0 .. 19+n), its first 16 bytes
//
// The tag covers every byte before it, so the version, content, link id and
// counter cannot be changed without the key. It is truncated to 128 bits, as
// IPsec's HMAC-SHA-256-128 (RFC 4868): a forger's chance per attempt stays
// 2^-128, and a 400 Hz LP-BUS frame of 55 bytes carries 36 bytes of
// envelope instead of 52. No CRC: a corrupted frame fails the tag.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "midhmi/core/link_key.hpp"
#include "midhmi/drivers/hmac_sha256.hpp"

namespace midhmi::drivers::auth {

inline constexpr std::array<std::uint8_t, 4> kMagic{0x4D, 0x48, 0x41, 0x55};  // "MHAU"
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 20;
inline constexpr std::size_t kTagSize = 16;
inline constexpr std::size_t kOverhead = kHeaderSize + kTagSize;
inline constexpr std::size_t kMaxPayload = 65535;

/// The protocol of an authenticated frame's payload.
enum class Content : std::uint8_t { armband = 1, myo_bridge = 2, lpbus = 3, json_lines = 4 };
/// "armband", "myo-bridge", "lpbus", "json-lines"; "" for a value that is not a Content.
std::string_view to_string(Content content) noexcept;

/// The link ids of midhmi's own programs (serve, replay, the teleop
/// client). A deployment may number its links otherwise; sender and
/// receiver of a link must agree.
namespace links {
inline constexpr std::uint32_t emg = 1;
inline constexpr std::uint32_t hand_imu = 2;
inline constexpr std::uint32_t forearm_imu = 3;
inline constexpr std::uint32_t myo_bridge = 4;
inline constexpr std::uint32_t commands = 16;
}  // namespace links

struct Header {
  std::uint8_t version = kVersion;
  std::uint8_t content = 0;  ///< a Content, unchecked
  std::uint16_t payload_size = 0;
  std::uint32_t link = 0;
  std::uint64_t counter = 0;
};

/// The fields of a header's 20 bytes (the magic is not checked here).
Header read_header(std::span<const std::uint8_t, kHeaderSize> bytes) noexcept;

/// A counter start that keeps a restarted sender above what it sent
/// before: the wall clock in microseconds since 1970. Valid as long as the
/// sender sends fewer than a million frames per second on average and the
/// clock is not set back between two runs with the same key.
std::uint64_t clock_counter_start() noexcept;

/// The sending side of one link: frames with consecutive counters.
class Signer {
 public:
  Signer(const LinkKey& key, std::uint32_t link, Content content, std::uint64_t first_counter);

  /// One frame around `payload` (1 .. 65535 bytes), written into `frame`
  /// (resized; no allocation once it has held a frame this large). The
  /// counter moves on. ConfigError for an empty or oversized payload, or
  /// when the counter has reached 2^64 - 1.
  void sign(std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& frame);
  std::vector<std::uint8_t> sign(std::span<const std::uint8_t> payload);

  std::uint64_t next_counter() const noexcept { return counter_; }
  std::uint32_t link() const noexcept { return link_; }
  Content content() const noexcept { return content_; }

 private:
  HmacSha256 hmac_;
  std::uint32_t link_;
  Content content_;
  std::uint64_t counter_;
};

}  // namespace midhmi::drivers::auth
