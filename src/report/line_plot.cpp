#include "midhmi/report/line_plot.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/report/colours.hpp"
#include "midhmi/report/html.hpp"

namespace midhmi::report {
namespace {

bool any_finite_point(const std::vector<Series>& series) {
  for (const auto& s : series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) return true;
  return false;
}

Interval range_of(const std::vector<Series>& series, bool x) {
  std::optional<Interval> r;
  for (const auto& s : series) {
    // Only points whose both coordinates are finite take part: a NaN y must
    // not stretch the x axis to a time where nothing is drawn.
    std::vector<double> v;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) v.push_back(x ? s.x[i] : s.y[i]);
    if (v.empty()) continue;
    const Interval i = finite_range(v);
    r = r ? merge(*r, i) : i;
  }
  return r.value_or(Interval{0, 1});
}

}  // namespace

PlotArea line_plot_area(const std::vector<Series>& series, const LinePlotOptions& o) {
  const Interval xd = o.x_domain.value_or(range_of(series, true));
  const Interval yd = o.y_domain.value_or(padded(range_of(series, false), 0.05));
  return make_area(o.width, o.height, o.margins, xd, yd, o.equal_aspect);
}

std::string line_plot(const std::string& id, const std::string& title, const std::vector<Series>& series,
                      const LinePlotOptions& o) {
  for (const auto& s : series)
    if (s.x.size() != s.y.size())
      throw ConfigError("line_plot '" + id + "': series '" + s.name + "' has " + std::to_string(s.x.size()) +
                        " x values and " + std::to_string(s.y.size()) + " y values");
  const PlotArea a = line_plot_area(series, o);
  SvgWriter svg(id, o.width, o.height, title);
  svg.text(a.left(), 16, title, "start", 13, "font-weight=\"bold\"");
  draw_axes(svg, a, o.x_label, o.y_label);
  // The clip rectangle's id is unique on the page because the plot's id is.
  const std::string clip = "clip-" + id;
  svg.raw("<defs><clipPath id=\"" + escape_html(clip) + "\"><rect x=\"" + coord(a.left()) + "\" y=\"" +
          coord(a.top()) + "\" width=\"" + coord(a.width) + "\" height=\"" + coord(a.height) +
          "\"/></clipPath></defs>");
  if (!any_finite_point(series)) svg.text(a.left() + a.width / 2, a.top() + a.height / 2, "no data", "middle", 12);
  svg.open_group("class=\"series\" clip-path=\"url(#" + escape_html(clip) + ")\"");
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const std::string colour = s.colour.empty() ? series_colour(int(k)) : s.colour;
    std::vector<Point> pts;
    pts.reserve(s.step ? 2 * s.x.size() : s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
      if (!ok) {
        pts.push_back({NAN, NAN});
        continue;
      }
      const Point p = a.at(s.x[i], s.y[i]);
      // A step holds the previous value up to this x, then jumps.
      if (s.step && !pts.empty() && std::isfinite(pts.back().y)) pts.push_back({p.x, pts.back().y});
      pts.push_back(p);
    }
    svg.open_group("class=\"series-line\"", s.name);
    svg.polyline(pts, colour, s.width, s.dashed ? "stroke-dasharray=\"5 3\"" : "");
    if (s.mark_start) {
      for (const auto& p : pts)
        if (std::isfinite(p.x) && std::isfinite(p.y)) {
          svg.circle(p.x, p.y, 3.5, colour, "stroke=\"#fff\" stroke-width=\"1\"");
          break;
        }
    }
    svg.close_group();
  }
  svg.close_group();
  // Legend: along the top right, one entry per named series.
  double lx = a.right();
  svg.open_group("class=\"legend\"");
  for (std::size_t k = series.size(); k-- > 0;) {
    if (!o.legend || series[k].name.empty()) continue;
    const double w = 34 + 6.6 * double(series[k].name.size());
    lx -= w;
    const std::string colour = series[k].colour.empty() ? series_colour(int(k)) : series[k].colour;
    svg.line(lx, 12, lx + 18, 12, colour, 2.5, series[k].dashed ? "stroke-dasharray=\"5 3\"" : "");
    svg.text(lx + 22, 16, series[k].name, "start", 11);
  }
  svg.close_group();
  return svg.finish();
}

}  // namespace midhmi::report
