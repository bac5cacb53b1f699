#include "midhmi/report/axes.hpp"

#include <algorithm>

namespace midhmi::report {

PlotArea make_area(double width, double height, const Margins& m, Interval xd, Interval yd, bool equal_aspect) {
  PlotArea a;
  a.x = m.left;
  a.y = m.top;
  a.width = std::max(width - m.left - m.right, 1.0);
  a.height = std::max(height - m.top - m.bottom, 1.0);
  if (!(xd.hi > xd.lo)) xd = {xd.lo - 0.5, xd.lo + 0.5};
  if (!(yd.hi > yd.lo)) yd = {yd.lo - 0.5, yd.lo + 0.5};
  if (equal_aspect) {
    const double px_per_unit = std::min(a.width / xd.span(), a.height / yd.span());
    const double xw = a.width / px_per_unit, yw = a.height / px_per_unit;
    const double xc = 0.5 * (xd.lo + xd.hi), yc = 0.5 * (yd.lo + yd.hi);
    xd = {xc - xw / 2, xc + xw / 2};
    yd = {yc - yw / 2, yc + yw / 2};
  }
  a.x_domain = xd;
  a.y_domain = yd;
  a.sx = {xd.lo, xd.hi, a.left(), a.right()};
  a.sy = {yd.lo, yd.hi, a.bottom(), a.top()};
  return a;
}

void draw_axes(SvgWriter& svg, const PlotArea& a, const std::string& x_label, const std::string& y_label) {
  const auto xt = nice_ticks(a.x_domain, std::max(2, int(a.width / 90)));
  const auto yt = nice_ticks(a.y_domain, std::max(2, int(a.height / 45)));
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : a.x_domain.span();
  const double ys = yt.size() > 1 ? yt[1] - yt[0] : a.y_domain.span();
  svg.open_group("class=\"axes\"");
  for (double v : xt) {
    const double px = a.sx(v);
    svg.line(px, a.top(), px, a.bottom(), "#e6e6e6");
    svg.line(px, a.bottom(), px, a.bottom() + 4, "#444");
    svg.text(px, a.bottom() + 15, tick_label(v, xs), "middle", 10);
  }
  for (double v : yt) {
    const double py = a.sy(v);
    svg.line(a.left(), py, a.right(), py, "#e6e6e6");
    svg.line(a.left() - 4, py, a.left(), py, "#444");
    svg.text(a.left() - 6, py + 3.5, tick_label(v, ys), "end", 10);
  }
  svg.rect(a.left(), a.top(), a.width, a.height, "none", "stroke=\"#444\" stroke-width=\"1\"");
  if (!x_label.empty()) svg.text(a.left() + a.width / 2, a.bottom() + 32, x_label, "middle", 11);
  if (!y_label.empty()) svg.vertical_text(a.left() - 42, a.top() + a.height / 2, y_label, 11);
  svg.close_group();
}

}  // namespace midhmi::report
