#pragma once
// A small writer of one <svg> element: shapes, text and groups, every
// attribute value escaped. Plots are built on it; it knows nothing of data.
#include <string>
#include <string_view>
#include <vector>

namespace midhmi::report {

struct Point {
  double x = 0, y = 0;
};

class SvgWriter {
 public:
  /// An <svg id=...> of width x height pixels with a <title> (what a
  /// screen reader says, and the tooltip of the whole figure).
  SvgWriter(std::string_view id, double width, double height, std::string_view title);

  void rect(double x, double y, double w, double h, std::string_view fill, std::string_view extra = {});
  void line(double x1, double y1, double x2, double y2, std::string_view stroke, double width = 1,
            std::string_view extra = {});
  /// A <path> through the points; a point with a non-finite coordinate
  /// breaks the line there (no segment to it or from it).
  void polyline(const std::vector<Point>& points, std::string_view stroke, double width = 1.5,
                std::string_view extra = {});
  void circle(double cx, double cy, double r, std::string_view fill, std::string_view extra = {});
  /// Text, escaped. `anchor` is start, middle or end.
  void text(double x, double y, std::string_view content, std::string_view anchor = "start", double size = 11,
            std::string_view extra = {});
  /// Text turned 90 degrees anticlockwise about (x, y) (a y axis label).
  void vertical_text(double x, double y, std::string_view content, double size = 11);
  /// A <g> with the given attributes; `tooltip`, when given, becomes its
  /// <title>, which browsers show on hover.
  void open_group(std::string_view extra = {}, std::string_view tooltip = {});
  void close_group();

  /// Markup written as it is (<defs>, a clip path): the caller escapes.
  void raw(std::string_view markup) { out_ += markup; }

  /// The markup, </svg> included.
  std::string finish();

 private:
  std::string out_;
  int open_groups_ = 0;
};

/// The "d" attribute of a path through the points, broken at non-finite
/// points; empty when no segment remains. A lone finite point between two
/// breaks becomes a zero-length segment, which a round line cap draws as a dot.
std::string path_data(const std::vector<Point>& points);

}  // namespace midhmi::report
