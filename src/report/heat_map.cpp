#include "midhmi/report/heat_map.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/report/colours.hpp"
#include "midhmi/report/html.hpp"
#include "midhmi/report/scale.hpp"
#include "midhmi/report/svg.hpp"

namespace midhmi::report {

std::pair<double, double> heat_map_scale(const std::vector<HeatPanel>& panels, const HeatMapOptions& o) {
  std::vector<double> all;
  for (const auto& p : panels) all.insert(all.end(), p.values.begin(), p.values.end());
  Interval r = finite_range(all, {0, 1});
  bool non_negative = true;
  for (double v : all)
    if (std::isfinite(v) && v < 0) non_negative = false;
  if (non_negative && r.lo > 0) r.lo = 0;
  return {std::isnan(o.vmin) ? r.lo : o.vmin, std::isnan(o.vmax) ? r.hi : o.vmax};
}

std::string heat_map(const std::string& id, const std::string& title, const std::vector<HeatPanel>& panels,
                     const HeatMapOptions& o) {
  if (o.rows < 1 || o.cols < 1) throw ConfigError("heat_map '" + id + "': the grid must have at least one cell");
  for (const auto& p : panels)
    if (p.values.size() != std::size_t(o.rows) * std::size_t(o.cols))
      throw ConfigError("heat_map '" + id + "': panel '" + p.title + "' has " + std::to_string(p.values.size()) +
                        " values for a " + std::to_string(o.rows) + " x " + std::to_string(o.cols) + " grid");
  const auto [lo, hi] = heat_map_scale(panels, o);
  const double pw = o.cols * o.cell, ph = o.rows * o.cell;
  const double gap_x = 18, gap_y = 30, top = 30, left = 8;
  const int per_row = std::max(1, std::min(o.panels_per_row, int(panels.size())));
  const int panel_rows = panels.empty() ? 0 : (int(panels.size()) + per_row - 1) / per_row;
  const double bar_h = 46;
  const double width = std::max(left + per_row * (pw + gap_x), 320.0);
  const double height = top + panel_rows * (ph + gap_y) + bar_h;
  SvgWriter svg(id, width, height, title);
  svg.text(left, 16, title, "start", 13, "font-weight=\"bold\"");
  const double span = hi > lo ? hi - lo : 1.0;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const double x0 = left + double(k % std::size_t(per_row)) * (pw + gap_x);
    const double y0 = top + double(k / std::size_t(per_row)) * (ph + gap_y) + 14;
    svg.text(x0, y0 - 4, panels[k].title, "start", 10);
    svg.open_group("class=\"panel\"");
    std::string cells;
    for (int r = 0; r < o.rows; ++r)
      for (int c = 0; c < o.cols; ++c) {
        const double v = panels[k].values[std::size_t(r) * std::size_t(o.cols) + std::size_t(c)];
        const double f = std::isfinite(v) ? (v - lo) / span : std::numeric_limits<double>::quiet_NaN();
        cells += "<rect x=\"" + coord(x0 + c * o.cell) + "\" y=\"" + coord(y0 + r * o.cell) + "\" width=\"" +
                 coord(o.cell) + "\" height=\"" + coord(o.cell) + "\" fill=\"" + sequential_colour(f) + "\"><title>ch " +
                 std::to_string(r * o.cols + c + 1) + ": " + format_value(v, 3) + "</title></rect>";
      }
    svg.raw(cells);
    svg.rect(x0, y0, pw, ph, "none", "stroke=\"#444\" stroke-width=\"0.5\"");
    svg.close_group();
  }
  // Colour bar under the panels.
  const double by = top + panel_rows * (ph + gap_y) + 4, bw = 200, bh = 10;
  svg.open_group("class=\"colour-bar\"");
  const int steps = 20;
  for (int i = 0; i < steps; ++i)
    svg.rect(left + bw * i / steps, by, bw / steps + 0.3, bh, sequential_colour((i + 0.5) / steps));
  svg.rect(left, by, bw, bh, "none", "stroke=\"#444\" stroke-width=\"0.5\"");
  const auto ticks = nice_ticks({lo, hi}, 4);
  const double spacing = ticks.size() > 1 ? ticks[1] - ticks[0] : span;
  for (double t : ticks) {
    const double x = left + bw * (t - lo) / span;
    svg.line(x, by + bh, x, by + bh + 3, "#444");
    svg.text(x, by + bh + 14, tick_label(t, spacing), "middle", 10);
  }
  if (!o.unit.empty()) svg.text(left + bw + 10, by + bh, o.unit, "start", 10);
  svg.close_group();
  return svg.finish();
}

}  // namespace midhmi::report
