#include "midhmi/report/timeline.hpp"

#include <algorithm>

#include "midhmi/report/axes.hpp"
#include "midhmi/report/colours.hpp"
#include "midhmi/report/html.hpp"
#include "midhmi/report/svg.hpp"

namespace midhmi::report {

std::vector<Band> bands_from_steps(const std::vector<double>& t, const std::vector<int>& values, double t_end) {
  std::vector<Band> bands;
  const std::size_t n = std::min(t.size(), values.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double next = i + 1 < n ? t[i + 1] : std::max(t_end, t[i]);
    if (!bands.empty() && bands.back().category == values[i] && bands.back().t1 == t[i])
      bands.back().t1 = next;
    else
      bands.push_back({t[i], next, values[i]});
  }
  return bands;
}

std::string timeline(const std::string& id, const std::string& title, const std::vector<TimelineRow>& rows,
                     const std::vector<std::string>& categories, Interval domain, const TimelineOptions& o) {
  Margins m;
  m.left = 130;
  m.top = 30;
  m.bottom = 40 + 18;  // the axis, then one line of legend
  const double gap = 6;
  const double height = m.top + double(rows.size()) * (o.row_height + gap) + m.bottom;
  PlotArea a = make_area(o.width, height, m, domain, {0, 1});
  SvgWriter svg(id, o.width, height, title);
  svg.text(8, 16, title, "start", 13, "font-weight=\"bold\"");
  // The axes' grid behind the bands; the y scale is not used (rows are categories).
  a.y_domain = {0, 0};
  draw_axes(svg, a, o.x_label, "");
  const double min_width = 0.1;
  auto colour = [&](int k) {
    return std::size_t(k) < o.colours.size() ? o.colours[std::size_t(k)] : class_colour(k);
  };
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = a.top() + gap / 2 + double(r) * (o.row_height + gap);
    svg.text(a.left() - 8, y + o.row_height / 2 + 4, rows[r].name, "end", 11);
    svg.open_group("class=\"timeline-row\"");
    for (const auto& b : rows[r].bands) {
      if (b.category < 0) continue;
      const double x0 = std::max(a.sx(b.t0), a.left()), x1 = std::min(a.sx(b.t1), a.right());
      if (x1 - x0 < min_width) continue;
      const std::string name = std::size_t(b.category) < categories.size() ? categories[std::size_t(b.category)]
                                                                            : std::to_string(b.category);
      svg.raw("<rect x=\"" + coord(x0) + "\" y=\"" + coord(y) + "\" width=\"" + coord(x1 - x0) + "\" height=\"" +
              coord(o.row_height) + "\" fill=\"" + escape_html(colour(b.category)) + "\"><title>" + escape_html(name) + " " +
              format_fixed(b.t0, 2) + "-" + format_fixed(b.t1, 2) + " s</title></rect>");
    }
    svg.close_group();
  }
  // Legend: one swatch per class, in a line under the axis.
  svg.open_group("class=\"legend\"");
  double lx = a.left();
  const double ly = height - 12;
  for (std::size_t k = 0; k < categories.size(); ++k) {
    svg.rect(lx, ly - 9, 12, 10, colour(int(k)), "stroke=\"#666\" stroke-width=\"0.5\"");
    svg.text(lx + 16, ly, categories[k], "start", 11);
    lx += 28 + 6.5 * double(categories[k].size());
  }
  svg.close_group();
  return svg.finish();
}

}  // namespace midhmi::report
