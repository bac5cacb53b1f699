#pragma once
// Device frames with their clocks moved: an armband frame's device time and
// sequence number, an LP-BUS data frame's timestamp, re-encoded with their
// checks. For tests that make a device's clock jump, and for the soak test
// that streams a short session over and over on one time line.
#include <cstdint>
#include <span>
#include <vector>

#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/lpbus.hpp"

namespace midhmi::test {

/// One armband frame (whole, as encoded) with `shift_ns` added to its device
/// time and `shift_sequence` to its sequence number.
inline std::vector<std::uint8_t> shifted_armband_frame(std::span<const std::uint8_t> frame, std::int64_t shift_ns,
                                                       std::uint32_t shift_sequence = 0) {
  auto h = *drivers::armband::parse_header(frame, frame.size());
  h.device_time_ns = std::uint64_t(std::int64_t(h.device_time_ns) + shift_ns);
  h.sequence += shift_sequence;
  return drivers::armband::encode_frame(h, frame.subspan(drivers::armband::kHeaderSize, h.payload_size()));
}

/// One LP-BUS frame (whole): a data frame with `shift_ticks` added to its
/// timestamp, any other frame as it is.
inline std::vector<std::uint8_t> shifted_lpbus_frame(std::span<const std::uint8_t> frame, std::int64_t shift_ticks) {
  const std::uint16_t id = drivers::load_u16(frame.data() + 1), command = drivers::load_u16(frame.data() + 3),
                      length = drivers::load_u16(frame.data() + 5);
  std::vector<std::uint8_t> payload(frame.begin() + 7, frame.begin() + 7 + length);
  if (command == std::uint16_t(drivers::lpbus::Command::get_sensor_data))
    drivers::store_u32(payload.data(), std::uint32_t(std::int64_t(drivers::load_u32(payload.data())) + shift_ticks));
  return drivers::lpbus::encode_frame(id, command, payload);
}

}  // namespace midhmi::test
