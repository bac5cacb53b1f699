// LP-BUS frames, commands, the configuration register and data payloads,
// byte-exact both ways against vectors written by hand from the protocol
// description (docs/protocols.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/lpbus.hpp"
#include "stream_helpers.hpp"
#include "thrown_message.hpp"

namespace midhmi::drivers {
namespace {

using lpbus::Config;
using lpbus::Field;
using test::Bytes;
using test::hex;

TEST(LpbusCommands, ByteExact) {
  // start, id 1, command, length 0, checksum 1 + command + 0, CR LF
  EXPECT_EQ(lpbus::goto_command_mode(), hex("3A 01 00 06 00 00 00 07 00 0D 0A"));
  EXPECT_EQ(lpbus::goto_stream_mode(), hex("3A 01 00 07 00 00 00 08 00 0D 0A"));
  // gyro (bit 12) and quaternion (bit 18): 0x00041000; checksum 1 + 10 + 4 + 0x10 + 0x04 = 0x23
  EXPECT_EQ(lpbus::set_transmit_data(0x00041000), hex("3A 01 00 0A 00 04 00 00 10 04 00 23 00 0D 0A"));
  // 100 Hz; checksum 1 + 11 + 4 + 100 = 0x74
  EXPECT_EQ(lpbus::set_stream_frequency(100), hex("3A 01 00 0B 00 04 00 64 00 00 00 74 00 0D 0A"));
  // 16-bit mode is 1; checksum 1 + 75 + 4 + 1 = 0x51
  EXPECT_EQ(lpbus::set_data_mode(true), hex("3A 01 00 4B 00 04 00 01 00 00 00 51 00 0D 0A"));
  EXPECT_EQ(lpbus::set_data_mode(false), hex("3A 01 00 4B 00 04 00 00 00 00 00 50 00 0D 0A"));
  // 400 Hz to sensor 7: checksum 7 + 11 + 4 + 0x90 + 0x01 = 0xA7
  EXPECT_EQ(lpbus::set_stream_frequency(400, 7), hex("3A 07 00 0B 00 04 00 90 01 00 00 A7 00 0D 0A"));
}

TEST(LpbusCommands, ChecksumAddsTheHeaderFieldsAsSixteenBitNumbers) {
  // Sensor id 0x0102: 0x0102 + 6 + 0 = 0x0108. Adding bytes would give 0x0009.
  EXPECT_EQ(lpbus::goto_command_mode(0x0102), hex("3A 02 01 06 00 00 00 08 01 0D 0A"));
  EXPECT_EQ(lpbus::checksum(0xFFFF, 0xFFFF, hex("FF")), static_cast<std::uint16_t>(0xFFFF + 0xFFFF + 1 + 0xFF));
}

TEST(LpbusCommands, StreamingSetupIsTheFiveCommandsInOrder) {
  const Config c = Config::make({Field::gyro, Field::quaternion}, 100, false);
  Bytes want;
  for (const auto& part : {hex("3A 01 00 06 00 00 00 07 00 0D 0A"), hex("3A 01 00 0A 00 04 00 00 10 04 00 23 00 0D 0A"),
                           hex("3A 01 00 0B 00 04 00 64 00 00 00 74 00 0D 0A"), hex("3A 01 00 4B 00 04 00 00 00 00 00 50 00 0D 0A"),
                           hex("3A 01 00 07 00 00 00 08 00 0D 0A")})
    test::append(want, part);
  EXPECT_EQ(lpbus::streaming_setup(c), want);
  EXPECT_THROW(lpbus::set_stream_frequency(30), ConfigError);
  EXPECT_THROW(lpbus::streaming_setup(Config(0x7)), ConfigError);
  std::array<std::uint8_t, 10> small{};
  EXPECT_THROW(lpbus::encode_frame(1, 6, {}, small), ConfigError);
}

TEST(LpbusConfig, RegisterBits) {
  const Config c = Config::make({Field::gyro, Field::quaternion}, 100, false);
  EXPECT_EQ(c.register_value(), 0x00041004u);  // bits 12, 18; frequency code 4
  EXPECT_TRUE(c.has(Field::gyro));
  EXPECT_TRUE(c.has(Field::quaternion));
  EXPECT_FALSE(c.has(Field::acc));
  EXPECT_FALSE(c.sixteen_bit());
  EXPECT_EQ(c.stream_hz(), 100u);
  EXPECT_EQ(c.output_bits(), 0x00041000u);
  EXPECT_EQ(c.data_payload_size(), 4u + 7 * 4);
  EXPECT_EQ(c.describe(), "gyro, quaternion; float32; 100 Hz");
  const Config all = Config::make({Field::gyro, Field::acc, Field::mag, Field::angular_velocity, Field::quaternion,
                                   Field::euler, Field::linear_acc, Field::pressure, Field::altitude, Field::temperature,
                                   Field::heave},
                                  400, true);
  // bits 9-14, 16-19, 21, 22 and frequency code 6
  EXPECT_EQ(all.register_value(), 0x006F7E06u);
  EXPECT_EQ(all.data_payload_size(), 4u + 26 * 2);
  EXPECT_EQ(Config(0x7).stream_hz(), std::nullopt);
  for (std::uint32_t code = 0; code < 7; ++code) EXPECT_EQ(Config(code).stream_hz(), lpbus::kStreamFrequencies[code]);
}

TEST(LpbusConfig, ParseHex) {
  EXPECT_EQ(Config::parse("0x00041004").register_value(), 0x00041004u);
  EXPECT_EQ(Config::parse("41004").register_value(), 0x00041004u);
  EXPECT_EQ(Config::parse("0X6F7E06").register_value(), 0x006F7E06u);
  for (const char* bad : {"", "0x", "xyz", "12 34", "123456789", "-1"}) EXPECT_THROW(Config::parse(bad), ConfigError) << bad;
}

// gyro, acc and quaternion in float32 at 100 Hz, timestamp 400 ticks (1 s).
const Bytes kFloatFrame = hex(
    "3A 01 00 09 00 2C 00"     // start, id 1, command 9, length 44
    " 90 01 00 00"             // timestamp 400
    " 00 00 80 3F 00 00 00 BF 00 00 00 40"  // gyro 1, -0.5, 2 rad/s
    " 00 00 00 00 00 00 80 3F 00 00 80 BF"  // acc 0, 1, -1 g
    " 00 00 00 3F 00 00 00 3F 00 00 00 3F 00 00 00 3F"  // quaternion 0.5, 0.5, 0.5, 0.5
    // checksum 1 + 9 + 44 + 1353 (the payload's bytes) = 0x057F
    " 7F 05 0D 0A");

// gyro, quaternion and Euler angles as int16 at 400 Hz, timestamp 1 tick.
const Bytes kInt16Frame = hex(
    "3A 01 00 09 00 18 00"     // length 24
    " 01 00 00 00"             // timestamp 1
    " E8 03 0C FE 00 00"       // gyro 1000, -500, 0 / 1000 rad/s
    " 10 27 00 00 00 00 00 00" // quaternion 10000, 0, 0, 0 / 10000
    " 5C 3D F0 D8 00 00"       // Euler 15708, -10000, 0 / 10000 rad
    // checksum 1 + 9 + 24 + 1166 = 0x04B0
    " B0 04 0D 0A");

const Config kFloatConfig = Config::make({Field::gyro, Field::acc, Field::quaternion}, 100, false);
const Config kInt16Config = Config::make({Field::gyro, Field::quaternion, Field::euler}, 400, true);

std::span<const std::uint8_t> payload_of(const Bytes& frame) {
  return std::span(frame).subspan(lpbus::kHeaderSize, frame.size() - lpbus::kOverhead);
}

TEST(LpbusData, Float32FrameDecodesToSi) {
  const lpbus::Sample s = lpbus::decode_data(payload_of(kFloatFrame), kFloatConfig);
  EXPECT_EQ(s.timestamp_ticks, 400u);
  EXPECT_DOUBLE_EQ(s.timestamp_s, 1.0);
  EXPECT_TRUE(s.has(Field::gyro));
  EXPECT_FALSE(s.has(Field::mag));
  EXPECT_EQ(std::vector<double>(s.get(Field::gyro).begin(), s.get(Field::gyro).end()), (std::vector<double>{1.0, -0.5, 2.0}));
  EXPECT_DOUBLE_EQ(s.get(Field::acc)[0], 0.0);
  EXPECT_DOUBLE_EQ(s.get(Field::acc)[1], 9.80665);
  EXPECT_DOUBLE_EQ(s.get(Field::acc)[2], -9.80665);
  for (const double q : s.get(Field::quaternion)) EXPECT_DOUBLE_EQ(q, 0.5);
  EXPECT_DOUBLE_EQ(s.get(Field::mag)[0], 0.0);  // absent fields are zero
}

TEST(LpbusData, Int16FrameDecodesWithTheDivisors) {
  const lpbus::Sample s = lpbus::decode_data(payload_of(kInt16Frame), kInt16Config);
  EXPECT_EQ(s.timestamp_ticks, 1u);
  EXPECT_DOUBLE_EQ(s.timestamp_s, 0.0025);
  EXPECT_DOUBLE_EQ(s.get(Field::gyro)[0], 1.0);
  EXPECT_DOUBLE_EQ(s.get(Field::gyro)[1], -0.5);
  EXPECT_DOUBLE_EQ(s.get(Field::quaternion)[0], 1.0);
  EXPECT_DOUBLE_EQ(s.get(Field::euler)[0], 1.5708);
  EXPECT_DOUBLE_EQ(s.get(Field::euler)[1], -1.0);
}

TEST(LpbusData, EveryFieldInSiUnits) {
  // All fields, 16-bit: one value per field chosen so that its unit shows.
  const Config c(0x006F7E06);
  const Bytes payload = hex(
      "00 00 00 00"
      " D0 07 00 00 00 00"        // gyro 2000 / 1000 = 2 rad/s
      " 18 FC 00 00 00 00"        // acc -1000 / 1000 = -1 g
      " 64 00 00 00 00 00"        // mag 100 / 100 = 1 uT
      " E8 03 00 00 00 00"        // angular velocity 1 rad/s
      " 10 27 00 00 00 00 00 00"  // quaternion 1, 0, 0, 0
      " 00 00 00 00 88 13"        // Euler z 5000 / 10000 = 0.5 rad
      " 00 00 00 00 F4 01"        // linear acceleration z 500 / 1000 g
      " 94 27"                    // pressure 10132 / 100 = 101.32 kPa
      " 7B 00"                    // altitude 123 / 10 = 12.3 m
      " D0 09"                    // temperature 2512 / 100 = 25.12 degC
      " F4 01");                  // heave 500 / 1000 = 0.5 m
  const lpbus::Sample s = lpbus::decode_data(payload, c);
  EXPECT_DOUBLE_EQ(s.get(Field::gyro)[0], 2.0);
  EXPECT_DOUBLE_EQ(s.get(Field::acc)[0], -9.80665);
  EXPECT_DOUBLE_EQ(s.get(Field::mag)[0], 1.0);
  EXPECT_DOUBLE_EQ(s.get(Field::angular_velocity)[0], 1.0);
  EXPECT_DOUBLE_EQ(s.get(Field::quaternion)[0], 1.0);
  EXPECT_DOUBLE_EQ(s.get(Field::euler)[2], 0.5);
  EXPECT_DOUBLE_EQ(s.get(Field::linear_acc)[2], 0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(s.get(Field::pressure)[0], 101320.0);
  EXPECT_DOUBLE_EQ(s.get(Field::altitude)[0], 12.3);
  EXPECT_DOUBLE_EQ(s.get(Field::temperature)[0], 25.12);
  EXPECT_DOUBLE_EQ(s.get(Field::heave)[0], 0.5);
  EXPECT_EQ(lpbus::encode_data(s, c), payload);
}

TEST(LpbusData, EncodeGivesTheSameBytes) {
  const lpbus::Sample f = lpbus::decode_data(payload_of(kFloatFrame), kFloatConfig);
  EXPECT_EQ(lpbus::encode_frame(1, 9, lpbus::encode_data(f, kFloatConfig)), kFloatFrame);
  const lpbus::Sample i = lpbus::decode_data(payload_of(kInt16Frame), kInt16Config);
  EXPECT_EQ(lpbus::encode_frame(1, 9, lpbus::encode_data(i, kInt16Config)), kInt16Frame);
}

TEST(LpbusData, Int16RoundsAndSaturates) {
  lpbus::Sample s;
  s.get(Field::gyro)[0] = 0.0004;   // 0.4 steps -> 0
  s.get(Field::gyro)[1] = -0.0016;  // -1.6 steps -> -2
  s.get(Field::gyro)[2] = 100.0;    // beyond 32.767 rad/s -> 32767
  const Config c = Config::make({Field::gyro}, 100, true);
  EXPECT_EQ(lpbus::encode_data(s, c), hex("00 00 00 00 00 00 FE FF FF 7F"));
}

TEST(LpbusData, WrongPayloadSizeNamesBothLengths) {
  std::string message = midhmi::test::thrown_message(
      [&] { lpbus::decode_data(payload_of(kInt16Frame), kFloatConfig); });
  EXPECT_EQ(message,
            "LP-BUS data frame: payload is 24 bytes, the configuration (gyro, "
            "acc, quaternion; float32; 100 Hz) needs 44");
}

}  // namespace
}  // namespace midhmi::drivers
