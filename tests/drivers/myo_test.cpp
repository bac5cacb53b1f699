// MYO payloads and the set-mode command, byte-exact both ways, written from
// Thalmic's myohw.h.
#include <gtest/gtest.h>

#include <numbers>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/myo.hpp"
#include "stream_helpers.hpp"
#include "thrown_message.hpp"

namespace midhmi::drivers {
namespace {

using test::Bytes;
using test::hex;

TEST(MyoEmg, TwoSamplesOfEightChannels) {
  const Bytes b = hex("00 01 7F 80 FF FE 10 F0  05 06 07 08 09 0A 0B 0C");
  const myo::EmgPayload e = myo::decode_emg(b);
  EXPECT_EQ(e.samples[0], (std::array<std::int8_t, 8>{0, 1, 127, -128, -1, -2, 16, -16}));
  EXPECT_EQ(e.samples[1], (std::array<std::int8_t, 8>{5, 6, 7, 8, 9, 10, 11, 12}));
  const auto back = myo::encode_emg(e);
  EXPECT_EQ(Bytes(back.begin(), back.end()), b);
  EXPECT_THROW(myo::decode_emg(hex("00 01")), InputError);
}

TEST(MyoImu, ScalesToSi) {
  const Bytes b = hex(
      "00 40 00 00 00 00 00 C0"  // quaternion w 16384, x 0, y 0, z -16384
      " 00 00 00 F8 00 08"       // acc 0, -2048, 2048 -> 0, -g, g
      " A0 05 00 00 F0 FF");     // gyro 1440 (90 deg/s), 0, -16 (-1 deg/s)
  const myo::ImuRaw raw = myo::decode_imu_raw(b);
  EXPECT_EQ(raw.quaternion, (std::array<std::int16_t, 4>{16384, 0, 0, -16384}));
  EXPECT_EQ(raw.acc, (std::array<std::int16_t, 3>{0, -2048, 2048}));
  EXPECT_EQ(raw.gyro, (std::array<std::int16_t, 3>{1440, 0, -16}));
  const myo::ImuSample s = myo::decode_imu(b);
  EXPECT_EQ(s.quaternion, (std::array<double, 4>{1.0, 0.0, 0.0, -1.0}));
  EXPECT_DOUBLE_EQ(s.acc[1], -9.80665);
  EXPECT_DOUBLE_EQ(s.acc[2], 9.80665);
  EXPECT_DOUBLE_EQ(s.gyro[0], std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(s.gyro[2], -std::numbers::pi / 180);
  const auto back = myo::encode_imu(myo::from_si(s));
  EXPECT_EQ(Bytes(back.begin(), back.end()), b);
  EXPECT_THROW(myo::decode_imu(Bytes(21)), InputError);
}

TEST(MyoImu, FromSiRoundsAndSaturates) {
  myo::ImuSample s;
  s.quaternion = {0.5, 3.0, -3.0, 0.00003};  // 8192, saturated, saturated, 0.49 -> 0
  s.acc = {1000.0, 0, 0};                   // beyond 16 g
  const myo::ImuRaw r = myo::from_si(s);
  EXPECT_EQ(r.quaternion, (std::array<std::int16_t, 4>{8192, 32767, -32768, 0}));
  EXPECT_EQ(r.acc[0], 32767);
}

TEST(MyoSetMode, ByteExact) {
  const myo::SetMode m{myo::EmgMode::send_emg_raw, myo::ImuMode::send_data, myo::ClassifierMode::disabled};
  const auto b = myo::encode_set_mode(m);
  EXPECT_EQ(Bytes(b.begin(), b.end()), hex("01 03 03 01 00"));
  EXPECT_EQ(myo::decode_set_mode(hex("01 03 03 01 00")), m);
  EXPECT_EQ(myo::decode_set_mode(hex("01 03 00 04 01")),
            (myo::SetMode{myo::EmgMode::none, myo::ImuMode::send_raw, myo::ClassifierMode::enabled}));
  const auto all = myo::encode_set_mode({myo::EmgMode::send_emg, myo::ImuMode::send_all, myo::ClassifierMode::enabled});
  EXPECT_EQ(Bytes(all.begin(), all.end()), hex("01 03 02 03 01"));
}

TEST(MyoSetMode, RejectsWhatMyohwDoesNotDefine) {
  const auto error = [](const Bytes& b) {
    return midhmi::test::thrown_message([&] { myo::decode_set_mode(b); }, "no error");
  };
  EXPECT_EQ(error(hex("01 03 02 01")), "MYO set-mode command is 4 bytes, expected 5");
  EXPECT_EQ(error(hex("03 03 02 01 00")), "MYO set-mode command: byte 0 is 3, expected 1 (set mode)");
  EXPECT_EQ(error(hex("01 02 02 01 00")), "MYO set-mode command: byte 1 (payload size) is 2, expected 3");
  EXPECT_EQ(error(hex("01 03 01 01 00")), "MYO set-mode command: byte 2 (EMG mode) is 1, not one of 0, 2, 3");
  EXPECT_EQ(error(hex("01 03 02 05 00")), "MYO set-mode command: byte 3 (IMU mode) is 5, not one of 0-4");
  EXPECT_EQ(error(hex("01 03 02 01 02")), "MYO set-mode command: byte 4 (classifier mode) is 2, not 0 or 1");
}

}  // namespace
}  // namespace midhmi::drivers
