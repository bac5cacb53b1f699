// The MYO bridge parser. Input: 2 bytes of chunk sizes, then the stream.
// Chunking must not change the result and every byte is accounted for.
#include <vector>

#include "fuzz_check.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/drivers/myo_bridge.hpp"

namespace myo = midhmi::drivers::myo;

namespace {

struct Record : myo::BridgeParser::Sink {
  std::vector<std::uint64_t> events;  // kind, sequence, time folded together
  std::vector<myo::EmgPayload> emg;
  std::vector<myo::ImuRaw> imu;
  std::size_t bytes = 0;
  void on_emg(const myo::BridgeFrame& f, const myo::EmgPayload& e) override {
    events.push_back((std::uint64_t{f.sequence} << 8 | 1) ^ f.host_time_us);
    emg.push_back(e);
    bytes += myo::kBridgeOverhead + f.payload.size();
    FUZZ_CHECK(f.payload.size() == myo::kEmgPayloadSize);
  }
  void on_imu(const myo::BridgeFrame& f, const myo::ImuSample& s) override {
    events.push_back((std::uint64_t{f.sequence} << 8 | 2) ^ f.host_time_us);
    imu.push_back(myo::from_si(s));
    bytes += myo::kBridgeOverhead + f.payload.size();
    FUZZ_CHECK(myo::from_si(s) == myo::decode_imu_raw(f.payload));
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::span<const std::uint8_t> sizes(data, 2), stream(data + 2, size - 2);
  try {
    myo::BridgeParser whole, pieces;
    Record a, b;
    midhmi::fuzz::feed_whole_and_in_pieces(stream, sizes, whole, a, pieces, b);
    const auto ca = whole.counters(), cb = pieces.counters();
    FUZZ_CHECK(static_cast<const midhmi::drivers::FrameCounters&>(ca) == static_cast<const midhmi::drivers::FrameCounters&>(cb));
    FUZZ_CHECK(ca.emg_lost == cb.emg_lost && ca.imu_lost == cb.imu_lost && ca.out_of_order == cb.out_of_order);
    FUZZ_CHECK(a.events == b.events && a.emg == b.emg && a.imu == b.imu);
    FUZZ_CHECK(a.bytes + ca.bytes_skipped == stream.size());
    FUZZ_CHECK(ca.frames_ok == a.events.size());
  } catch (const midhmi::Error&) {
  }
  return 0;
}
