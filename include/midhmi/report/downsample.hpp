#pragma once
// Fewer points for long series: a plot is a few hundred pixels wide, and a
// five-minute session has tens of thousands of samples per stream.
#include <cstddef>
#include <vector>

namespace midhmi::report {

struct XY {
  std::vector<double> x, y;
};

/// A series of at most about `max_points` points that draws the same line
/// at plot resolution: x is cut into max_points / 4 equal bins and each
/// bin keeps its first, lowest, highest and last points, in order, so that
/// peaks and steps survive (a plain stride would drop a short grasp). A
/// NaN y is kept (once per bin), so that gaps in the line stay gaps.
/// Shorter series come back unchanged. x must not decrease.
XY downsample_min_max(const std::vector<double>& x, const std::vector<double>& y, std::size_t max_points);

/// Every k-th index of 0..n-1 (the last one included) so that at most
/// about `max_points` remain: for paths in a plane (a trajectory), where
/// no single coordinate orders the points.
std::vector<std::size_t> stride_indices(std::size_t n, std::size_t max_points);

}  // namespace midhmi::report
