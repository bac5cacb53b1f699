#include "midhmi/report/svg.hpp"

#include <cmath>

#include "midhmi/report/html.hpp"

namespace midhmi::report {
namespace {

void append_extra(std::string& out, std::string_view extra) {
  if (extra.empty()) return;
  out += ' ';
  out += extra;
}

}  // namespace

SvgWriter::SvgWriter(std::string_view id, double width, double height, std::string_view title) {
  out_ = "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"" + escape_html(id) + "\" width=\"" + coord(width) +
         "\" height=\"" + coord(height) + "\" viewBox=\"0 0 " + coord(width) + " " + coord(height) +
         "\" role=\"img\" font-family=\"sans-serif\">";
  out_ += "<title>" + escape_html(title) + "</title>";
}

void SvgWriter::rect(double x, double y, double w, double h, std::string_view fill, std::string_view extra) {
  out_ += "<rect x=\"" + coord(x) + "\" y=\"" + coord(y) + "\" width=\"" + coord(std::max(w, 0.0)) + "\" height=\"" +
          coord(std::max(h, 0.0)) + "\" fill=\"" + escape_html(fill) + "\"";
  append_extra(out_, extra);
  out_ += "/>";
}

void SvgWriter::line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
                     std::string_view extra) {
  out_ += "<line x1=\"" + coord(x1) + "\" y1=\"" + coord(y1) + "\" x2=\"" + coord(x2) + "\" y2=\"" + coord(y2) +
          "\" stroke=\"" + escape_html(stroke) + "\" stroke-width=\"" + coord(width) + "\"";
  append_extra(out_, extra);
  out_ += "/>";
}

void SvgWriter::polyline(const std::vector<Point>& points, std::string_view stroke, double width,
                         std::string_view extra) {
  const std::string d = path_data(points);
  if (d.empty()) return;
  out_ += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + escape_html(stroke) + "\" stroke-width=\"" + coord(width) +
          "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  append_extra(out_, extra);
  out_ += "/>";
}

void SvgWriter::circle(double cx, double cy, double r, std::string_view fill, std::string_view extra) {
  out_ += "<circle cx=\"" + coord(cx) + "\" cy=\"" + coord(cy) + "\" r=\"" + coord(r) + "\" fill=\"" +
          escape_html(fill) + "\"";
  append_extra(out_, extra);
  out_ += "/>";
}

void SvgWriter::text(double x, double y, std::string_view content, std::string_view anchor, double size,
                     std::string_view extra) {
  out_ += "<text x=\"" + coord(x) + "\" y=\"" + coord(y) + "\" font-size=\"" + coord(size) + "\"";
  if (anchor != "start") {
    out_ += " text-anchor=\"";
    out_ += escape_html(anchor);
    out_ += '"';
  }
  append_extra(out_, extra);
  out_ += '>';
  out_ += escape_html(content);
  out_ += "</text>";
}

void SvgWriter::vertical_text(double x, double y, std::string_view content, double size) {
  out_ += "<text x=\"" + coord(x) + "\" y=\"" + coord(y) + "\" font-size=\"" + coord(size) +
          "\" text-anchor=\"middle\" transform=\"rotate(-90 " + coord(x) + " " + coord(y) + ")\">" +
          escape_html(content) + "</text>";
}

void SvgWriter::open_group(std::string_view extra, std::string_view tooltip) {
  out_ += "<g";
  append_extra(out_, extra);
  out_ += ">";
  if (!tooltip.empty()) out_ += "<title>" + escape_html(tooltip) + "</title>";
  ++open_groups_;
}

void SvgWriter::close_group() {
  if (open_groups_ == 0) return;
  out_ += "</g>";
  --open_groups_;
}

std::string SvgWriter::finish() {
  while (open_groups_ > 0) close_group();
  out_ += "</svg>";
  return std::move(out_);
}

std::string path_data(const std::vector<Point>& points) {
  std::string d;
  bool pen_down = false;
  std::size_t run = 0;  // points in the current run
  std::string last;
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      if (run == 1) d += "l0,0";  // a lone point: a dot
      pen_down = false;
      run = 0;
      continue;
    }
    const std::string xy = coord(p.x) + "," + coord(p.y);
    if (!pen_down) {
      d += "M" + xy;
      pen_down = true;
      run = 1;
    } else if (xy != last) {  // the same pixel twice draws nothing
      d += "L" + xy;
      ++run;
    }
    last = xy;
  }
  if (run == 1) d += "l0,0";
  return d;
}

}  // namespace midhmi::report
