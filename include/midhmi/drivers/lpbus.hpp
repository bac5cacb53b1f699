#pragma once
// LP-BUS frames of the LPMS-B2 (docs/protocols.md, "LP-BUS"):
//
//   0x3A | id u16 | command u16 | length u16 | payload | checksum u16 | 0x0D 0x0A
//
// little-endian; the checksum is the low 16 bits of id + command + length
// (as 16-bit numbers, as LP-Research's own code adds them) plus every
// payload byte. This header has the frame and command encoders, the data
// frame codec and the streaming Parser; lpbus_config.hpp has the
// configuration register and the payload layout.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "midhmi/drivers/frame_sync.hpp"
#include "midhmi/drivers/callable_feeds.hpp"
#include "midhmi/drivers/lpbus_config.hpp"

namespace midhmi::drivers::lpbus {

inline constexpr std::uint8_t kStart = 0x3A;  ///< every frame's first byte, ':'
inline constexpr std::size_t kHeaderSize = 7;  ///< start, id, command, length
inline constexpr std::size_t kOverhead = 11;   ///< header + checksum + 0x0D 0x0A
inline constexpr std::uint16_t kDefaultSensorId = 1;  ///< the sensor id the LPMS-B2 uses out of the box
/// The parser's default cap on a frame's payload. The largest frame the
/// LPMS-B2 sends is a float32 data frame with every field, 108 bytes;
/// LP-Research's parsers use 512-byte buffers.
inline constexpr std::size_t kDefaultMaxPayload = 512;

/// The checksum of a frame with these fields.
std::uint16_t checksum(std::uint16_t id, std::uint16_t command, std::span<const std::uint8_t> payload) noexcept;

/// Writes one frame into `out` and returns its size (payload + 11).
/// ConfigError when the payload exceeds 65535 bytes or `out` is too small.
std::size_t encode_frame(std::uint16_t id, std::uint16_t command, std::span<const std::uint8_t> payload,
                         std::span<std::uint8_t> out);
/// One frame as a new vector; ConfigError when the payload exceeds 65535 bytes.
std::vector<std::uint8_t> encode_frame(std::uint16_t id, std::uint16_t command, std::span<const std::uint8_t> payload = {});

// The commands that set up streaming, byte-exact as the sensor expects them.
/// GOTO_COMMAND_MODE: the sensor stops streaming and accepts settings.
std::vector<std::uint8_t> goto_command_mode(std::uint16_t id = kDefaultSensorId);
/// GOTO_STREAM_MODE: the sensor streams data frames.
std::vector<std::uint8_t> goto_stream_mode(std::uint16_t id = kDefaultSensorId);
/// SET_TRANSMIT_DATA with the register's field bits (uint32 payload).
std::vector<std::uint8_t> set_transmit_data(std::uint32_t output_bits, std::uint16_t id = kDefaultSensorId);
/// SET_STREAM_FREQ in Hz (uint32); ConfigError unless one of kStreamFrequencies.
std::vector<std::uint8_t> set_stream_frequency(std::uint32_t hz, std::uint16_t id = kDefaultSensorId);
/// SET_LPBUS_DATA_MODE: uint32 1 for 16-bit integers, 0 for float32.
std::vector<std::uint8_t> set_data_mode(bool sixteen_bit, std::uint16_t id = kDefaultSensorId);
/// The five in order: command mode, transmit data, stream frequency, data
/// mode, stream mode. ConfigError when the register's frequency code is 7.
std::vector<std::uint8_t> streaming_setup(const Config& config, std::uint16_t id = kDefaultSensorId);

/// One decoded data frame, in SI units.
struct Sample {
  std::uint16_t sensor_id = kDefaultSensorId;  ///< the id in the frame
  std::uint32_t timestamp_ticks = 0;  ///< the sensor's counter of 2.5 ms ticks
  double timestamp_s = 0.0;           ///< timestamp_ticks * 0.0025
  Config config;                      ///< the layout it was decoded with: has() says which fields are set
  std::array<double, kValueCount> values{};  ///< SI, in payload order (value_offset); 0 where absent

