#include "midhmi/signal/onset_refinement.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/statistics.hpp"

namespace midhmi::signal {

namespace {

// The sEMG's envelope per sample: RMS over every channel (each without its
// mean, the electrodes' offsets) in a centred window of n samples.
std::vector<double> envelope(const io::EmgStream& emg, std::size_t n) {
  const Eigen::Index rows = emg.data.rows(), cols = emg.data.cols();
  const Eigen::RowVectorXd mean = emg.data.cast<double>().colwise().mean();
  std::vector<double> power(static_cast<std::size_t>(rows));
  for (Eigen::Index i = 0; i < rows; ++i) power[std::size_t(i)] = (emg.data.row(i).cast<double>() - mean).squaredNorm() / double(cols);
  std::vector<double> sum(power.size() + 1, 0.0), out(power.size());
  for (std::size_t i = 0; i < power.size(); ++i) sum[i + 1] = sum[i] + power[i];
  const std::size_t half = n / 2;
  for (std::size_t i = 0; i < power.size(); ++i) {
    const std::size_t a = i > half ? i - half : 0, b = std::min(power.size(), i + half + 1);
    out[i] = std::sqrt((sum[b] - sum[a]) / double(b - a));
  }
  return out;
}

// The samples' index range [first, last) of times in [a, b).
std::pair<std::size_t, std::size_t> span_of(const std::vector<double>& t, double a, double b) {
  const auto first = std::size_t(std::lower_bound(t.begin(), t.end(), a) - t.begin());
  const auto last = std::size_t(std::lower_bound(t.begin(), t.end(), b) - t.begin());
  return {first, std::max(first, last)};
}

double median_over(const std::vector<double>& env, std::pair<std::size_t, std::size_t> r) {
  if (r.second <= r.first) return NAN;
  std::vector<double> v(env.begin() + std::ptrdiff_t(r.first), env.begin() + std::ptrdiff_t(r.second));
  return percentile_in_place(v, 0.5);
}

}  // namespace

std::vector<OnsetChange> refine_onsets(const io::EmgStream& emg, io::LabelStream& labels, const OnsetOptions& o) {
  std::vector<OnsetChange> changes;
  if (emg.size() < 2 || labels.size() == 0) return changes;
  const auto n = std::size_t(std::max(1.0, std::round(o.envelope_s * emg.rate_hz)));
  const std::vector<double> env = envelope(emg, n);
  const std::vector<double>& t = emg.t;
  for (std::size_t i = 1; i + 1 < labels.size(); ++i) {
    if (labels.gesture[i] == o.rest_label) continue;
    OnsetChange c;
    c.interval = i;
    changes.push_back(c);
    OnsetChange& ch = changes.back();
    const bool neighbours_rest = labels.gesture[i - 1] == o.rest_label && labels.gesture[i + 1] == o.rest_label &&
                                 labels.t_end[i - 1] == labels.t_start[i] && labels.t_end[i] == labels.t_start[i + 1];
    if (!neighbours_rest) {
      ch.reason = "not between two contiguous rests";
      continue;
    }
    const double a = labels.t_start[i], b = labels.t_end[i];
    // The levels: the second half of the rest before (the first half may
    // still hold the previous grasp's release) and of the hold.
    const double rest = median_over(env, span_of(t, 0.5 * (labels.t_start[i - 1] + a), a));
    const double hold = median_over(env, span_of(t, 0.5 * (a + b), b));
    if (!(rest > 0) || !(hold >= o.min_contrast * rest)) {
      ch.reason = "the hold's sEMG does not stand out from the rest";
      continue;
    }
    const double threshold = std::sqrt(rest * hold);  // halfway on a log scale: energy spans decades
    const auto [s0, s1] = span_of(t, std::max(labels.t_start[i - 1], a - o.search_before_s), std::min(b, a + o.search_after_s));
    // Crossings, not levels: a release still above the threshold at the
    // search's start is not the onset.
    std::size_t on = s1;
    for (std::size_t k = s0 + 1; k < s1; ++k)
      if (env[k - 1] < threshold && env[k] >= threshold) {
        on = k;
        break;
      }
    const auto [e0, e1] = span_of(t, std::max(t[std::min(on, t.size() - 1)], b - o.search_before_s), std::min(labels.t_end[i + 1], b + o.search_after_s));
    std::size_t off = e1;
    for (std::size_t k = e0 + 1; k < e1; ++k)
      if (env[k - 1] >= threshold && env[k] < threshold) {
        off = k;
        break;
      }
    if (on >= s1 || off >= e1 || t[off] <= t[on]) {
      ch.reason = "no crossing near the cue";
      continue;
    }
    ch.start_shift_s = t[on] - a;
    ch.end_shift_s = t[off] - b;
    ch.refined = true;
    labels.t_start[i] = labels.t_end[i - 1] = t[on];
    labels.t_end[i] = labels.t_start[i + 1] = t[off];
  }
  return changes;
}

}  // namespace midhmi::signal
