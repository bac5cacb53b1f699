// The armband stream decoder. Input: 1 byte of options (reorder window,
// stream limit, payload cap), 2 bytes of chunk sizes, then the stream.
// Chunking must not change the result; every byte and every good frame is
// accounted for; every delivered frame reads back within its payload.
#include <vector>

#include "fuzz_check.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/drivers/armband_parser.hpp"
#include "midhmi/drivers/crc32c.hpp"

namespace ab = midhmi::drivers::armband;

namespace {

struct Record : ab::Parser::Sink {
  std::vector<std::uint64_t> frames;  // stream id, sequence and the payload's CRC folded together
  double sum = 0;
  void on_frame(const ab::FrameView& f) override {
    const auto& h = f.header;
    FUZZ_CHECK(f.payload.size() == h.payload_size());
    frames.push_back((std::uint64_t{h.stream_id} << 48) ^ (std::uint64_t{h.sequence} << 16) ^ midhmi::drivers::crc32c(f.payload));
    for (std::size_t s = 0; s < h.samples; ++s) {
      sum += f.time_s(s);
      for (std::size_t c = 0; c < h.channels; ++c) sum += f.value(s, c);
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  ab::ParserOptions o;
  o.reorder_window = 1 + (data[0] & 7);
  o.max_streams = 1 + ((data[0] >> 3) & 3);
  o.max_payload = std::size_t{256} << ((data[0] >> 5) & 3);
  o.restart_gap = 64;
  const std::span<const std::uint8_t> sizes(data + 1, 2), stream(data + 3, size - 3);
  try {
    ab::Parser whole(o), pieces(o);
    Record a, b;
    midhmi::fuzz::feed_whole_and_in_pieces(stream, sizes, whole, a, pieces, b);
    const ab::ParserCounters ca = whole.counters(), cb = pieces.counters();
    FUZZ_CHECK(static_cast<const midhmi::drivers::FrameCounters&>(ca) == static_cast<const midhmi::drivers::FrameCounters&>(cb));
    FUZZ_CHECK(static_cast<const midhmi::drivers::ReorderCounters&>(ca) == static_cast<const midhmi::drivers::ReorderCounters&>(cb));
    FUZZ_CHECK(a.frames == b.frames);
    FUZZ_CHECK(a.frames.size() == ca.delivered);
    // After finish every good frame was delivered or dropped for a reason.
    FUZZ_CHECK(ca.frames_ok == ca.delivered + ca.duplicates + ca.late + ca.streams_dropped);
    FUZZ_CHECK(ca.bytes_skipped <= stream.size());
  } catch (const midhmi::Error&) {
  }
  // The header parser alone, on the raw input.
  if (const auto h = ab::parse_header(std::span(data, size), 1u << 20)) FUZZ_CHECK(h->payload_size() <= (1u << 20));
  return 0;
}
