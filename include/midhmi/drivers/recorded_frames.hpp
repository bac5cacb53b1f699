#pragma once
// The frames a recording's devices would have sent, one stream at a time,
// produced lazily in send order (so a long recording is never held twice
// in memory): the sEMG as armband-stream frames, an IMU as LP-BUS data
// frames behind one GET_CONFIG reply that announces their layout. The
// encoders of `midhmi replay`, beside the parsers that read them back.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"

namespace midhmi::drivers {

struct RecordedFrame {
  double send_t = 0;    ///< recording time at which a device sends it: its last sample's
  double first_t = 0;   ///< time of its first sample
  long index = -1;      ///< data frame index within the stream (-1: a setup frame)
  std::vector<std::uint8_t> bytes;
};

class FrameGenerator {
 public:
  virtual ~FrameGenerator() = default;
  virtual bool done() const noexcept = 0;
  /// The next frame's send time (done() must be false).
  virtual double next_send_t() const noexcept = 0;
  /// Writes the next frame into `f` (reusing its storage) and moves on.
  virtual void next(RecordedFrame& f) = 0;
  /// Data frames in the whole stream.
  virtual long data_frames() const noexcept = 0;
};

/// Frames of `block` samples (fewer where the recording's timestamps leave
/// the sample grid, so that every sample keeps its own time), float32 so
/// the values arrive bit for bit. InputError for negative times.
std::unique_ptr<FrameGenerator> emg_frames(const io::EmgStream& s, int block, const std::string& name);

/// One LP-BUS frame per sample: gyroscope, accelerometer and quaternion as
/// far as the stream has them, float32, at the stream's rate (one of the
/// LP-BUS frequencies; InputError otherwise). Timestamps are rounded to the
/// sensor's 2.5 ms ticks.
std::unique_ptr<FrameGenerator> lpbus_frames(const io::ImuStream& s, const std::string& name);

}  // namespace midhmi::drivers
