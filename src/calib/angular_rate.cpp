#include "angular_rate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "midhmi/core/statistics.hpp"
#include "midhmi/geometry/interpolation.hpp"

namespace midhmi::calib::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBaselineS = 0.04;
constexpr std::size_t kMedianHalfWidth = 4;  // 9 values
constexpr double kClipMads = 8.0;

// Over the finite values in each window; NaN stays NaN. A median filter is
// symmetric and keeps edges, so it does not move the timing of real motion.
std::vector<double> running_median(const std::vector<double>& x) {
  std::vector<double> out(x.size(), kNaN);
  std::array<double, 2 * kMedianHalfWidth + 1> w{};
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) continue;
    std::size_t n = 0;
    const std::size_t lo = i >= kMedianHalfWidth ? i - kMedianHalfWidth : 0;
    for (std::size_t j = lo; j <= i + kMedianHalfWidth && j < x.size(); ++j) {
      if (std::isfinite(x[j])) w[n++] = x[j];
    }
    out[i] = percentile_in_place(std::span(w.data(), n), 0.5);
  }
  return out;
}

void clip_bursts(std::vector<double>& x) {
  std::vector<double> v;
  for (const double e : x) {
    if (std::isfinite(e)) v.push_back(e);
  }
  if (v.empty()) return;
  const double m = median(v);
  for (double& e : v) e = std::abs(e - m);
  const double limit = m + kClipMads * median(v);
  for (double& e : x) {
    if (std::isfinite(e)) e = std::min(e, limit);
  }
}

}  // namespace

double median_step(const std::vector<double>& t) {
  std::vector<double> d(t.size() - 1);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) d[k] = t[k + 1] - t[k];
  return percentile_in_place(d, 0.5);
}

std::vector<double> rate_on_grid(const OrientationSeries& s, double t0, double h, long first, std::size_t count,
                                 double smoothing_half_window_s, double max_gap_s) {
  // 1. Rate over `baseline` sample intervals, at the middle: a longer
  //    baseline divides the orientation noise by a longer time, while one
  //    wild sample still spoils only two values (the baselines it ends).
  const std::size_t baseline =
      s.size() < 2 ? 1 : std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kBaselineS / median_step(s.t))));
  const std::size_t n = s.size() <= baseline ? 0 : s.size() - baseline;
  std::vector<double> mid(n), rate(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double dt = s.t[k + baseline] - s.t[k];
    mid[k] = 0.5 * (s.t[k] + s.t[k + baseline]);
    rate[k] = dt <= max_gap_s ? angular_distance(s.q[k], s.q[k + baseline]) / dt : kNaN;
  }
  // 2. Spikes out.
  rate = running_median(rate);
  clip_bursts(rate);

  // 3. Onto the grid, then smoothed.
  std::vector<double> grid(count, kNaN);
  std::size_t k = 0;
  for (std::size_t i = 0; i < count && n >= 2; ++i) {
    const double t = t0 + static_cast<double>(first + static_cast<long>(i)) * h;
    if (t < mid.front() || t > mid.back()) continue;
    while (k + 2 < n && mid[k + 1] < t) ++k;
    const double f = (t - mid[k]) / (mid[k + 1] - mid[k]);
    grid[i] = (1 - f) * rate[k] + f * rate[k + 1];  // NaN across a gap
  }
  const auto half = static_cast<std::size_t>(std::lround(smoothing_half_window_s / h));
  if (half == 0) return grid;
  std::vector<double> smooth(count, kNaN);
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(grid[i])) continue;
    double sum = 0;
    std::size_t m = 0;
    for (std::size_t j = i >= half ? i - half : 0; j <= i + half && j < count; ++j) {
      if (std::isfinite(grid[j])) {
        sum += grid[j];
        ++m;
      }
    }
    smooth[i] = sum / static_cast<double>(m);
  }
  return smooth;
}

}  // namespace midhmi::calib::detail
