#include "midhmi/report/matrix_plot.hpp"

#include <cmath>
#include <limits>

#include "midhmi/core/error.hpp"
#include "midhmi/report/colours.hpp"
#include "midhmi/report/html.hpp"
#include "midhmi/report/svg.hpp"

namespace midhmi::report {

std::vector<std::vector<double>> row_normalised(const std::vector<std::vector<long>>& counts) {
  std::vector<std::vector<double>> out;
  for (const auto& row : counts) {
    long sum = 0;
    for (long c : row) sum += c;
    std::vector<double> r;
    for (long c : row) r.push_back(sum > 0 ? double(c) / double(sum) : std::numeric_limits<double>::quiet_NaN());
    out.push_back(std::move(r));
  }
  return out;
}

std::string confusion_plot(const std::string& id, const std::string& title, const std::vector<std::string>& classes,
                           const std::vector<std::vector<long>>& counts) {
  const std::size_t k = classes.size();
  if (counts.size() != k)
    throw ConfigError("confusion_plot '" + id + "': " + std::to_string(counts.size()) + " rows for " +
                      std::to_string(k) + " classes");
  for (const auto& row : counts)
    if (row.size() != k)
      throw ConfigError("confusion_plot '" + id + "': a row has " + std::to_string(row.size()) + " columns for " +
                        std::to_string(k) + " classes");
  const auto share = row_normalised(counts);
  const double cell = k > 10 ? 28 : 38, label_w = 44, top = 58, gap = 60;
  const double mw = double(k) * cell;
  const double width = 2 * (label_w + mw) + gap + 16, height = top + mw + 40;
  SvgWriter svg(id, width, height, title);
  svg.text(8, 16, title, "start", 13, "font-weight=\"bold\"");
  for (int panel = 0; panel < 2; ++panel) {
    const double x0 = 8 + label_w + panel * (label_w + mw + gap);
    svg.text(x0 + mw / 2, 36, panel == 0 ? "windows" : "share of the true class (%)", "middle", 11);
    svg.open_group(panel == 0 ? "class=\"matrix counts\"" : "class=\"matrix shares\"");
    for (std::size_t i = 0; i < k; ++i) {
      svg.text(x0 - 6, top + (double(i) + 0.5) * cell + 4, classes[i], "end", 10);
      svg.text(x0 + (double(i) + 0.5) * cell, top - 6, classes[i], "middle", 10);
      for (std::size_t j = 0; j < k; ++j) {
        const double f = share[i][j];
        const double x = x0 + double(j) * cell, y = top + double(i) * cell;
        // Light cells keep dark text; the darkest (low shares of viridis are dark) take white.
        const std::string fill = std::isnan(f) ? "#eeeeee" : sequential_colour(f);
        const std::string ink = !std::isnan(f) && f < 0.6 ? "#ffffff" : "#000000";
        const std::string value = panel == 0 ? std::to_string(counts[i][j]) : (std::isnan(f) ? "-" : format_fixed(100 * f, 0));
        svg.raw("<rect x=\"" + coord(x) + "\" y=\"" + coord(y) + "\" width=\"" + coord(cell) + "\" height=\"" +
                coord(cell) + "\" fill=\"" + fill + "\" stroke=\"#fff\" stroke-width=\"1\"><title>true " +
                escape_html(classes[i]) + ", decoded " + escape_html(classes[j]) + ": " +
                std::to_string(counts[i][j]) + " windows" +
                (std::isnan(f) ? std::string() : " (" + format_fixed(100 * f, 1) + " %)") + "</title></rect>");
        svg.text(x + cell / 2, y + cell / 2 + 4, value, "middle", 10, "fill=\"" + ink + "\"");
      }
    }
    svg.text(x0 + mw / 2, top + mw + 18, "decoded", "middle", 11);
    svg.vertical_text(x0 - label_w + 4, top + mw / 2, "true", 11);
    svg.close_group();
  }
  return svg.finish();
}

}  // namespace midhmi::report
