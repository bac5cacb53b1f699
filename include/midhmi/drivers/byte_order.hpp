#pragma once
// Little-endian loads and stores on byte spans. Every wire format of
// midhmi/drivers is little-endian; these helpers assemble values byte by
// byte, so they are right on any host and never read unaligned memory.
#include <bit>
#include <cstddef>
#include <cstdint>

namespace midhmi::drivers {

/// Little-endian loads from `p` (any alignment).
///@{
inline std::uint16_t load_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t load_u32(const std::uint8_t* p) noexcept {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[3]} << 24);
}
inline std::uint64_t load_u64(const std::uint8_t* p) noexcept {
  return std::uint64_t{load_u32(p)} | (std::uint64_t{load_u32(p + 4)} << 32);
}
inline std::int16_t load_i16(const std::uint8_t* p) noexcept { return static_cast<std::int16_t>(load_u16(p)); }
/// A 24-bit two's-complement integer, sign-extended.
inline std::int32_t load_i24(const std::uint8_t* p) noexcept {
  const std::uint32_t u = std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16);
  return static_cast<std::int32_t>(u ^ 0x800000u) - 0x800000;
}
inline float load_f32(const std::uint8_t* p) noexcept { return std::bit_cast<float>(load_u32(p)); }
///@}

/// Little-endian stores to `p` (any alignment).
///@{
inline void store_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void store_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void store_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void store_i16(std::uint8_t* p, std::int16_t v) noexcept { store_u16(p, static_cast<std::uint16_t>(v)); }
/// The low 24 bits of `v` (callers keep it within [-2^23, 2^23)).
inline void store_i24(std::uint8_t* p, std::int32_t v) noexcept {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 3; ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}
inline void store_f32(std::uint8_t* p, float v) noexcept { store_u32(p, std::bit_cast<std::uint32_t>(v)); }
///@}

}  // namespace midhmi::drivers
