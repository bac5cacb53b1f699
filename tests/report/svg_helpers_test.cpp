// The SVG helpers of the report: values land on the right pixels, text is
// escaped, NaN breaks lines rather than drawing them to zero.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>

#include "midhmi/core/error.hpp"
#include "midhmi/report/axes.hpp"
#include "midhmi/report/colours.hpp"
#include "midhmi/report/downsample.hpp"
#include "midhmi/report/heat_map.hpp"
#include "midhmi/report/html.hpp"
#include "midhmi/report/line_plot.hpp"
#include "midhmi/report/matrix_plot.hpp"
#include "midhmi/report/timeline.hpp"

namespace midhmi::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The d attributes of every <path> in an svg.
std::vector<std::string> paths(const std::string& svg) {
  std::vector<std::string> d;
  const std::regex re("<path d=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    d.push_back((*it)[1]);
  return d;
}

Series series(std::string name, std::vector<double> x, std::vector<double> y) {
  Series s;
  s.name = std::move(name);
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

LinePlotOptions small_plot() {
  LinePlotOptions o;
  o.width = 200;
  o.height = 100;
  o.margins = {20, 10, 10, 20};  // data area x 20..190, y 10..80
  o.x_domain = Interval{0, 10};
  o.y_domain = Interval{0, 1};
  o.legend = false;
  return o;
}

TEST(ReportHtml, EscapesEveryMarkupCharacter) {
  EXPECT_EQ(escape_html("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
  EXPECT_EQ(escape_html("µV RMS"), "µV RMS");  // UTF-8 passes through
  EXPECT_EQ(escape_html(""), "");
}

TEST(ReportHtml, WritesCoordinatesCompactly) {
  EXPECT_EQ(coord(12.0), "12");
  EXPECT_EQ(coord(12.345), "12.3");
  EXPECT_EQ(coord(-0.01), "0");
  EXPECT_EQ(coord(-3.25), "-3.2");  // printf rounds half to even on the binary value; -3.25 is exact
  EXPECT_EQ(coord(kNaN), "0");
  EXPECT_EQ(format_value(kNaN), "n/a");
  EXPECT_EQ(format_value(std::numeric_limits<double>::infinity()), "n/a");
  EXPECT_EQ(format_value(0.123456, 3), "0.123");
  EXPECT_EQ(format_fixed(-0.0001, 2), "0.00");
  EXPECT_EQ(format_fixed(2.5, 1), "2.5");
}

TEST(ReportScale, MapsTheDomainOntoTheRange) {
  const LinearScale y{0, 10, 80, 10};  // SVG y grows downwards
  EXPECT_DOUBLE_EQ(y(0), 80);
  EXPECT_DOUBLE_EQ(y(10), 10);
  EXPECT_DOUBLE_EQ(y(5), 45);
  EXPECT_DOUBLE_EQ(y(-10), 150);  // outside the domain: extrapolated, the plot clips it
}

TEST(ReportScale, FindsRoundTicksAndTheFiniteRange) {
  EXPECT_EQ(nice_ticks({0, 10}, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks({-0.3, 0.35}, 6), (std::vector<double>{-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3}));
  EXPECT_TRUE(nice_ticks({1, 1}, 5).empty());
  EXPECT_TRUE(nice_ticks({0, kNaN}, 5).empty());
  EXPECT_EQ(tick_label(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(tick_label(250, 50), "250");
  const std::vector<double> v = {kNaN, 3, -1, std::numeric_limits<double>::infinity(), 2};
  const Interval r = finite_range(v);
  EXPECT_EQ(r.lo, -1);
  EXPECT_EQ(r.hi, 3);
  const std::vector<double> nan_only = {kNaN, kNaN};
  EXPECT_EQ(finite_range(nan_only, {5, 6}).lo, 5);
  const std::vector<double> constant = {4, 4};
  EXPECT_DOUBLE_EQ(finite_range(constant).lo, 3.8);
  EXPECT_DOUBLE_EQ(finite_range(constant).hi, 4.2);
}

TEST(ReportAxes, EqualAspectKeepsOneUnitTheSameLengthOnBothAxes) {
  const PlotArea a = make_area(300, 200, {0, 0, 0, 0}, {0, 1}, {0, 10}, true);
  // 10 units in y over 200 px: 20 px per unit; x widened about its centre to 300 / 20 = 15 units.
  EXPECT_DOUBLE_EQ(a.sx(1) - a.sx(0), 20);
  EXPECT_DOUBLE_EQ(a.sy(0) - a.sy(1), 20);
  EXPECT_DOUBLE_EQ(a.x_domain.lo, 0.5 - 7.5);
  EXPECT_DOUBLE_EQ(a.x_domain.hi, 0.5 + 7.5);
  EXPECT_DOUBLE_EQ(a.sx(0.5), 150);
}

TEST(ReportLinePlot, PutsValuesOnTheirPixels) {
  Series s;
  s.name = "line";
  s.x = {0, 5, 10};
  s.y = {0, 0.5, 1};
  const std::string svg = line_plot("p", "t", {s}, small_plot());
  ASSERT_EQ(paths(svg).size(), 1u);
  EXPECT_EQ(paths(svg)[0], "M20,80L105,45L190,10");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("id=\"p\""), std::string::npos);
  EXPECT_NE(svg.find("clip-path=\"url(#clip-p)\""), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 6), "</svg>");
}

TEST(ReportLinePlot, TicksSitOnTheirValues) {
  const std::string svg = line_plot("p", "t", {series("", {0, 10}, {0, 1})}, small_plot());
  // x = 5 maps to 105: a grid line and a label there.
  EXPECT_NE(svg.find("<line x1=\"105\" y1=\"10\" x2=\"105\" y2=\"80\""), std::string::npos);
  EXPECT_NE(svg.find(">5</text>"), std::string::npos);
}

TEST(ReportLinePlot, NaNBreaksTheLine) {
  Series s;
  s.x = {0, 2, 4, 6, 8, 10};
  s.y = {0, 1, kNaN, 0, 1, 0};
  EXPECT_EQ(paths(line_plot("p", "t", {s}, small_plot()))[0], "M20,80L54,10M122,80L156,10L190,80");
  // A lone point between gaps is a dot, not a line to zero.
  s.y = {0, kNaN, 0.5, kNaN, kNaN, 1};
  EXPECT_EQ(paths(line_plot("p", "t", {s}, small_plot()))[0], "M20,80l0,0M88,45l0,0M190,10l0,0");
  // NaN in x too.
  s.x = {0, kNaN, 4, 6, 8, 10};
  s.y = {0, 1, 1, 1, 1, 1};
  EXPECT_EQ(paths(line_plot("p", "t", {s}, small_plot()))[0], "M20,80l0,0M88,10L122,10L156,10L190,10");
}

TEST(ReportLinePlot, AllNaNDrawsAxesAndSaysNoData) {
  LinePlotOptions o = small_plot();
  o.x_domain.reset();
  o.y_domain.reset();
  const std::string svg = line_plot("p", "t", {series("a", {kNaN, kNaN}, {1, 2})}, o);
  EXPECT_TRUE(paths(svg).empty());
  EXPECT_NE(svg.find(">no data</text>"), std::string::npos);
  EXPECT_NE(svg.find("class=\"axes\""), std::string::npos);
}

TEST(ReportLinePlot, AutomaticDomainIgnoresPointsWithANaN) {
  LinePlotOptions o = small_plot();
  o.x_domain.reset();
  o.y_domain.reset();
  Series s = series("a", {0, 4, 100}, {1, 3, kNaN});
  const PlotArea a = line_plot_area({s}, o);
  EXPECT_EQ(a.x_domain.lo, 0);
  EXPECT_EQ(a.x_domain.hi, 4);  // x = 100 has no y
  EXPECT_DOUBLE_EQ(a.y_domain.lo, 0.9);
  EXPECT_DOUBLE_EQ(a.y_domain.hi, 3.1);
}

TEST(ReportLinePlot, StepHoldsTheValueUntilTheNextPoint) {
  Series s;
  s.x = {0, 5, 10};
  s.y = {0, 1, 0};
  s.step = true;
  EXPECT_EQ(paths(line_plot("p", "t", {s}, small_plot()))[0], "M20,80L105,80L105,10L190,10L190,80");
}

TEST(ReportLinePlot, EscapesNamesAndRefusesRaggedSeries) {
  LinePlotOptions o = small_plot();
  o.legend = true;
  const std::string svg = line_plot("p", "<T&T>", {series("<b>\"x\"", {0, 1}, {0, 1})}, o);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;b&gt;&quot;x&quot;"), std::string::npos);
  EXPECT_NE(svg.find("<title>&lt;T&amp;T&gt;</title>"), std::string::npos);
  EXPECT_THROW(line_plot("p", "t", {series("a", {0, 1}, {0})}, o), ConfigError);
}

TEST(ReportColours, SequentialMapRunsDarkToLight) {
  EXPECT_EQ(sequential_colour(0), "#440154");
  EXPECT_EQ(sequential_colour(1), "#fde725");
  EXPECT_EQ(sequential_colour(2), "#fde725");
  EXPECT_EQ(sequential_colour(kNaN), "#bbbbbb");
  EXPECT_EQ(class_colour(0), "#c8c8c8");
  EXPECT_NE(class_colour(1), class_colour(2));
}

TEST(ReportHeatMap, OneCellPerValueColouredOnTheSharedScale) {
  HeatMapOptions o;
  o.rows = 2;
  o.cols = 3;
  o.cell = 10;
  const std::vector<HeatPanel> panels = {{"a", {0, 1, 2, 3, 4, kNaN}}, {"b", {8, 8, 8, 8, 8, 8}}};
  const auto [lo, hi] = heat_map_scale(panels, o);
  EXPECT_EQ(lo, 0);
  EXPECT_EQ(hi, 8);
  const std::string svg = heat_map("h", "energy", panels, o);
  EXPECT_EQ(count(svg, "<title>ch "), 12u);
  // The top-left cell of panel a holds 0 (darkest), panel b's cells 8 (lightest), the NaN cell grey.
  EXPECT_NE(svg.find("fill=\"#440154\"><title>ch 1: 0</title>"), std::string::npos);
  EXPECT_EQ(count(svg, "fill=\"#fde725\"><title>ch "), 6u);
  EXPECT_NE(svg.find("fill=\"#bbbbbb\"><title>ch 6: n/a</title>"), std::string::npos);
  // Cell (row 1, col 2) of the first panel: 2 cells right and 1 down of the first.
  const std::regex first("<rect x=\"([0-9.]+)\" y=\"([0-9.]+)\" width=\"10\" height=\"10\" fill=\"[^\"]+\"><title>ch 1:");
  std::smatch m1;
  ASSERT_TRUE(std::regex_search(svg, m1, first));
  const double x0 = std::stod(m1[1]), y0 = std::stod(m1[2]);
  EXPECT_NE(svg.find("<rect x=\"" + coord(x0 + 20) + "\" y=\"" + coord(y0 + 10) + "\" width=\"10\" height=\"10\" fill=\"#bbbbbb\""),
            std::string::npos);
  EXPECT_THROW(heat_map("h", "t", {{"bad", {1, 2}}}, o), ConfigError);
}

TEST(ReportTimeline, MergesRunsIntoBands) {
  const auto b = bands_from_steps({0, 1, 2, 3, 4}, {0, 0, 2, 2, 0}, 6);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].t0, 0);
  EXPECT_EQ(b[0].t1, 2);
  EXPECT_EQ(b[0].category, 0);
  EXPECT_EQ(b[1].t0, 2);
  EXPECT_EQ(b[1].t1, 4);
  EXPECT_EQ(b[1].category, 2);
  EXPECT_EQ(b[2].t0, 4);
  EXPECT_EQ(b[2].t1, 6);
}

TEST(ReportTimeline, BandsCoverTheirTimes) {
  TimelineOptions o;
  o.width = 1130;  // data area 130 .. 1114: 984 px for 0..10 s
  const std::vector<TimelineRow> rows = {{"true", {{2, 4, 1}, {4, 10, -1}}}, {"decoded & co", {{0, 10, 0}}}};
  const std::string svg = timeline("tl", "g", rows, {"Re", "CG"}, {0, 10}, o);
  // 2..4 s: x 130 + 0.2 * 984 = 326.8, width 196.8; the -1 band is a gap.
  EXPECT_NE(svg.find("<rect x=\"326.8\" y=\"33\" width=\"196.8\" height=\"22\" fill=\"" + class_colour(1) +
                     "\"><title>CG 2.00-4.00 s</title>"),
            std::string::npos);
  EXPECT_EQ(count(svg, "<title>CG "), 1u);
  EXPECT_EQ(count(svg, "<title>Re 0.00-10.00 s</title>"), 1u);
  EXPECT_NE(svg.find("decoded &amp; co"), std::string::npos);
}

TEST(ReportMatrix, NormalisesRowsAndShowsBothPanels) {
  const std::vector<std::vector<long>> c = {{3, 1}, {0, 0}};
  const auto s = row_normalised(c);
  EXPECT_DOUBLE_EQ(s[0][0], 0.75);
  EXPECT_DOUBLE_EQ(s[0][1], 0.25);
  EXPECT_TRUE(std::isnan(s[1][0]));
  const std::string svg = confusion_plot("cm", "c", {"Re", "C<G"}, c);
  EXPECT_NE(svg.find("<title>true Re, decoded C&lt;G: 1 windows (25.0 %)</title>"), std::string::npos);
  EXPECT_NE(svg.find(">75</text>"), std::string::npos);
  EXPECT_NE(svg.find(">3</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "<title>true "), 8u);  // 4 cells, two panels
  EXPECT_THROW(confusion_plot("cm", "c", {"Re"}, c), ConfigError);
}

TEST(ReportDownsample, KeepsPeaksAndStaysSmall) {
  std::vector<double> x, y;
  for (int i = 0; i < 100000; ++i) {
    x.push_back(i * 0.001);
    y.push_back(i == 51234 ? 50.0 : std::sin(i * 0.001));
  }
  const XY d = downsample_min_max(x, y, 400);
  EXPECT_LE(d.x.size(), 400u);
  EXPECT_GE(d.x.size(), 200u);
  EXPECT_EQ(*std::max_element(d.y.begin(), d.y.end()), 50.0);  // a one-sample spike survives
  EXPECT_EQ(d.x.front(), 0);
  EXPECT_EQ(d.x.back(), x.back());
  EXPECT_TRUE(std::is_sorted(d.x.begin(), d.x.end()));
  // A gap stays a gap.
  y[70000] = kNaN;
  const XY g = downsample_min_max(x, y, 400);
  EXPECT_EQ(std::count_if(g.y.begin(), g.y.end(), [](double v) { return std::isnan(v); }), 1);
  // Short series unchanged.
  EXPECT_EQ(downsample_min_max({1, 2}, {3, 4}, 400).y, (std::vector<double>{3, 4}));
  const auto idx = stride_indices(10, 4);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 3, 6, 9}));
  EXPECT_EQ(stride_indices(11, 4), (std::vector<std::size_t>{0, 3, 6, 9, 10}));
  EXPECT_TRUE(stride_indices(0, 4).empty());
}

}  // namespace
}  // namespace midhmi::report
