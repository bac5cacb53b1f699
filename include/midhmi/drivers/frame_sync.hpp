#pragma once
// Finding frames in a byte stream that may hold anything: the resynchronising
// core shared by every protocol of midhmi/drivers (LP-BUS, the MYO bridge,
// the armband stream; docs/protocols.md, "Resynchronisation").
//
// A candidate is a position where the framing's magic starts. It is judged
// only once the whole frame it announces has arrived, so the result never
// depends on how the bytes were chunked. A candidate is rejected when its
// header is impossible (an absurd length, an unknown version), or when the
// complete frame fails the framing's check (checksum, CRC, end bytes); the
// search then resumes at the byte right after the rejected start, never
// past the rejected frame's claimed length. A stray start byte in front of
// a good frame therefore costs one skipped byte and loses nothing.
//
// Counting, exactly:
//   frames_ok      frames that passed every check and were handed out;
//   frames_bad     rejected candidates (each costs its one start byte);
//   bytes_skipped  bytes that are not part of a good frame: the start
//                  bytes of rejected candidates and every byte between
//                  frames.
// At any moment, bytes fed = bytes of good frames + bytes_skipped +
// buffered(). finish() resolves the buffer at the end of a stream:
// candidates cut off by the end are rejected (frames_bad), frames behind
// them are still found, and nothing stays buffered.
//
// Real-time: the buffer is allocated once, at construction, to the
// framing's largest frame; feeding and scanning never allocate.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <utility>
#include <vector>

namespace midhmi::drivers {

/// The counters every streaming parser of midhmi/drivers keeps.
struct FrameCounters {
  std::uint64_t frames_ok = 0;
  std::uint64_t frames_bad = 0;
  std::uint64_t bytes_skipped = 0;
  friend bool operator==(const FrameCounters&, const FrameCounters&) = default;
};

/// `Framing` describes one wire format:
///   std::span<const std::uint8_t> magic() const      1..16 bytes every frame starts with
///   std::size_t header_size() const                  bytes that decide a frame's size (>= magic)
///   std::size_t max_frame_size() const               the largest frame (>= header_size)
///   std::size_t frame_size(std::span<const std::uint8_t> header) const
///                                                    the whole frame's size, 0 for an impossible header
///   bool frame_valid(std::span<const std::uint8_t> frame) const
///                                                    checksum, CRC, end bytes of a complete candidate
template <class Framing>
class FrameSync {
 public:
  explicit FrameSync(Framing framing) : framing_(std::move(framing)), buffer_(framing_.max_frame_size()) {}

  /// Appends bytes and hands every complete good frame to `on_frame(span)`,
  /// in stream order. The span points into the internal buffer and is valid
  /// during the call only; `on_frame` must not feed this object.
  template <class OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    feed(bytes, on_frame, IgnoreSkipped{});
  }
  /// The same, and hands every skipped byte to `on_skip(span)`, in stream
  /// order, each exactly once (so what it sees does not depend on the
  /// chunking either): what a layer above may inspect, e.g. for plain
  /// frames where only authenticated ones belong.
  template <class OnFrame, class OnSkip>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame, OnSkip&& on_skip) {
    while (!bytes.empty()) {
      compact();
      const std::size_t n = std::min(bytes.size(), buffer_.size() - end_);
      std::memcpy(buffer_.data() + end_, bytes.data(), n);
      end_ += n;
      bytes = bytes.subspan(n);
      scan(on_frame, on_skip, false);
    }
  }

  /// The end of the stream: resolves every buffered byte (see above).
  /// The object can be fed again afterwards, as a new stream.
  template <class OnFrame>
  void finish(OnFrame&& on_frame) {
    finish(on_frame, IgnoreSkipped{});
  }
  template <class OnFrame, class OnSkip>
  void finish(OnFrame&& on_frame, OnSkip&& on_skip) {
    scan(on_frame, on_skip, true);
    compact();
  }

  /// Drops the buffered bytes (counted as skipped, not handed to an
  /// on_skip), e.g. after a reconnect.
  void reset() noexcept {
    counters_.bytes_skipped += end_ - begin_;
    begin_ = end_ = 0;
  }

  const FrameCounters& counters() const noexcept { return counters_; }
  /// Bytes received but not yet resolved (a partial frame or magic).
  std::size_t buffered() const noexcept { return end_ - begin_; }
  const Framing& framing() const noexcept { return framing_; }

 private:
  void compact() noexcept {
    if (begin_ == 0) return;
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }

  struct IgnoreSkipped {
    void operator()(std::span<const std::uint8_t>) const noexcept {}
  };

  // Skips the n bytes at begin_.
  template <class OnSkip>
  void skip(std::size_t n, OnSkip& on_skip) {
    const std::span<const std::uint8_t> skipped(buffer_.data() + begin_, n);
    counters_.bytes_skipped += n;
    begin_ += n;  // before the call, so that a throwing handler leaves a consistent state
    if (n > 0) on_skip(skipped);
  }

  template <class OnSkip>
  void reject(OnSkip& on_skip) {
    ++counters_.frames_bad;
    skip(1, on_skip);
  }

  template <class OnFrame, class OnSkip>
  void scan(OnFrame& on_frame, OnSkip& on_skip, bool at_end) {
    const std::span<const std::uint8_t> magic = framing_.magic();
    const std::size_t header = framing_.header_size();
    const std::uint8_t* const data = buffer_.data();
    while (begin_ < end_) {
      const auto* hit = static_cast<const std::uint8_t*>(std::memchr(data + begin_, magic[0], end_ - begin_));
      const std::size_t at = hit ? static_cast<std::size_t>(hit - data) : end_;
      skip(at - begin_, on_skip);
      if (begin_ == end_) break;
      const std::size_t avail = end_ - begin_;
      if (std::memcmp(data + begin_, magic.data(), std::min(avail, magic.size())) != 0) {
        skip(1, on_skip);  // the first magic byte alone: an ordinary byte, no candidate
        continue;
      }
      if (avail < magic.size()) {  // the start of a magic at the end: wait for the rest
        if (!at_end) break;
        skip(avail, on_skip);
        break;
      }
      if (avail >= header) {
        const std::size_t size = framing_.frame_size(std::span(data + begin_, header));
        if (size < header || size > buffer_.size()) {
          reject(on_skip);
          continue;
        }
        if (avail >= size) {
          const std::span<const std::uint8_t> frame(data + begin_, size);
          if (!framing_.frame_valid(frame)) {
            reject(on_skip);
            continue;
          }
          ++counters_.frames_ok;
          begin_ += size;  // before the call, so that a throwing handler leaves a consistent state
          on_frame(frame);
          continue;
        }
      }
      if (!at_end) break;  // an incomplete candidate: wait for the rest
      reject(on_skip);     // cut off by the end of the stream
    }
  }

  Framing framing_;
  std::vector<std::uint8_t> buffer_;
  std::size_t begin_ = 0, end_ = 0;  // the unresolved bytes are buffer_[begin_, end_)
  FrameCounters counters_;
};

}  // namespace midhmi::drivers
