#pragma once
// Order statistics, one definition for the whole library: the percentile
// interpolates linearly between the closest ranks (NumPy's default,
// Hyndman & Fan type 7), so p50 of an even count is the mean of the middle
// two and p0/p100 are the minimum and maximum. Reported figures (latency,
// delays, pose errors, normalisation ranges) all use it. The spread of a
// figure over subjects, sessions or seeds is its mean and sample standard
// deviation (n - 1), written "mean ± sd", here once too.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace midhmi {

/// The q-quantile (0 <= q <= 1) of `v`, reordering it in place (no copy,
/// no allocation). NaN for an empty range or a q outside [0, 1].
inline double percentile_in_place(std::span<double> v, double q) noexcept {
  if (v.empty() || !(q >= 0.0 && q <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * double(v.size() - 1);
  const auto lo = std::size_t(std::floor(pos));
  const double frac = pos - double(lo);
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(lo), v.end());
  const double a = v[lo];
  if (frac == 0.0 || lo + 1 == v.size()) return a;
  // The next rank is the smallest element of the upper part.
  const double b = *std::min_element(v.begin() + std::ptrdiff_t(lo) + 1, v.end());
  return a + frac * (b - a);
}

/// The q-quantile of a copy of `v` (the input keeps its order).
inline double percentile(std::span<const double> v, double q) {
  std::vector<double> copy(v.begin(), v.end());
  return percentile_in_place(copy, q);
}

/// The 0.5 percentile (mean of the two middle values for an even count); NaN when empty.
inline double median(std::span<const double> v) { return percentile(v, 0.5); }

/// A figure over n values: their mean and sample standard deviation.
struct MeanSd {
  double mean = 0;  ///< 0 for no values
  double sd = 0;    ///< 0 for fewer than two values
  long n = 0;       ///< how many values

  /// "mean ± sd" with `decimals` digits after the point, both scaled (100:
  /// a fraction as percent); "-" when there are no values.
  std::string text(int decimals, double scale = 1.0) const {
    if (n == 0) return "-";
    char b[96];
    std::snprintf(b, sizeof b, "%.*f ± %.*f", decimals, scale * mean, decimals, scale * sd);
    return b;
  }
};

/// The mean and sample standard deviation (n - 1) of `v`.
inline MeanSd mean_sd(std::span<const double> v) noexcept {
  MeanSd s;
  s.n = long(v.size());
  if (v.empty()) return s;
  for (double x : v) s.mean += x / double(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / double(v.size() - 1));
  }
  return s;
}

}  // namespace midhmi
