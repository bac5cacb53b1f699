#pragma once
// Windows over an aligned session: length and step in seconds, converted
// with the stream's rate (the paper's 75 ms / 37.5 ms are 150 / 75 samples
// at 2 kHz and 15 / 8 at 200 Hz). A window's force label is the mean force
// in it, its gesture label the label at its centre; windows that straddle a
// label change can be left out, and windows touching an invalid sample
// (a gap) are marked.
#include <cmath>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::signal {

struct AlignedSession;

/// Window length and step in seconds (the paper's 75 ms and 37.5 ms).
struct WindowTiming {
  /// Seconds.
  double length_s = 0.075;
  /// Seconds.
  double step_s = 0.0375;
};

/// Window length and step in samples.
struct WindowSamples {
  /// Length and step, samples.
  ///@{
  int length = 150, step = 75;
  ///@}
};

/// Samples per window and per step at rate_hz, rounded to the nearest
/// sample (halves up); ConfigError for windows shorter than a sample.
inline WindowSamples window_samples(const WindowTiming& w, double rate_hz) {
  const long length = std::lround(w.length_s * rate_hz), step = std::lround(w.step_s * rate_hz);
  if (length < 1 || step < 1)
    throw ConfigError("window of " + std::to_string(w.length_s) + " s with step " + std::to_string(w.step_s) +
                      " s is shorter than one sample at " + std::to_string(rate_hz) + " Hz");
  return {int(length), int(step)};
}

/// One window of an aligned session, with its labels.
struct Window {
  std::size_t first = 0;   ///< index of the window's first sample
  double t_end = 0;        ///< time of its last sample (when a live decoder has it)
  int gesture = -1;        ///< label at the centre sample
  double force = 0;        ///< mean force over the window (0 without a force stream)
  bool straddles = false;  ///< the label changes inside the window
  bool valid = true;       ///< no sample in a gap
};

/// Which windows to cut, and which to leave out.
struct WindowOptions {
  /// Length and step.
  WindowSamples samples;
  /// Leave out windows whose label changes inside.
  bool exclude_straddling = false;
  /// Leave out windows touching an invalid sample (a gap).
  bool exclude_invalid = true;
  bool exclude_unlabelled = true;  ///< windows whose centre has no label
};

/// The windows of a session, in time order, starting at sample 0 and then
/// every `step` samples while a whole window fits.
std::vector<Window> make_windows(const AlignedSession& s, const WindowOptions& o);

}  // namespace midhmi::signal
