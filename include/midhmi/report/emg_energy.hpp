#pragma once
// The sEMG energy map (the paper's Fig. 12): the RMS of each channel over
// a short stretch of the session, laid out as the electrode array (4 x 16
// for the 64-channel armband), at several moments of the session.
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"

namespace midhmi::report {

struct GridShape {
  int rows = 1, cols = 1;
};

/// The recording's "rows x columns" layout ("4x16", "4 x 16") when it
/// accounts for every channel; otherwise one row of all channels, which
/// shows the energy without claiming a geometry.
GridShape grid_shape(const std::string& layout, int channels);

/// Each channel's RMS over the samples in [t_from, t_to), its mean over the
/// same samples removed first (raw sEMG can sit on an offset, which is no
/// muscle energy). NaN for every channel when the stretch holds no sample.
std::vector<double> channel_rms(const io::EmgStream& emg, double t_from, double t_to);

/// One moment of the map: where, and what is shown there.
struct EnergyMoment {
  double t_from = 0, t_to = 0;
  std::string label;  ///< e.g. "CG 42.0 s"
};

/// The moments to show: the middle second (or middle half, when shorter)
/// of each labelled interval, evenly thinned to at most `max_panels`; with
/// no labels, `max_panels` evenly spaced seconds of the session.
std::vector<EnergyMoment> energy_moments(const io::Recording& recording, std::size_t max_panels);

}  // namespace midhmi::report
