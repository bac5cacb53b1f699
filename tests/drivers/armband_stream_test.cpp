// The armband stream's frame format, byte-exact both ways.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/armband_parser.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/crc32c.hpp"
#include "stream_helpers.hpp"

namespace midhmi::drivers {
namespace {

using armband::Header;
using armband::SampleFormat;
using armband::StreamKind;
using test::append;
using test::Bytes;
using test::hex;

Header example_header() {
  Header h;
  h.kind = StreamKind::emg;
  h.stream_id = 3;
  h.sequence = 0x01020304;
  h.device_time_ns = 1'000'000'000;
  h.sample_period_ns = 500'000;  // 2 kHz
  h.samples = 2;
  h.channels = 3;
  h.format = SampleFormat::int16;
  h.scale = 0.5f;
  return h;
}

const Bytes kHeaderBytes = hex(
    "4D 48 41 53"                // "MHAS"
    " 01 01 03 00"               // version 1, kind emg, stream 3
    " 04 03 02 01"               // sequence 0x01020304
    " 00 CA 9A 3B 00 00 00 00"   // device time 1e9 ns
    " 20 A1 07 00"               // sample period 500000 ns
    " 02 00 03 00"               // 2 samples, 3 channels
    " 01 00 00 00"               // int16, reserved
    " 00 00 00 3F");             // scale 0.5
// 1, -1, 100.5 / 0, 16383.5, -16384 at 0.5 per LSB
const Bytes kPayload = hex("02 00 FE FF C9 00 00 00 FF 7F 00 80");

TEST(ArmbandStream, EncodeByteExact) {
  const std::vector<double> values{1.0, -1.0, 100.5, 0.0, 16383.5, -16384.0};
  EXPECT_EQ(armband::pack_values(SampleFormat::int16, 0.5f, values), kPayload);
  const Bytes f = armband::encode_frame(example_header(), kPayload);
  ASSERT_EQ(f.size(), 36u + 12u + 4u);
  EXPECT_EQ(Bytes(f.begin(), f.begin() + 36), kHeaderBytes);
  EXPECT_EQ(Bytes(f.begin() + 36, f.begin() + 48), kPayload);
  EXPECT_EQ(load_u32(f.data() + 48), crc32c(std::span(f).first(48)));
}

TEST(ArmbandStream, PackOtherFormats) {
  EXPECT_EQ(armband::pack_values(SampleFormat::int24, 1.0f, std::vector<double>{1, -1, 8388607, -8388608}),
            hex("01 00 00 FF FF FF FF FF 7F 00 00 80"));
  EXPECT_EQ(armband::pack_values(SampleFormat::float32, 1.0f, std::vector<double>{1.5, -2.0}), hex("00 00 C0 3F 00 00 00 C0"));
  EXPECT_EQ(armband::pack_values(SampleFormat::float32, 2.0f, std::vector<double>{3.0}), hex("00 00 C0 3F"));
  EXPECT_THROW(armband::pack_values(SampleFormat::int16, 0.5f, std::vector<double>{16384.0}), ConfigError);
  EXPECT_THROW(armband::pack_values(SampleFormat::int24, 1.0f, std::vector<double>{8388608.0}), ConfigError);
  EXPECT_THROW(armband::pack_values(SampleFormat::int16, 1.0f, std::vector<double>{NAN}), ConfigError);
  EXPECT_THROW(armband::pack_values(SampleFormat::int16, 0.0f, std::vector<double>{1.0}), ConfigError);
}

TEST(ArmbandStream, DecodeHandWrittenFrame) {
  Bytes f = kHeaderBytes;
  append(f, kPayload);
  const std::uint32_t crc = crc32c(f);
  for (int i = 0; i < 4; ++i) f.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  armband::Parser d;
  std::vector<std::vector<double>> rows;
  std::vector<double> times;
  d.feed(f, [&](const armband::FrameView& v) {
    EXPECT_EQ(v.header.kind, StreamKind::emg);
    EXPECT_EQ(v.header.stream_id, 3);
    EXPECT_EQ(v.header.sequence, 0x01020304u);
    EXPECT_EQ(v.header.samples, 2);
    EXPECT_EQ(v.header.channels, 3);
    for (std::size_t s = 0; s < 2; ++s) {
      rows.push_back({v.value(s, 0), v.value(s, 1), v.value(s, 2)});
      times.push_back(v.time_s(s));
    }
  });
  EXPECT_EQ(rows, (std::vector<std::vector<double>>{{1.0, -1.0, 100.5}, {0.0, 16383.5, -16384.0}}));
  ASSERT_EQ(times.size(), 2u);
  EXPECT_DOUBLE_EQ(times[0], 1.0);
  EXPECT_DOUBLE_EQ(times[1], 1.0005);
  EXPECT_EQ(d.counters().frames_ok, 1u);
  EXPECT_EQ(d.counters().delivered, 1u);
}

TEST(ArmbandStream, Int24AndFloatValues) {
  Header h = example_header();
  h.format = SampleFormat::int24;
  h.samples = 1;
  h.channels = 2;
  h.scale = 0.25f;
  const Bytes f = armband::encode_frame(h, hex("FF FF 7F 01 00 80"));  // 8388607, -8388607
  const armband::FrameView v = armband::view(f);
  EXPECT_DOUBLE_EQ(v.value(0, 0), 8388607 * 0.25);
  EXPECT_DOUBLE_EQ(v.value(0, 1), -8388607 * 0.25);
  h.format = SampleFormat::float32;
  h.scale = 1.0f;
  const Bytes g = armband::encode_frame(h, hex("00 00 C0 3F 00 00 00 C0"));  // the view borrows these bytes
  const armband::FrameView w = armband::view(g);
  EXPECT_EQ(w.value(0, 0), 1.5);
  EXPECT_EQ(w.value(0, 1), -2.0);
}

TEST(ArmbandStream, HeaderRules) {
  const auto valid = [](const Bytes& b) { return armband::parse_header(b, 16384).has_value(); };
  EXPECT_TRUE(valid(kHeaderBytes));
  EXPECT_FALSE(valid(Bytes(kHeaderBytes.begin(), kHeaderBytes.end() - 1)));  // short
  const auto with = [&](std::size_t at, std::uint8_t v) {
    Bytes b = kHeaderBytes;
    b[at] = v;
    return b;
  };
  EXPECT_FALSE(valid(with(0, 'm')));    // magic
  EXPECT_FALSE(valid(with(4, 2)));      // version
  EXPECT_FALSE(valid(with(5, 0)));      // kind
  EXPECT_FALSE(valid(with(5, 6)));
  EXPECT_TRUE(valid(with(5, 255)));     // other
  EXPECT_FALSE(valid(with(24, 0)));     // no samples
  EXPECT_FALSE(valid(with(26, 0)));     // no channels
  EXPECT_FALSE(valid(with(28, 0)));     // format
  EXPECT_FALSE(valid(with(28, 4)));
  EXPECT_FALSE(valid(with(30, 1)));     // reserved
  const auto scale = [&](float v) {
    Bytes b = kHeaderBytes;
    store_f32(b.data() + 32, v);
    return b;
  };
  EXPECT_TRUE(valid(scale(1e-30f)));
  EXPECT_FALSE(valid(scale(-0.5f)));
  EXPECT_FALSE(valid(scale(0.0f)));
  EXPECT_FALSE(valid(scale(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_FALSE(valid(scale(std::numeric_limits<float>::infinity())));
  EXPECT_TRUE(armband::parse_header(kHeaderBytes, 12).has_value());  // payload 12 bytes
  EXPECT_FALSE(armband::parse_header(kHeaderBytes, 11).has_value());
  Header h = example_header();
  h.samples = 0;
  EXPECT_THROW(armband::encode_frame(h, {}), ConfigError);
  EXPECT_THROW(armband::encode_frame(example_header(), hex("00")), ConfigError);
}

}  // namespace
}  // namespace midhmi::drivers
