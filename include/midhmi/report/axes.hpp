#pragma once
// The frame of a plot: where the data area sits inside the <svg>, the two
// scales onto it, and the axes drawn around it (ticks, grid, labels).
#include <string>

#include "midhmi/report/scale.hpp"
#include "midhmi/report/svg.hpp"

namespace midhmi::report {

/// Room around the data area for tick labels, axis labels and a title.
struct Margins {
  double left = 56, right = 16, top = 28, bottom = 40;
};

struct PlotArea {
  double x = 0, y = 0, width = 0, height = 0;  ///< the data area, in SVG pixels
  LinearScale sx, sy;                          ///< data -> pixels (sy: up is smaller y)
  Interval x_domain, y_domain;
  double left() const noexcept { return x; }
  double right() const noexcept { return x + width; }
  double top() const noexcept { return y; }
  double bottom() const noexcept { return y + height; }
  Point at(double vx, double vy) const noexcept { return {sx(vx), sy(vy)}; }
};

/// The data area of an svg of `width` x `height` with `margins`, mapping
/// `x_domain` x `y_domain` onto it. With `equal_aspect`, one data unit is
/// the same number of pixels on both axes (a trajectory keeps its shape):
/// the shorter domain is widened about its centre until it fits.
PlotArea make_area(double width, double height, const Margins& margins, Interval x_domain, Interval y_domain,
                   bool equal_aspect = false);

/// Grid lines, tick marks and labels on the left and bottom, the frame,
/// and the axis labels.
void draw_axes(SvgWriter& svg, const PlotArea& area, const std::string& x_label, const std::string& y_label);

}  // namespace midhmi::report
