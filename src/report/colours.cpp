#include "midhmi/report/colours.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace midhmi::report {
namespace {

constexpr std::array<const char*, 10> kHues = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                               "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#393b79"};

// Viridis at nine evenly spaced points.
constexpr std::array<std::array<int, 3>, 9> kViridis = {{{68, 1, 84},
                                                         {71, 44, 122},
                                                         {59, 81, 139},
                                                         {44, 113, 142},
                                                         {33, 144, 141},
                                                         {39, 173, 129},
                                                         {92, 200, 99},
                                                         {170, 220, 50},
                                                         {253, 231, 37}}};

}  // namespace

std::string class_colour(int index) {
  if (index <= 0) return index == 0 ? "#c8c8c8" : "#ffffff";
  return kHues[std::size_t(index - 1) % kHues.size()];
}

std::string series_colour(int index) { return kHues[std::size_t(std::max(index, 0)) % kHues.size()]; }

std::string sequential_colour(double fraction) {
  if (std::isnan(fraction)) return "#bbbbbb";
  const double f = std::clamp(fraction, 0.0, 1.0) * double(kViridis.size() - 1);
  const std::size_t i = std::min(std::size_t(f), kViridis.size() - 2);
  const double a = f - double(i);
  char buf[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c)
    rgb[c] = int(std::lround((1 - a) * kViridis[i][std::size_t(c)] + a * kViridis[i + 1][std::size_t(c)]));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

}  // namespace midhmi::report
