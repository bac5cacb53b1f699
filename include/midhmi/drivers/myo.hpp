#pragma once
// The Thalmic Myo armband's BLE payloads (Thalmic's public myohw.h):
//   EMG notification  16 bytes: two consecutive samples of 8 int8 channels
//                     (myohw_emg_data_t), 200 Hz per channel;
//   IMU notification  20 bytes: int16 quaternion w, x, y, z / 16384,
//                     accelerometer x, y, z / 2048 (g), gyroscope x, y, z
//                     / 16 (deg/s) (myohw_imu_data_t), 50 Hz;
//   set-mode command  5 bytes: 0x01, payload size 3, EMG mode, IMU mode,
//                     classifier mode (myohw_command_set_mode_t).
// Multi-byte values are little-endian (docs/protocols.md says why, against
// the header's comment). The EMG values are the armband's raw int8 counts:
// Thalmic publishes no scale to volts, so midhmi keeps them unscaled.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace midhmi::drivers::myo {

inline constexpr std::size_t kEmgPayloadSize = 16;  ///< bytes of an EMG notification
inline constexpr std::size_t kImuPayloadSize = 20;  ///< bytes of an IMU notification
inline constexpr std::size_t kSetModeSize = 5;  ///< bytes of the set-mode command
inline constexpr std::size_t kEmgChannels = 8;  ///< sEMG channels
inline constexpr double kEmgRateHz = 200.0;  ///< MYOHW_EMG_DEFAULT_STREAMING_RATE
inline constexpr double kImuRateHz = 50.0;   ///< MYOHW_DEFAULT_IMU_SAMPLE_RATE
inline constexpr double kOrientationScale = 16384.0;  ///< quaternion LSB per unit
inline constexpr double kAccelerometerScale = 2048.0;  ///< LSB per g
inline constexpr double kGyroscopeScale = 16.0;        ///< LSB per deg/s
inline constexpr double kGravity = 9.80665;  ///< m/s^2 per g
inline constexpr std::uint8_t kCommandSetMode = 0x01;  ///< the set-mode command's number

/// What the armband streams as sEMG (myohw_emg_mode_t).
enum class EmgMode : std::uint8_t { none = 0x00, send_emg = 0x02, send_emg_raw = 0x03 };
/// What the armband streams from its IMU (myohw_imu_mode_t).
enum class ImuMode : std::uint8_t { none = 0x00, send_data = 0x01, send_events = 0x02, send_all = 0x03, send_raw = 0x04 };
/// Whether the armband's gesture classifier runs (myohw_classifier_mode_t).
enum class ClassifierMode : std::uint8_t { disabled = 0x00, enabled = 0x01 };

/// One EMG notification: samples[0] then samples[1], 8 channels each.
struct EmgPayload {
  /// Raw int8 counts, unscaled (Thalmic publishes no scale to volts).
  std::array<std::array<std::int8_t, kEmgChannels>, 2> samples{};
  /// Equality of every sample.
  friend bool operator==(const EmgPayload&, const EmgPayload&) = default;
};

/// One IMU notification as sent.
struct ImuRaw {
  std::array<std::int16_t, 4> quaternion{};  ///< w, x, y, z
  std::array<std::int16_t, 3> acc{};  ///< x, y, z, LSB of 1/2048 g
  std::array<std::int16_t, 3> gyro{};  ///< x, y, z, LSB of 1/16 deg/s
  /// Equality of every value.
  friend bool operator==(const ImuRaw&, const ImuRaw&) = default;
};

/// One IMU notification in SI units.
struct ImuSample {
  std::array<double, 4> quaternion{};  ///< w, x, y, z, as sent (norm about 1, not renormalised)
  std::array<double, 3> acc{};         ///< m/s^2 (specific force, gravity included)
  std::array<double, 3> gyro{};        ///< rad/s
};

/// The set-mode command's three modes.
struct SetMode {
  EmgMode emg = EmgMode::none;  ///< sEMG streaming
  ImuMode imu = ImuMode::none;  ///< IMU streaming
  ClassifierMode classifier = ClassifierMode::disabled;  ///< the on-board classifier
  /// Equality of the three modes.
  friend bool operator==(const SetMode&, const SetMode&) = default;
};

/// InputError naming the size when the payload is not 16 bytes.
EmgPayload decode_emg(std::span<const std::uint8_t> payload);
/// The 16 bytes of `emg`.
std::array<std::uint8_t, kEmgPayloadSize> encode_emg(const EmgPayload& emg) noexcept;

/// InputError naming the size when the payload is not 20 bytes.
ImuRaw decode_imu_raw(std::span<const std::uint8_t> payload);
/// decode_imu_raw() then to_si().
ImuSample decode_imu(std::span<const std::uint8_t> payload);
/// SI units: quaternion / 16384, acc * 9.80665 / 2048 m/s^2, gyro / 16 deg/s in rad/s.
ImuSample to_si(const ImuRaw& raw) noexcept;
/// The nearest representable notification (rounded, saturated at the int16 range).
ImuRaw from_si(const ImuSample& sample) noexcept;
/// The 20 bytes of `raw`.
std::array<std::uint8_t, kImuPayloadSize> encode_imu(const ImuRaw& raw) noexcept;

/// The 5 bytes of `mode`.
std::array<std::uint8_t, kSetModeSize> encode_set_mode(const SetMode& mode) noexcept;
/// InputError for another size, command, payload size, or a mode value myohw.h does not define.
SetMode decode_set_mode(std::span<const std::uint8_t> bytes);

}  // namespace midhmi::drivers::myo