  bool has(Field f) const noexcept { return config.has(f); }  ///< the frame carries field `f`
  /// The values of field `f` (info(f).components of them), SI units; zeros when absent.
  std::span<const double> get(Field f) const noexcept { return {values.data() + value_offset(f), info(f).components}; }
  /// The values of field `f` (info(f).components of them), SI units; zeros when absent.
  std::span<double> get(Field f) noexcept { return {values.data() + value_offset(f), info(f).components}; }
};

/// A data frame's payload decoded with `config`; InputError naming both
/// lengths when the payload does not have the configuration's size.
Sample decode_data(std::span<const std::uint8_t> payload, const Config& config, std::uint16_t id = kDefaultSensorId);
/// The same without exceptions, for the parser: false on a length mismatch.
bool decode_data(std::span<const std::uint8_t> payload, const Config& config, std::uint16_t id, Sample& out) noexcept;
/// The payload the sensor would send for `sample` (its timestamp_ticks and
/// the values of the fields `config` enables). 16-bit values are rounded to
/// the nearest step and saturate at the int16 range.
std::vector<std::uint8_t> encode_data(const Sample& sample, const Config& config);

/// A good frame, as the parser hands it out.
struct Frame {
  std::uint16_t sensor_id;  ///< the id in the frame
  std::uint16_t command;  ///< the command number (9: a data frame)
  std::span<const std::uint8_t> payload;  ///< valid during the callback only
};

/// Where the parser gets the data layout from, and its limits.
struct ParserOptions {
  /// The sensor's configuration register; absent, the parser waits for a
  /// GET_CONFIG reply in the stream (data frames before it are undecoded).
  std::optional<Config> config;
  /// Adopt the register of every GET_CONFIG reply (4-byte payload) seen.
  bool follow_config_replies = true;
  /// Frames announcing a longer payload are rejected as false starts.
  std::size_t max_payload = kDefaultMaxPayload;
};

/// What the LP-BUS parser saw.
struct ParserCounters : FrameCounters {
  std::uint64_t data_frames = 0;         ///< good frames of command 9
  std::uint64_t data_undecoded = 0;      ///< of those: no configuration yet, or a payload of the wrong size
  std::uint64_t frames_lost = 0;         ///< missing data frames, from timestamp gaps at the stream frequency
  std::uint64_t timestamp_anomalies = 0; ///< a timestamp not after the previous one (sensor reset)
};

/// The streaming LP-BUS parser: feed it byte chunks of any size.
/// Lost frames: between consecutive decoded samples the timestamp should
/// advance by 400 / stream_hz ticks; a gap of g ticks counts
/// round(g / step) - 1 lost frames. No allocation after construction.
class Parser : public CallableFeeds<Parser, Sample> {
 public:
  /// Receives good frames and decoded samples.
  class Sink {
   public:
    virtual ~Sink() = default;
    virtual void on_frame(const Frame&) {}   ///< every good frame, data or not
    virtual void on_sample(const Sample&) {} ///< every decoded data frame, after on_frame
  };

  /// The buffer is sized once, to the payload cap.
  explicit Parser(ParserOptions options = {});

  /// Bytes of a stream, in chunks of any size.
  void feed(std::span<const std::uint8_t> bytes, Sink& sink);
  /// The end of the stream (frames cut off by it are counted bad).
  void finish(Sink& sink);
  // feed(bytes, f) and finish(f) with a callable f, from CallableFeeds.
  using CallableFeeds<Parser, Sample>::feed;
  using CallableFeeds<Parser, Sample>::finish;

  ParserCounters counters() const noexcept;  ///< since construction
  /// The data layout in use; none until given or a GET_CONFIG reply arrives.
  const std::optional<Config>& config() const noexcept { return config_; }
  /// Sets the data layout (a register read elsewhere).
  void set_config(const Config& config) noexcept { config_ = config; }

  /// The frame format for FrameSync: what the parser resynchronises on. Public
  /// so that a layer above can recognise these frames too (auth::Verifier counts
  /// plain frames arriving where only authenticated ones belong).
  struct Framing {
    std::size_t max_payload;  ///< bytes; longer announced payloads are false starts
    std::span<const std::uint8_t> magic() const noexcept { return {&kStart, 1}; }  ///< the start byte
    std::size_t header_size() const noexcept { return kHeaderSize; }  ///< bytes: start, id, command, length
    /// Header, the largest payload, checksum and end bytes.
    std::size_t max_frame_size() const noexcept { return max_payload + kOverhead; }
    /// The whole frame's size from its header.
    std::size_t frame_size(std::span<const std::uint8_t> header) const noexcept;
    /// Whether the checksum and end bytes of a complete candidate are right.
    bool frame_valid(std::span<const std::uint8_t> frame) const noexcept;
  };

 private:
  friend CallableFeeds<Parser, Sample>;
  template <class F>
  struct Adapter : Sink {
    explicit Adapter(F& f) : f_(f) {}
    void on_sample(const Sample& s) override { f_(s); }
    F& f_;
  };

  void on_frame(std::span<const std::uint8_t> bytes, Sink& sink);
  void count_loss(const Sample& s) noexcept;

  ParserOptions options_;
  std::optional<Config> config_;
  FrameSync<Framing> sync_;
  ParserCounters counters_;
  Sample sample_;  // reused for every frame
  std::optional<std::uint32_t> last_ticks_;
};

}  // namespace midhmi::drivers::lpbus
