#pragma once
// Data augmentation of the training windows (docs/training.md): what changes
// between sessions and people, drawn afresh for every window of every
// epoch. Each kind has its own switch and is off by default:
// - gain: each channel's amplitude times exp(N(0, sd)) (electrode contact,
//   skin, a stronger or weaker person);
// - noise: white noise added per channel at a signal-to-noise ratio (dB)
//   relative to the channel's RMS in the window;
// - time shift: the window starts up to +-shift_s earlier or later (where
//   the shifted window keeps one label and lies in the session);
// - electrode shift: the armband turned around the arm by up to
//   +-electrodes, a fractional rotation of each ring of the recording's
//   `layout` ("rows x columns", the columns around the arm: "1x8" for the
//   MYO, "4x16" for the armband) by linear interpolation between
//   neighbours;
// - gain field: a gain that varies smoothly around the arm, exp(f(angle))
//   with f a random trigonometric polynomial of the first three harmonics
//   (sd of f at every angle: the option), the same on every ring. People
//   differ less by independent electrodes than by how strong the muscles
//   are under each part of the armband: a stronger finger flexor raises
//   the gain of every electrode above it, which moves one grasp's pattern
//   towards another's (CG towards SG, SG towards LP) the way independent
//   per-channel gains do not.
// The draws come from a stream of their own, seeded from the training seed
// and drawn in window order on the calling thread: the same seed gives the
// same windows at every thread count, and with every kind off nothing is
// drawn and the windows are the recordings' own.
#include <cstdint>
#include <string>
#include <vector>

#include "midhmi/core/random.hpp"
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/train/dataset.hpp"

namespace midhmi::train {

struct AugmentOptions {
  double gain_sd = 0.0;           ///< sd of the natural log of each channel's gain (0: off)
  double noise_snr_db = 0.0;      ///< SNR of the added noise in dB (0: off)
  double shift_s = 0.0;           ///< largest time shift of a window (0: off)
  double electrode_shift = 0.0;   ///< largest rotation around the arm, in electrodes (0: off)
  double gain_field_sd = 0.0;     ///< sd of the natural log of the gain field around the arm (0: off)
  bool active() const noexcept {
    return gain_sd > 0 || noise_snr_db != 0 || shift_s > 0 || electrode_shift > 0 || gain_field_sd > 0;
  }
  /// Whether a kind needs the recording's electrode `layout` (its rings).
  bool needs_layout() const noexcept { return electrode_shift > 0 || gain_field_sd > 0; }
  /// ConfigError naming the option with a value out of range.
  void validate() const;
};

/// Rings of an electrode layout: `rows` rings of `columns` electrodes
/// around the arm, channel = row * columns + column.
struct RingLayout {
  int rows = 1, columns = 0;
};
/// From a recording's layout string ("4x16"); InputError naming `source`
/// when it is empty, malformed or does not hold `channels` electrodes.
RingLayout ring_layout(const std::string& layout, int channels, const std::string& source);

/// y = x rotated by `electrodes` (fractional) around every ring: column j
/// takes the value between columns j - electrodes rounded down and up.
/// x, y: C x T windows.
void rotate_rings(const nn::Mat<float>& x, const RingLayout& rings, double electrodes, nn::Mat<float>& y);

/// Harmonics of the gain field around the arm: with 3 its narrowest bumps
/// span a sixth of the ring (60°), about a muscle group's reach on the
/// skin, and it stays below the Nyquist limit of the MYO's 8 electrodes.
inline constexpr int kGainFieldHarmonics = 3;

/// Natural log of the gain field at every column of a ring of `columns`:
/// sum over k = 1..K of a_k cos(k theta) + b_k sin(k theta), theta the
/// column's angle, a and b the 2K `coefficients` (a_1, b_1, a_2, ...).
void gain_field(const double* coefficients, int columns, double* log_gain);

class Augmenter {
 public:
  Augmenter(const AugmentOptions& options, std::uint64_t seed, double rate_hz);

  bool active() const noexcept { return o_.active(); }
  /// fill_batch() with every window augmented (windows[begin, end) into
  /// batch slots 0 ..); the same draws for the same calls in the same order.
  void fill_batch(const std::vector<WindowRef>& windows, std::size_t begin, std::size_t end, const nn::train::BatchLayout& layout,
                  nn::Mat<float>& emg, nn::Mat<float>& quat);

 private:
  AugmentOptions o_;
  Rng rng_;
  int max_shift_ = 0;
  nn::Mat<float> window_, rotated_;
  io::Rows<float> rows_;  // the session rows a window and its shifts can reach
  std::vector<double> log_gain_;
};

}  // namespace midhmi::train
