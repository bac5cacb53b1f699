#pragma once
// Mapping data values to SVG coordinates, and the tick values of an axis.
#include <span>
#include <string>
#include <vector>

namespace midhmi::report {

/// A closed interval of data values.
struct Interval {
  double lo = 0, hi = 1;
  double span() const noexcept { return hi - lo; }
};

/// The smallest interval holding every finite value of `values`, or
/// `fallback` when there is none. An interval of zero width is widened by
/// one unit (or 5 % of the value) on each side, so that a constant series
/// still has an axis to sit on.
Interval finite_range(std::span<const double> values, Interval fallback = {0, 1});
/// The union of two intervals.
Interval merge(Interval a, Interval b);
/// Widened by `fraction` of its width on each side (room for the lines at the edges).
Interval padded(Interval i, double fraction);

/// Linear map of the domain [d0, d1] onto the range [r0, r1] (r0 > r1 for
/// a y axis, whose SVG coordinate grows downwards).
struct LinearScale {
  double d0 = 0, d1 = 1, r0 = 0, r1 = 1;
  double operator()(double v) const noexcept { return d1 == d0 ? r0 : r0 + (v - d0) * (r1 - r0) / (d1 - d0); }
};

/// About `target` round tick values (1, 2 or 5 times a power of ten apart)
/// within [i.lo, i.hi], in increasing order.
std::vector<double> nice_ticks(Interval i, int target = 5);

/// A tick's label: as few decimals as the tick spacing needs.
std::string tick_label(double value, double spacing);

}  // namespace midhmi::report
