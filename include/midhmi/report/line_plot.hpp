#pragma once
// Line plots: one or more series against a shared x axis (time, or a
// position coordinate), with axes, ticks and a legend.
#include <optional>
#include <string>
#include <vector>

#include "midhmi/report/axes.hpp"

namespace midhmi::report {

struct Series {
  std::string name;            ///< in the legend
  std::vector<double> x, y;    ///< same length; a NaN in either breaks the line
  std::string colour;          ///< "#rrggbb"; empty: series_colour(index)
  double width = 1.5;
  bool dashed = false;
  /// Held from each point to the next (a command that changes in steps),
  /// rather than a straight line between them.
  bool step = false;
  /// A dot at the first point (where a trajectory starts).
  bool mark_start = false;
};

struct LinePlotOptions {
  double width = 900, height = 260;
  Margins margins;
  std::string x_label, y_label;
  /// Fixed domains; by default the finite range of every series (y padded by 5 %).
  std::optional<Interval> x_domain, y_domain;
  bool equal_aspect = false;  ///< one data unit the same length on both axes
  bool legend = true;         ///< off where the page gives one legend for several plots
};

/// The data area a plot with these options and series will use (tests and
/// callers that overlay marks on it).
PlotArea line_plot_area(const std::vector<Series>& series, const LinePlotOptions& options);

/// The <svg id=...> of the plot. Points outside a fixed domain are clipped
/// to the data area. With no finite point at all, the axes are drawn with
/// the text "no data".
std::string line_plot(const std::string& id, const std::string& title, const std::vector<Series>& series,
                      const LinePlotOptions& options);

}  // namespace midhmi::report
