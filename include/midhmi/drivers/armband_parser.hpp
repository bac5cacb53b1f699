#pragma once
// The streaming parser of the armband stream (armband_stream.hpp): finds
// frames in any byte chunks, resynchronising on a bad magic, header or CRC
// (frame_sync.hpp), then puts each stream id's frames back in sequence
// order with a small reorder window, dropping duplicates and counting
// losses (reorder_window.hpp).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/callable_feeds.hpp"
#include "midhmi/drivers/frame_sync.hpp"
#include "midhmi/drivers/reorder_window.hpp"

namespace midhmi::drivers::armband {

/// Limits of the armband stream parser: payload cap, reorder window, streams tracked.
struct ParserOptions {
  /// Frames announcing a larger payload are rejected as false starts. The
  /// default holds 64 channels x 64 int16 samples, 8 KiB, twice over.
  std::size_t max_payload = 16384;
  /// Frames per stream held back to undo reordering; 1 for TCP (no holding).
  std::size_t reorder_window = 8;
  /// Stream ids tracked; frames of further ids are dropped and counted.
  std::size_t max_streams = 16;
  /// A sequence jump this large either way is a sender restart, not a loss.
  std::uint32_t restart_gap = 1u << 16;
};

/// What the parser saw: framing, ordering and streams it dropped.
struct ParserCounters : FrameCounters, ReorderCounters {
  std::uint64_t streams_dropped = 0;  ///< good frames of stream ids beyond max_streams
};

/// Frames are delivered per stream in sequence order; streams interleave
/// in arrival order. A stream's window (reorder_window frames of the
/// largest size) is allocated when its first frame arrives; nothing is
/// allocated after that.
class Parser : public CallableFeeds<Parser, FrameView> {
 public:
  /// Receives each good frame, per stream in sequence order.
  class Sink {
   public:
    virtual ~Sink() = default;
    /// The view and its payload are valid during the call only.
    virtual void on_frame(const FrameView& frame) = 0;
  };

  /// ConfigError for a zero window or max_streams, or a payload cap over 16 MiB.
  explicit Parser(ParserOptions options = {});
  ~Parser();
  /// Moves the buffers and windows; the moved-from parser may only be destroyed or assigned.
  Parser(Parser&&) noexcept;
  /// Moves the buffers and windows; the moved-from parser may only be destroyed or assigned.
  Parser& operator=(Parser&&) noexcept;

  /// Bytes of a stream, in chunks of any size; good frames go to `sink` in sequence order.
  void feed(std::span<const std::uint8_t> bytes, Sink& sink);
  /// The end of the stream: resolves the byte buffer and flushes every window.
  void finish(Sink& sink);
  // feed(bytes, f) and finish(f) with a callable f, from CallableFeeds.
  using CallableFeeds<Parser, FrameView>::feed;
  using CallableFeeds<Parser, FrameView>::finish;

  ParserCounters counters() const noexcept;  ///< totals over every stream since construction
  /// The reorder counters of one stream id (zero for an id not seen).
  ReorderCounters stream_counters(std::uint16_t stream_id) const noexcept;

  /// The frame format for FrameSync: what the parser resynchronises on. Public
  /// so that a layer above can recognise these frames too (auth::Verifier counts
  /// plain frames arriving where only authenticated ones belong).
  struct Framing {
    std::size_t max_payload;  ///< bytes; larger announced payloads are false starts
    std::span<const std::uint8_t> magic() const noexcept { return kMagic; }  ///< "MHAS"
    std::size_t header_size() const noexcept { return kHeaderSize; }  ///< bytes, the CRC excluded
    /// Header, the largest payload, CRC.
    std::size_t max_frame_size() const noexcept { return kOverhead + max_payload; }
    /// The whole frame's size from its header; 0 for an impossible header.
    std::size_t frame_size(std::span<const std::uint8_t> header) const noexcept;
    /// Whether the CRC-32C of a complete candidate matches.
    bool frame_valid(std::span<const std::uint8_t> frame) const noexcept;
  };

 private:
  friend CallableFeeds<Parser, FrameView>;
  template <class F>
  struct Adapter : Sink {
    explicit Adapter(F& f) : f_(f) {}
    void on_frame(const FrameView& v) override { f_(v); }
    F& f_;
  };
  struct Stream;

  void on_frame(std::span<const std::uint8_t> bytes, Sink& sink);

  ParserOptions options_;
  FrameSync<Framing> sync_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::uint64_t streams_dropped_ = 0;
};

}  // namespace midhmi::drivers::armband
