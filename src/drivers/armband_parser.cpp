#include "midhmi/drivers/armband_parser.hpp"

#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/crc32c.hpp"

namespace midhmi::drivers::armband {

struct Parser::Stream {
  Stream(std::uint16_t id_, const ParserOptions& o) : id(id_), window(o.reorder_window, kOverhead + o.max_payload, o.restart_gap) {}
  std::uint16_t id;
  ReorderWindow window;
};

std::size_t Parser::Framing::frame_size(std::span<const std::uint8_t> header) const noexcept {
  const auto h = parse_header(header, max_payload);
  return h ? kOverhead + h->payload_size() : 0;
}

bool Parser::Framing::frame_valid(std::span<const std::uint8_t> frame) const noexcept {
  const std::size_t body = frame.size() - 4;
  return load_u32(frame.data() + body) == crc32c(frame.first(body));
}

Parser::Parser(ParserOptions options) : options_(options), sync_(Framing{options.max_payload}) {
  if (options.reorder_window == 0) throw ConfigError("armband parser: reorder_window must be at least 1");
  if (options.max_streams == 0) throw ConfigError("armband parser: max_streams must be at least 1");
  if (options.max_payload > (16u << 20))
    throw ConfigError("armband parser: max_payload " + std::to_string(options.max_payload) + " exceeds 16 MiB");
  ReorderWindow check(options.reorder_window, 0, options.restart_gap);  // ConfigError for a bad restart gap
  streams_.reserve(options.max_streams);
}

Parser::~Parser() = default;
Parser::Parser(Parser&&) noexcept = default;
Parser& Parser::operator=(Parser&&) noexcept = default;

void Parser::feed(std::span<const std::uint8_t> bytes, Sink& sink) {
  sync_.feed(bytes, [&](std::span<const std::uint8_t> frame) { on_frame(frame, sink); });
}

void Parser::finish(Sink& sink) {
  sync_.finish([&](std::span<const std::uint8_t> frame) { on_frame(frame, sink); });
  for (auto& s : streams_) s->window.flush([&](std::span<const std::uint8_t> f) { sink.on_frame(view(f)); });
}

void Parser::on_frame(std::span<const std::uint8_t> bytes, Sink& sink) {
  const std::uint16_t id = load_u16(bytes.data() + 6);
  Stream* stream = nullptr;
  for (auto& s : streams_) {
    if (s->id == id) stream = s.get();
  }
  if (!stream) {
    if (streams_.size() == options_.max_streams) {
      ++streams_dropped_;
      return;
    }
    stream = streams_.emplace_back(std::make_unique<Stream>(id, options_)).get();
  }
  stream->window.push(load_u32(bytes.data() + 8), bytes,
                      [&](std::span<const std::uint8_t> f) { sink.on_frame(view(f)); });
}

ParserCounters Parser::counters() const noexcept {
  ParserCounters c;
  static_cast<FrameCounters&>(c) = sync_.counters();
  for (const auto& s : streams_) static_cast<ReorderCounters&>(c) += s->window.counters();
  c.streams_dropped = streams_dropped_;
  return c;
}

ReorderCounters Parser::stream_counters(std::uint16_t stream_id) const noexcept {
  for (const auto& s : streams_) {
    if (s->id == stream_id) return s->window.counters();
  }
  return {};
}

}  // namespace midhmi::drivers::armband
