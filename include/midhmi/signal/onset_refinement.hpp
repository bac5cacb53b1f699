#pragma once
// Label onsets from the sEMG energy: a cued recording's labels start when
// the cue was shown, the muscles a reaction time later (and relax a little
// after the rest cue). refine_onsets() moves each hold's start and end to
// where the sEMG envelope crosses halfway between the rest's level and the
// hold's, searched near the cue, and the neighbouring rests with them, so
// that the labels stay contiguous. A hold whose energy does not stand out
// from the rest (no crossing found, or a contrast below min_contrast) keeps
// its cue times. `midhmi record --refine-onsets` applies it (docs/console.md).
#include <vector>

#include "midhmi/io/recording.hpp"

namespace midhmi::signal {

/// Where and how the crossings are looked for.
struct OnsetOptions {
  double envelope_s = 0.05;      ///< the envelope: RMS over all channels in windows of this length
  double search_before_s = 0.3;  ///< a crossing may come this long before the cue...
  double search_after_s = 1.0;   ///< ...or this long after it
  double min_contrast = 2.0;     ///< the hold's median envelope over the rest's, at least
  int rest_label = 0;            ///< the rest class's index
};

/// What refine_onsets() did to each hold.
struct OnsetChange {
  std::size_t interval = 0;        ///< the hold's index in the labels
  /// How far its start and its end moved, s (positive: later than the cue).
  ///@{
  double start_shift_s = 0, end_shift_s = 0;
  ///@}
  bool refined = false;            ///< false: kept its cue times (why in `reason`)
  const char* reason = "";         ///< why it was not refined
};

/// Moves the holds' boundaries of `labels` (contiguous intervals, as a
/// guided recording writes them) to the sEMG's crossings; returns one entry per hold.
std::vector<OnsetChange> refine_onsets(const io::EmgStream& emg, io::LabelStream& labels, const OnsetOptions& options = {});

}  // namespace midhmi::signal
