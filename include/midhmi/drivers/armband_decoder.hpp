#pragma once
// The streaming decoder of the armband stream (armband_stream.hpp): finds
// frames in any byte chunks, resynchronising on a bad magic, header or CRC
// (frame_sync.hpp), then puts each stream id's frames back in sequence
// order with a small reorder window, dropping duplicates and counting
// losses (reorder_window.hpp).
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/frame_sync.hpp"
#include "midhmi/drivers/reorder_window.hpp"

namespace midhmi::drivers::armband {

struct DecoderOptions {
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

struct DecoderCounters : FrameCounters, ReorderCounters {
  std::uint64_t streams_dropped = 0;  ///< good frames of stream ids beyond max_streams
};

/// Frames are delivered per stream in sequence order; streams interleave
/// in arrival order. A stream's window (reorder_window frames of the
/// largest size) is allocated when its first frame arrives; nothing is
/// allocated after that.
class Decoder {
 public:
  class Sink {
   public:
    virtual ~Sink() = default;
    virtual void on_frame(const FrameView& frame) = 0;
  };

  /// ConfigError for a zero window or max_streams, or a payload cap over 16 MiB.
  explicit Decoder(DecoderOptions options = {});
  ~Decoder();
  Decoder(Decoder&&) noexcept;
  Decoder& operator=(Decoder&&) noexcept;

  void feed(std::span<const std::uint8_t> bytes, Sink& sink);
  /// The end of the stream: resolves the byte buffer and flushes every window.
  void finish(Sink& sink);

  template <std::invocable<const FrameView&> OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    Adapter<OnFrame> a{on_frame};
    feed(bytes, static_cast<Sink&>(a));
  }
  template <std::invocable<const FrameView&> OnFrame>
  void finish(OnFrame&& on_frame) {
    Adapter<OnFrame> a{on_frame};
    finish(static_cast<Sink&>(a));
  }

  DecoderCounters counters() const noexcept;
  /// The reorder counters of one stream id (zero for an id not seen).
  ReorderCounters stream_counters(std::uint16_t stream_id) const noexcept;

  /// The frame format for FrameSync: what the parser resynchronises on. Public
  /// so that a layer above can recognise these frames too (auth::Verifier counts
  /// plain frames arriving where only authenticated ones belong).
  struct Framing {
    std::size_t max_payload;
    std::span<const std::uint8_t> magic() const noexcept { return kMagic; }
    std::size_t header_size() const noexcept { return kHeaderSize; }
    std::size_t max_frame_size() const noexcept { return kOverhead + max_payload; }
    std::size_t frame_size(std::span<const std::uint8_t> header) const noexcept;
    bool frame_valid(std::span<const std::uint8_t> frame) const noexcept;
  };

 private:
  template <class F>
  struct Adapter : Sink {
    explicit Adapter(F& f) : f_(f) {}
    void on_frame(const FrameView& v) override { f_(v); }
    F& f_;
  };
  struct Stream;

  void on_frame(std::span<const std::uint8_t> bytes, Sink& sink);

  DecoderOptions options_;
  FrameSync<Framing> sync_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::uint64_t streams_dropped_ = 0;
};

}  // namespace midhmi::drivers::armband
