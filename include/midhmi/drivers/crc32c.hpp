#pragma once
// CRC-32C (Castagnoli): reflected polynomial 0x82F63B78, initial value and
// final XOR 0xFFFFFFFF, the CRC of iSCSI, ext4 and SCTP. Its check value
// (the CRC of the nine ASCII bytes "123456789") is 0xE3069283. Chosen for
// the armband stream and the MYO bridge because it detects every burst
// error up to 32 bits and more bit-flip patterns than CRC-32 at the frame
// sizes used here. Table-driven, one byte per step.
#include <cstdint>
#include <span>

namespace midhmi::drivers {

/// The CRC-32C of `bytes`.
std::uint32_t crc32c(std::span<const std::uint8_t> bytes) noexcept;

/// Incremental form: start from kCrc32cInit, feed pieces with
/// crc32c_update, finish with crc32c_final. Equal to crc32c() of the
/// concatenation.
inline constexpr std::uint32_t kCrc32cInit = 0xFFFFFFFFu;
/// Feeds `bytes` into an incremental CRC state (kCrc32cInit to start).
std::uint32_t crc32c_update(std::uint32_t state, std::span<const std::uint8_t> bytes) noexcept;
/// The CRC of an incremental state.
inline constexpr std::uint32_t crc32c_final(std::uint32_t state) noexcept { return state ^ 0xFFFFFFFFu; }

}  // namespace midhmi::drivers
