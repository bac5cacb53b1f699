#pragma once
// The armband stream: midhmi's own framing for any sample stream (the
// armband publishes none). One frame carries a block of samples of one
// stream; all fields little-endian (docs/protocols.md, "Armband stream"):
//
//   offset size type    meaning
//   0      4    u8[4]   magic "MHAS" (0x4D 0x48 0x41 0x53)
//   4      1    u8      version, 1
//   5      1    u8      kind (StreamKind)
//   6      2    u16     stream id (one sequence counter per id)
//   8      4    u32     sequence number, +1 per frame of this stream id
//   12     8    u64     device time of the first sample, nanoseconds
//   20     4    u32     sample period, nanoseconds (0: a single sample or unknown)
//   24     2    u16     sample count S >= 1
//   26     2    u16     channel count C >= 1
//   28     1    u8      sample format (SampleFormat)
//   29     3    u8[3]   reserved, 0
//   32     4    f32     scale: physical units per LSB, finite and > 0
//   36     n    payload S x C values, sample-major, n = S * C * size(format)
//   36+n   4    u32     CRC-32C of bytes 0 .. 35+n
//
// Physical value = raw * scale (float32 values too, so scale 1 for them).
// Units per kind: emg microvolts; imu_* 10 channels acc x y z (m/s^2),
// gyro x y z (rad/s), quaternion w x y z; force newtons; mocap 7 channels
// position x y z (m), quaternion w x y z.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace midhmi::drivers::armband {

inline constexpr std::array<std::uint8_t, 4> kMagic{0x4D, 0x48, 0x41, 0x53};  ///< "MHAS", every frame's first bytes
inline constexpr std::uint8_t kVersion = 1;  ///< the format version this code reads and writes
inline constexpr std::size_t kHeaderSize = 36;  ///< bytes before the payload
inline constexpr std::size_t kOverhead = kHeaderSize + 4;  ///< header and CRC

/// What a frame's samples are; fixes the units (the top of this file).
enum class StreamKind : std::uint8_t { emg = 1, hand_imu = 2, forearm_imu = 3, force = 4, mocap = 5, other = 255 };
/// How each value is stored in the payload.
enum class SampleFormat : std::uint8_t { int16 = 1, int24 = 2, float32 = 3 };

/// "emg", "hand_imu", ...; "" for a value that is not a StreamKind.
std::string_view to_string(StreamKind kind) noexcept;
/// Bytes per value: 2, 3, 4; 0 for a value that is not a SampleFormat.
std::size_t value_size(SampleFormat format) noexcept;

/// A frame header's fields (the table at the top of this file).
struct Header {
  StreamKind kind = StreamKind::emg;  ///< what the samples are
  std::uint16_t stream_id = 0;  ///< one sequence counter per id
  std::uint32_t sequence = 0;  ///< +1 per frame of this stream id
  std::uint64_t device_time_ns = 0;  ///< device time of the first sample, ns
  std::uint32_t sample_period_ns = 0;  ///< ns between samples; 0: a single sample or unknown
  std::uint16_t samples = 1;  ///< S >= 1
  std::uint16_t channels = 1;  ///< C >= 1
  SampleFormat format = SampleFormat::float32;  ///< how the payload stores the values
  float scale = 1.0f;  ///< physical units per LSB, finite and > 0

  /// Bytes: S x C x value size.
  std::size_t payload_size() const noexcept { return std::size_t{samples} * channels * value_size(format); }
};

/// A header's 36 bytes, checked: nullopt for a wrong magic or version, an
/// unknown kind or format, a zero count, non-zero reserved bytes, a scale
/// that is not finite and positive, or a payload over `max_payload`.
std::optional<Header> parse_header(std::span<const std::uint8_t> bytes, std::size_t max_payload) noexcept;

/// One frame; ConfigError when the header is invalid or the payload size is not header.payload_size().
std::vector<std::uint8_t> encode_frame(const Header& header, std::span<const std::uint8_t> payload);

/// Physical values (S x C, sample-major) as a payload of `format`:
/// raw = round(value / scale). ConfigError naming the value when it does
/// not fit the format's range (or is not finite).
std::vector<std::uint8_t> pack_values(SampleFormat format, float scale, std::span<const double> values);

/// A good frame: its header and payload.
struct FrameView {
  Header header;  ///< the frame's checked header
  std::span<const std::uint8_t> payload;  ///< S x C values, sample-major, valid as long as the frame's bytes

  /// Physical value of one sample and channel (raw * scale).
  double value(std::size_t sample, std::size_t channel) const noexcept;
  /// Device time of a sample in seconds: (device_time_ns + sample * period) / 1e9.
  double time_s(std::size_t sample) const noexcept;
};

/// The view of a frame that passed the decoder's checks.
FrameView view(std::span<const std::uint8_t> frame) noexcept;

}  // namespace midhmi::drivers::armband
