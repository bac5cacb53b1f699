#pragma once
// The MYO bridge framing: BLE stays out of midhmi; a small program beside
// the armband's BLE link forwards each notification in one frame over UDP
// (one or more frames per datagram) or TCP (a byte stream). Layout, all
// little-endian (docs/protocols.md, "MYO bridge"):
//
//   offset size type    meaning
//   0      4    u8[4]   magic "MYOB" (0x4D 0x59 0x4F 0x42)
//   4      1    u8      version, 1
//   5      1    u8      kind: 1 EMG notification, 2 IMU notification
//   6      2    u16     payload length: 16 for EMG, 20 for IMU
//   8      4    u32     sequence number, per kind, +1 per forwarded notification
//   12     8    u64     host time in microseconds when the notification arrived
//   20     n    u8[n]   the notification's bytes as received
//   20+n   4    u32     CRC-32C of bytes 0 .. 19+n
//
// BridgeParser resynchronises like the LP-BUS parser (frame_sync.hpp) and
// counts lost notifications from sequence gaps.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "midhmi/drivers/frame_sync.hpp"
#include "midhmi/drivers/myo.hpp"

namespace midhmi::drivers::myo {

inline constexpr std::array<std::uint8_t, 4> kBridgeMagic{0x4D, 0x59, 0x4F, 0x42};  // "MYOB"
inline constexpr std::uint8_t kBridgeVersion = 1;
inline constexpr std::size_t kBridgeHeaderSize = 20;
inline constexpr std::size_t kBridgeOverhead = kBridgeHeaderSize + 4;

enum class BridgeKind : std::uint8_t { emg = 1, imu = 2 };

/// The payload size of a kind: 16 (EMG) or 20 (IMU).
constexpr std::size_t payload_size(BridgeKind kind) noexcept {
  return kind == BridgeKind::emg ? kEmgPayloadSize : kImuPayloadSize;
}

struct BridgeFrame {
  BridgeKind kind = BridgeKind::emg;
  std::uint32_t sequence = 0;
  std::uint64_t host_time_us = 0;
  std::span<const std::uint8_t> payload;  ///< valid during the callback only
};

/// One frame; ConfigError when the payload size does not match the kind.
std::vector<std::uint8_t> encode_bridge_frame(BridgeKind kind, std::uint32_t sequence, std::uint64_t host_time_us,
                                              std::span<const std::uint8_t> payload);

struct BridgeCounters : FrameCounters {
  std::uint64_t emg_lost = 0;      ///< from EMG sequence gaps
  std::uint64_t imu_lost = 0;      ///< from IMU sequence gaps
  std::uint64_t out_of_order = 0;  ///< a sequence number not after the previous one of its kind (still delivered)
};

/// The streaming bridge parser. No allocation after construction.
class BridgeParser {
 public:
  class Sink {
   public:
    virtual ~Sink() = default;
    virtual void on_emg(const BridgeFrame&, const EmgPayload&) {}
    virtual void on_imu(const BridgeFrame&, const ImuSample&) {}
  };

  BridgeParser();
  void feed(std::span<const std::uint8_t> bytes, Sink& sink);
  void finish(Sink& sink);
  BridgeCounters counters() const noexcept;

  /// The frame format for FrameSync: what the parser resynchronises on. Public
  /// so that a layer above can recognise these frames too (auth::Verifier counts
  /// plain frames arriving where only authenticated ones belong).
  struct Framing {
    std::span<const std::uint8_t> magic() const noexcept { return kBridgeMagic; }
    std::size_t header_size() const noexcept { return kBridgeHeaderSize; }
    std::size_t max_frame_size() const noexcept { return kBridgeOverhead + kImuPayloadSize; }
    std::size_t frame_size(std::span<const std::uint8_t> header) const noexcept;
    bool frame_valid(std::span<const std::uint8_t> frame) const noexcept;
  };

 private:
  struct Sequence {
    bool started = false;
    std::uint32_t last = 0;
  };

  void on_frame(std::span<const std::uint8_t> bytes, Sink& sink);
  void track(Sequence& s, std::uint32_t sequence, std::uint64_t& lost) noexcept;

  FrameSync<Framing> sync_;
  BridgeCounters counters_;
  Sequence emg_, imu_;
};

}  // namespace midhmi::drivers::myo
