#include "midhmi/report/downsample.hpp"

#include <algorithm>
#include <cmath>

namespace midhmi::report {

XY downsample_min_max(const std::vector<double>& x, const std::vector<double>& y, std::size_t max_points) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= max_points || max_points < 4) return {{x.begin(), x.begin() + std::ptrdiff_t(n)}, {y.begin(), y.begin() + std::ptrdiff_t(n)}};
  const std::size_t bins = max_points / 4;
  const double x0 = x.front(), x1 = x[n - 1];
  const double width = x1 > x0 ? (x1 - x0) / double(bins) : 1.0;
  XY out;
  out.x.reserve(max_points);
  out.y.reserve(max_points);
  std::size_t i = 0;
  while (i < n) {
    const std::size_t bin = std::min(bins - 1, std::size_t(std::max(0.0, (x[i] - x0) / width)));
    std::size_t j = i;
    std::size_t lo = n, hi = n, first = n, last = n, gap = n;
    for (; j < n && std::min(bins - 1, std::size_t(std::max(0.0, (x[j] - x0) / width))) == bin; ++j) {
      if (!std::isfinite(y[j])) {
        if (gap == n) gap = j;
        continue;
      }
      if (first == n) first = j;
      last = j;
      if (lo == n || y[j] < y[lo]) lo = j;
      if (hi == n || y[j] > y[hi]) hi = j;
    }
    std::vector<std::size_t> keep;
    for (std::size_t k : {first, lo, hi, last, gap})
      if (k != n) keep.push_back(k);
    std::sort(keep.begin(), keep.end());
    keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
    for (std::size_t k : keep) {
      out.x.push_back(x[k]);
      out.y.push_back(y[k]);
    }
    i = j;
  }
  return out;
}

std::vector<std::size_t> stride_indices(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  const std::size_t k = max_points == 0 ? n : std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  for (std::size_t i = 0; i < n; i += k) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

}  // namespace midhmi::report
