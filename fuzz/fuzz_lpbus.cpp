// LP-BUS parser. Input: 4 bytes of configuration register, 2 bytes of
// chunk sizes, then the byte stream. Checks that chunking changes nothing,
// that every byte is accounted for, and that re-encoding a decoded data
// frame gives its payload back.
#include <cstring>
#include <vector>

#include "fuzz_check.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/lpbus.hpp"

namespace lp = midhmi::drivers::lpbus;

namespace {

struct Record : lp::Parser::Sink {
  std::vector<lp::Sample> samples;
  std::vector<std::vector<std::uint8_t>> data_payloads;
  std::vector<std::vector<std::uint8_t>> sample_payloads;  // the payload each sample came from
  std::size_t frame_bytes = 0;
  void on_frame(const lp::Frame& f) override {
    frame_bytes += f.payload.size() + lp::kOverhead;
    if (f.command == 9) data_payloads.emplace_back(f.payload.begin(), f.payload.end());
  }
  void on_sample(const lp::Sample& s) override {
    samples.push_back(s);
    sample_payloads.push_back(data_payloads.back());  // on_sample follows its frame's on_frame
  }
};

bool same(const lp::Sample& a, const lp::Sample& b) {
  return a.timestamp_ticks == b.timestamp_ticks && a.config == b.config && a.sensor_id == b.sensor_id &&
         std::memcmp(a.values.data(), b.values.data(), sizeof a.values) == 0;
}

bool has_nan(const lp::Sample& s) {
  for (const double v : s.values)
    if (v != v) return true;
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 6) return 0;
  const lp::Config config(midhmi::drivers::load_u32(data));
  const std::span<const std::uint8_t> sizes(data + 4, 2), stream(data + 6, size - 6);
  try {
    config.describe();
    lp::ParserOptions o;
    o.config = config;
    o.follow_config_replies = (data[5] & 1) != 0;
    lp::Parser whole(o), pieces(o);
    Record a, b;
    midhmi::fuzz::feed_whole_and_in_pieces(stream, sizes, whole, a, pieces, b);

    const lp::ParserCounters ca = whole.counters(), cb = pieces.counters();
    FUZZ_CHECK(static_cast<const midhmi::drivers::FrameCounters&>(ca) == static_cast<const midhmi::drivers::FrameCounters&>(cb));
    FUZZ_CHECK(ca.data_frames == cb.data_frames && ca.data_undecoded == cb.data_undecoded);
    FUZZ_CHECK(ca.frames_lost == cb.frames_lost && ca.timestamp_anomalies == cb.timestamp_anomalies);
    FUZZ_CHECK(a.samples.size() == b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i) FUZZ_CHECK(same(a.samples[i], b.samples[i]));
    FUZZ_CHECK(a.frame_bytes + ca.bytes_skipped == stream.size());
    FUZZ_CHECK(ca.data_frames == a.data_payloads.size());
    FUZZ_CHECK(ca.data_frames == ca.data_undecoded + a.samples.size());

    // Decoding is exact: the payload comes back from the values (a NaN's
    // bits may change, so samples holding one are left out).
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      if (!has_nan(a.samples[i])) FUZZ_CHECK(lp::encode_data(a.samples[i], a.samples[i].config) == a.sample_payloads[i]);
    }
    // The encoders accept what the parser accepts.
    for (const auto& payload : a.data_payloads) {
      const auto frame = lp::encode_frame(1, 9, payload);
      lp::Parser again(o);
      Record c;
      again.feed(frame, c);
      FUZZ_CHECK(again.counters().frames_ok == 1);
    }
    lp::decode_data(stream.first(std::min<std::size_t>(stream.size(), 120)), config);
  } catch (const midhmi::Error&) {
  }
  try {
    lp::streaming_setup(config);
  } catch (const midhmi::Error&) {
  }
  return 0;
}
