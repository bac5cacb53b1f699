#pragma once
// The authenticated framing: one envelope for every link of midhmi (the
// armband stream, the MYO bridge, LP-BUS from a bridge, the JSON-lines
// commands), so that only holders of the link's key can send frames that
// are decoded, and a recorded frame can neither be replayed, nor moved to
// another link, nor played into another session (docs/protocols.md,
// "Authenticated links" and "Sessions"). All fields little-endian:
//
//   offset size type    meaning
//   0      4    u8[4]   magic "MHAU" (0x4D 0x48 0x41 0x55)
//   4      1    u8      version, 2
//   5      1    u8      content: the protocol of the payload (Content)
//   6      2    u16     payload length n, 1 .. 65535
//   8      4    u32     link id: which link of the deployment this frame belongs to
//   12     8    u64     session id: whose session key signed the frame (never 0)
//   20     8    u64     counter: rising within a session
//   28     n    u8[n]   payload: whole frames of the content's protocol (the
//                       device frame as it is, or one JSON line)
//   28+n   16   u8[16]  tag: HMAC-SHA-256(session key, bytes 0 .. 27+n), its first 16 bytes
//
// The session key is crypto_kdf_derive_from_key(32, session id, "mdlinkv2",
// the link's pre-shared key) (session_key()): a frame verifies under its own
// session only. Over TCP the receiver chooses the session id afresh for each
// connection and sends it first (Challenge), so traffic recorded in one
// session is refused in every later one; a sender that cannot hear its
// receiver (UDP, a file) announces a random session id of its own and counts
// in microseconds of the wall clock, which the receiver can hold against its
// own clock.
//
// The tag covers every byte before it, so the version, content, link id,
// session and counter cannot be changed without the key. It is truncated to
// 128 bits, as IPsec's HMAC-SHA-256-128 (RFC 4868): a forger's chance per
// attempt stays 2^-128. No CRC: a corrupted frame fails the tag.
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

inline constexpr std::array<std::uint8_t, 4> kMagic{0x4D, 0x48, 0x41, 0x55};  ///< "MHAU", every frame's first bytes
inline constexpr std::uint8_t kVersion = 2;  ///< the format version this code reads and writes
/// The version before sessions (a 20-byte header without the session id): refused, and said so.
inline constexpr std::uint8_t kVersionWithoutSessions = 1;
inline constexpr std::size_t kHeaderSize = 28;  ///< bytes before the payload
inline constexpr std::size_t kHeaderSizeWithoutSessions = 20;  ///< bytes before the payload in version 1
inline constexpr std::size_t kTagSize = 16;  ///< bytes of the truncated HMAC-SHA-256 tag
inline constexpr std::size_t kOverhead = kHeaderSize + kTagSize;  ///< header and tag
inline constexpr std::size_t kMaxPayload = 65535;  ///< bytes, the u16 length field's largest value

/// The protocol of an authenticated frame's payload.
enum class Content : std::uint8_t { armband = 1, myo_bridge = 2, lpbus = 3, json_lines = 4 };
/// "armband", "myo-bridge", "lpbus", "json-lines"; "" for a value that is not a Content.
std::string_view to_string(Content content) noexcept;

/// The link ids of midhmi's own programs (serve, replay, the teleop
/// client). A deployment may number its links otherwise; sender and
/// receiver of a link must agree.
namespace links {
inline constexpr std::uint32_t emg = 1;  ///< the armband stream of `midhmi serve`
inline constexpr std::uint32_t hand_imu = 2;  ///< the hand IMU's LP-BUS
inline constexpr std::uint32_t forearm_imu = 3;  ///< the forearm IMU's LP-BUS
inline constexpr std::uint32_t myo_bridge = 4;  ///< the MYO bridge
inline constexpr std::uint32_t commands = 16;  ///< the JSON-lines command stream
}  // namespace links

