// The armband stream's frame format: header checks, encoder, values.
#include "midhmi/drivers/armband_stream.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/crc32c.hpp"

namespace midhmi::drivers::armband {
namespace {

bool known_kind(std::uint8_t k) noexcept { return (k >= 1 && k <= 5) || k == 255; }

Header read_fields(const std::uint8_t* p) noexcept {
  Header h;
  h.kind = static_cast<StreamKind>(p[5]);
  h.stream_id = load_u16(p + 6);
  h.sequence = load_u32(p + 8);
  h.device_time_ns = load_u64(p + 12);
  h.sample_period_ns = load_u32(p + 20);
  h.samples = load_u16(p + 24);
  h.channels = load_u16(p + 26);
  h.format = static_cast<SampleFormat>(p[28]);
  h.scale = load_f32(p + 32);
  return h;
}

// Every rule of parse_header but the magic, version and reserved bytes.
bool fields_valid(const Header& h, std::size_t max_payload) noexcept {
  return known_kind(static_cast<std::uint8_t>(h.kind)) && value_size(h.format) != 0 && h.samples != 0 &&
         h.channels != 0 && std::isfinite(h.scale) && h.scale > 0.0f && h.payload_size() <= max_payload;
}

}  // namespace

std::string_view to_string(StreamKind kind) noexcept {
  switch (kind) {
    case StreamKind::emg: return "emg";
    case StreamKind::hand_imu: return "hand_imu";
    case StreamKind::forearm_imu: return "forearm_imu";
    case StreamKind::force: return "force";
    case StreamKind::mocap: return "mocap";
    case StreamKind::other: return "other";
  }
  return "";
}

std::size_t value_size(SampleFormat format) noexcept {
  switch (format) {
    case SampleFormat::int16: return 2;
    case SampleFormat::int24: return 3;
    case SampleFormat::float32: return 4;
  }
  return 0;
}

std::optional<Header> parse_header(std::span<const std::uint8_t> b, std::size_t max_payload) noexcept {
  if (b.size() < kHeaderSize || !std::equal(kMagic.begin(), kMagic.end(), b.begin()) || b[4] != kVersion) return std::nullopt;
  if (b[29] != 0 || b[30] != 0 || b[31] != 0) return std::nullopt;
  const Header h = read_fields(b.data());
  if (!fields_valid(h, max_payload)) return std::nullopt;
  return h;
}

std::vector<std::uint8_t> encode_frame(const Header& h, std::span<const std::uint8_t> payload) {
  if (!fields_valid(h, std::size_t(-1)))
    throw ConfigError("armband stream: invalid header (kind, format, a zero count, or a scale that is not finite and > 0)");
  if (payload.size() != h.payload_size()) {
    throw ConfigError("armband stream: payload is " + std::to_string(payload.size()) + " bytes, the header announces " +
                      std::to_string(h.payload_size()));
  }
  std::vector<std::uint8_t> out(kOverhead + payload.size(), 0);
  std::uint8_t* p = out.data();
  std::copy(kMagic.begin(), kMagic.end(), p);
  p[4] = kVersion;
  p[5] = static_cast<std::uint8_t>(h.kind);
  store_u16(p + 6, h.stream_id);
  store_u32(p + 8, h.sequence);
  store_u64(p + 12, h.device_time_ns);
  store_u32(p + 20, h.sample_period_ns);
  store_u16(p + 24, h.samples);
  store_u16(p + 26, h.channels);
  p[28] = static_cast<std::uint8_t>(h.format);
  store_f32(p + 32, h.scale);
  std::copy(payload.begin(), payload.end(), p + kHeaderSize);
  const std::size_t body = kHeaderSize + payload.size();
  store_u32(p + body, crc32c(std::span(p, body)));
  return out;
}

std::vector<std::uint8_t> pack_values(SampleFormat format, float scale, std::span<const double> values) {
  const std::size_t size = value_size(format);
  if (size == 0) throw ConfigError("armband stream: unknown sample format");
  if (!(std::isfinite(scale) && scale > 0.0f)) throw ConfigError("armband stream: the scale must be finite and > 0");
  const double limit = format == SampleFormat::int16 ? 32768.0 : 8388608.0;
  std::vector<std::uint8_t> out(values.size() * size);
  std::uint8_t* p = out.data();
  for (std::size_t i = 0; i < values.size(); ++i, p += size) {
    const double raw = values[i] / scale;
    if (format == SampleFormat::float32) {
      if (!std::isfinite(raw) || std::abs(raw) > 3.4e38) throw ConfigError("armband stream: value " + std::to_string(values[i]) + " does not fit float32");
      store_f32(p, static_cast<float>(raw));
      continue;
    }
    const double r = std::round(raw);
    if (!(r >= -limit && r < limit)) {
      throw ConfigError("armband stream: value " + std::to_string(values[i]) + " at scale " + std::to_string(scale) +
                        " does not fit " + (format == SampleFormat::int16 ? "int16" : "int24"));
    }
    if (format == SampleFormat::int16) store_i16(p, static_cast<std::int16_t>(r));
    else store_i24(p, static_cast<std::int32_t>(r));
  }
  return out;
}

double FrameView::value(std::size_t sample, std::size_t channel) const noexcept {
  const std::size_t size = value_size(header.format);
  const std::uint8_t* p = payload.data() + (sample * header.channels + channel) * size;
  double raw = 0;
  switch (header.format) {
    case SampleFormat::int16: raw = load_i16(p); break;
    case SampleFormat::int24: raw = load_i24(p); break;
    case SampleFormat::float32: raw = load_f32(p); break;
  }
  return raw * static_cast<double>(header.scale);
}

double FrameView::time_s(std::size_t sample) const noexcept {
  // In integer nanoseconds first, then one correctly rounded division.
  return static_cast<double>(header.device_time_ns + std::uint64_t{sample} * header.sample_period_ns) / 1e9;
}

FrameView view(std::span<const std::uint8_t> frame) noexcept {
  FrameView v;
  v.header = read_fields(frame.data());
  v.payload = frame.subspan(kHeaderSize, v.header.payload_size());
  return v;
}

}  // namespace midhmi::drivers::armband
