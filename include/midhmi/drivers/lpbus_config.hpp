#pragma once
// LP-BUS, the protocol of LP-Research's LPMS-B2 IMU: the command numbers,
// the configuration register and the layout of data frames. Everything the
// sensor defines about a data frame's payload is in the one table kFields
// (order, register bit, 16-bit divisor, unit conversion), so that the
// decoder, the encoder, the CSV columns and docs/protocols.md agree.
//
// Sources: LP-Research's LPMS-B2 library (LpmsB2.java: register bits,
// payload order, 16-bit divisors, 2.5 ms timestamp ticks, command numbers)
// and OpenZen (the same bits and divisors for the LPMS2 series). What they
// leave open, midhmi assumes here and says so in docs/protocols.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace midhmi::drivers::lpbus {

/// Command numbers of the LPMS2 series (LPMS-B2), the ones midhmi uses.
enum class Command : std::uint16_t {
  reply_ack = 0,
  reply_nack = 1,
  get_config = 4,  ///< reply payload: the configuration register, uint32
  goto_command_mode = 6,
  goto_stream_mode = 7,
  get_sensor_data = 9,  ///< a data frame (streamed, or the reply to a request)
  set_transmit_data = 10,
  set_stream_frequency = 11,
  set_data_mode = 75,  ///< SET_LPBUS_DATA_MODE: 0 float32, 1 int16
};

/// The outputs a data frame can carry, in payload order.
enum class Field : std::uint8_t {
  gyro,
  acc,
  mag,
  angular_velocity,
  quaternion,
  euler,
  linear_acc,
  pressure,
  altitude,
  temperature,
  heave,
};
inline constexpr std::size_t kFieldCount = 11;  ///< the Field values

/// One field's place in the register and the payload, its scaling and its names.
struct FieldInfo {
  Field field;  ///< which field
  std::string_view name;  ///< its name in messages and options
  unsigned bit;             ///< its enable bit in the configuration register
  unsigned components;      ///< values per frame
  double int16_divisor;     ///< 16-bit mode: sensor value = int16 / divisor
  double to_si;             ///< SI value = sensor value * to_si
  std::string_view unit;    ///< of the SI value
  std::array<std::string_view, 4> columns;  ///< CSV column names
};

inline constexpr double kGravity = 9.80665;  ///< m/s^2 per g

/// The LPMS2 fields, indexed by Field. Sensor units: gyroscope and angular
/// velocity rad/s, accelerations g, magnetometer uT, Euler angles rad,
/// pressure kPa (an assumption), altitude m, temperature degC, heave m.
inline constexpr std::array<FieldInfo, kFieldCount> kFields{{
    {Field::gyro, "gyro", 12, 3, 1000.0, 1.0, "rad/s", {"gyro_x", "gyro_y", "gyro_z", ""}},
    {Field::acc, "acc", 11, 3, 1000.0, kGravity, "m/s^2", {"acc_x", "acc_y", "acc_z", ""}},
    {Field::mag, "mag", 10, 3, 100.0, 1.0, "uT", {"mag_x", "mag_y", "mag_z", ""}},
    {Field::angular_velocity, "angular_velocity", 16, 3, 1000.0, 1.0, "rad/s", {"angvel_x", "angvel_y", "angvel_z", ""}},
    {Field::quaternion, "quaternion", 18, 4, 10000.0, 1.0, "", {"qw", "qx", "qy", "qz"}},
    {Field::euler, "euler", 17, 3, 10000.0, 1.0, "rad", {"euler_x", "euler_y", "euler_z", ""}},
    {Field::linear_acc, "linear_acc", 21, 3, 1000.0, kGravity, "m/s^2", {"lin_acc_x", "lin_acc_y", "lin_acc_z", ""}},
    {Field::pressure, "pressure", 9, 1, 100.0, 1000.0, "Pa", {"pressure", "", "", ""}},
    {Field::altitude, "altitude", 19, 1, 10.0, 1.0, "m", {"altitude", "", "", ""}},
    {Field::temperature, "temperature", 13, 1, 100.0, 1.0, "degC", {"temperature", "", "", ""}},
    {Field::heave, "heave", 14, 1, 1000.0, 1.0, "m", {"heave", "", "", ""}},
}};

/// The FieldInfo of `f`.
constexpr const FieldInfo& info(Field f) noexcept { return kFields[static_cast<std::size_t>(f)]; }

/// Offset of a field's first value in Sample::values (payload order).
constexpr std::size_t value_offset(Field f) noexcept {
  std::size_t offset = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(f); ++i) offset += kFields[i].components;
  return offset;
}
/// Values of a data frame with every field enabled.
inline constexpr std::size_t kValueCount = value_offset(Field::heave) + 1;

inline constexpr unsigned kSixteenBitBit = 22;          ///< LPMS_LPBUS_DATA_MODE_16BIT_ENABLED
inline constexpr std::uint32_t kFrequencyMask = 0x7;    ///< bits 0-2: stream frequency code
/// The stream frequencies, indexed by their code in the register (7 is unused).
inline constexpr std::array<std::uint32_t, 7> kStreamFrequencies{5, 10, 25, 50, 100, 200, 400};
inline constexpr double kTickSeconds = 0.0025;  ///< the timestamp counts 2.5 ms ticks (400 Hz)
inline constexpr std::uint32_t kTicksPerSecond = 400;  ///< timestamp ticks per second

/// The sensor's configuration register, as GET_CONFIG reports it: which
/// fields a data frame carries, 16-bit or float32 values, and the stream
/// frequency. Only the bits listed in kFields, kSixteenBitBit and
/// kFrequencyMask matter to a data frame; other bits are kept as they are.
class Config {
 public:
  Config() = default;
  /// The register as GET_CONFIG reports it.
  explicit constexpr Config(std::uint32_t register_value) noexcept : bits_(register_value) {}
  /// A register from its parts; ConfigError for a frequency not in kStreamFrequencies.
  static Config make(std::initializer_list<Field> fields, std::uint32_t stream_hz, bool sixteen_bit);
  /// "0x00441000", "441000" (hex, optional 0x); ConfigError naming the text otherwise.
  static Config parse(std::string_view hex);

  constexpr std::uint32_t register_value() const noexcept { return bits_; }  ///< the raw register
  constexpr bool has(Field f) const noexcept { return (bits_ >> info(f).bit) & 1u; }  ///< data frames carry field `f`
  /// Values are int16 (scaled) rather than float32.
  constexpr bool sixteen_bit() const noexcept { return (bits_ >> kSixteenBitBit) & 1u; }
  /// The stream frequency; nullopt for the unused code 7.
  std::optional<std::uint32_t> stream_hz() const noexcept;
  /// The field-enable bits alone: what SET_TRANSMIT_DATA takes.
  std::uint32_t output_bits() const noexcept;
  /// Bytes of a data frame's payload: the 4-byte timestamp and 2 or 4 bytes per value.
  std::size_t data_payload_size() const noexcept;
  /// "gyro, quaternion; float32; 100 Hz", for messages.
  std::string describe() const;

  /// Equality of the whole register.
  friend constexpr bool operator==(Config, Config) = default;

 private:
  std::uint32_t bits_ = 0;
};

}  // namespace midhmi::drivers::lpbus