/// An authenticated frame's header fields (the table at the top of this file).
struct Header {
  std::uint8_t version = kVersion;  ///< 1 for this code
  std::uint8_t content = 0;  ///< a Content, unchecked
  std::uint16_t payload_size = 0;  ///< bytes, 1 .. 65535
  std::uint32_t link = 0;  ///< the link the frame belongs to
  std::uint64_t session = 0;  ///< the session whose key signed the frame
  std::uint64_t counter = 0;  ///< rising within the session
};

/// The fields of a header's 20 bytes (the magic is not checked here).
Header read_header(std::span<const std::uint8_t, kHeaderSize> bytes) noexcept;

/// The wall clock in microseconds since 1970 (0 before 1970): the counter
/// of a sender that announces its own session.
std::uint64_t wall_clock_us() noexcept;

/// A new session id: 64 bits from the kernel's random number generator, never 0.
std::uint64_t new_session_id();

/// The key of session `session` of a link with pre-shared key `key`:
/// libsodium's crypto_kdf_derive_from_key(32, session, "mdlinkv2", key).
LinkKey session_key(const LinkKey& key, std::uint64_t session);

/// What a TCP receiver sends first on every connection, before the sender
/// may send a frame: the session the sender must sign in (docs/protocols.md,
/// "Sessions"). Not authenticated, and needing no tag: a forged challenge
/// only makes the sender sign in a session its receiver refuses.
///   0  4  u8[4]  magic "MHSC"      4  1  u8  version, 2      5  1  u8  content
///   6  2  u16    0                 8  4  u32 link id        12  8  u64 session id
struct Challenge {
  static constexpr std::array<std::uint8_t, 4> kMagic{0x4D, 0x48, 0x53, 0x43};  ///< "MHSC"
  static constexpr std::size_t kSize = 20;  ///< bytes on the wire
  std::uint32_t link = 0;  ///< the link the receiver takes
  Content content = Content::armband;  ///< the payload protocol the receiver takes
  std::uint64_t session = 0;  ///< the session id, never 0

  std::array<std::uint8_t, kSize> encode() const noexcept;  ///< the 20 bytes
  /// The challenge in `bytes` (exactly kSize of them); InputError naming the
  /// byte offset and what is wrong (the magic, the version, a reserved byte,
  /// an unknown content, a session id of 0).
  static Challenge decode(std::span<const std::uint8_t> bytes);
};

/// How a sender counts: from 0 within a session its receiver chose, or in
/// microseconds of the wall clock (at least +1 per frame) in a session it
/// announces itself, so that its receiver can tell fresh frames from old.
enum class Counting : std::uint8_t { sequence, wall_clock_us };

/// The sending side of one link in one session: frames with rising counters.
class Signer {
 public:
  /// Frames of link `link` carrying `content` in session `session`, signed
  /// with that session's key (session_key(key, session)). ConfigError for a
  /// session id of 0 or an unknown content. The first frame's counter is
  /// `first_counter` (with wall-clock counting: at least the clock).
  Signer(const LinkKey& key, std::uint32_t link, Content content, std::uint64_t session, Counting counting,
         std::uint64_t first_counter = 0);

  /// One frame around `payload` (1 .. 65535 bytes), written into `frame`
  /// (resized; no allocation once it has held a frame this large). The
  /// counter moves on. ConfigError for an empty or oversized payload, or
  /// when the counter has reached 2^64 - 1.
  void sign(std::span<const std::uint8_t> payload, std::vector<std::uint8_t>& frame);
  /// As sign(payload, frame), into a new vector.
  std::vector<std::uint8_t> sign(std::span<const std::uint8_t> payload);

  /// The counter of the next frame (with wall-clock counting: at least this).
  std::uint64_t next_counter() const noexcept { return counter_; }
  std::uint32_t link() const noexcept { return link_; }  ///< as constructed
  Content content() const noexcept { return content_; }  ///< as constructed
  std::uint64_t session() const noexcept { return session_; }  ///< as constructed

 private:
  HmacSha256 hmac_;
  std::uint32_t link_;
  Content content_;
  std::uint64_t session_;
  Counting counting_;
  std::uint64_t counter_ = 0;
};

}  // namespace midhmi::drivers::auth
