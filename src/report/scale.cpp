#include "midhmi/report/scale.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/report/html.hpp"

namespace midhmi::report {

Interval finite_range(std::span<const double> values, Interval fallback) {
  bool any = false;
  Interval r;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (!any) {
      r = {v, v};
      any = true;
    } else {
      r.lo = std::min(r.lo, v);
      r.hi = std::max(r.hi, v);
    }
  }
  if (!any) return fallback;
  if (r.hi == r.lo) {
    const double w = r.lo == 0 ? 1.0 : 0.05 * std::abs(r.lo);
    r.lo -= w;
    r.hi += w;
  }
  return r;
}

Interval merge(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }

Interval padded(Interval i, double fraction) {
  const double w = i.span() * fraction;
  return {i.lo - w, i.hi + w};
}

std::vector<double> nice_ticks(Interval i, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(i.lo) || !std::isfinite(i.hi) || !(i.hi > i.lo) || target < 1) return ticks;
  const double raw = i.span() / target;
  const int exponent = int(std::floor(std::log10(raw)));
  const double mag = std::pow(10.0, exponent);
  const double f = raw / mag;
  const double unit = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
  const double step = unit * mag;
  // Each tick is an integer count of units divided by an exact power of
  // ten, which rounds once to the double nearest the decimal: 3 * 0.1
  // would give 0.30000000000000004.
  const double scale = exponent < 0 ? std::pow(10.0, -exponent) : 1.0;
  const double first = std::ceil(i.lo / step - 1e-9), last = std::floor(i.hi / step + 1e-9);
  for (double k = first; k <= last; ++k) {
    const double v = exponent < 0 ? k * unit / scale : k * step;
    ticks.push_back(v == 0 ? 0.0 : v);
  }
  return ticks;
}

std::string tick_label(double value, double spacing) {
  int decimals = 0;
  if (spacing > 0 && std::isfinite(spacing))
    decimals = std::clamp(int(std::ceil(-std::log10(spacing) - 1e-9)), 0, 6);
  return format_fixed(value, decimals);
}

}  // namespace midhmi::report
