#pragma once
// Heat maps as small multiples: several panels of the same grid (an
// electrode array, rows x columns), one colour scale for all of them so
// that panels compare, and a colour bar.
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace midhmi::report {

struct HeatPanel {
  std::string title;          ///< above the panel, e.g. "CG  42.0 s"
  std::vector<double> values; ///< rows x cols, row-major; NaN: no value (drawn grey)
};

struct HeatMapOptions {
  int rows = 1, cols = 1;
  double cell = 9;            ///< pixels per cell
  int panels_per_row = 4;
  std::string unit;           ///< on the colour bar, e.g. "µV RMS"
  /// The colour scale; NaN: from the finite values of all panels (lo from 0
  /// when every value is non-negative, as an energy is).
  double vmin = std::numeric_limits<double>::quiet_NaN(), vmax = std::numeric_limits<double>::quiet_NaN();
};

/// The colour scale the panels will use (see HeatMapOptions).
std::pair<double, double> heat_map_scale(const std::vector<HeatPanel>& panels, const HeatMapOptions& options);

/// The <svg id=...>: panels left to right, then the next row; each cell a
/// <rect> with its value as a tooltip. ConfigError when a panel's values
/// are not rows x cols.
std::string heat_map(const std::string& id, const std::string& title, const std::vector<HeatPanel>& panels,
                     const HeatMapOptions& options);

}  // namespace midhmi::report
