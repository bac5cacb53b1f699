#include "midhmi/signal/emg_range.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/signal/aligned_session.hpp"

namespace midhmi::signal {
namespace {

std::size_t first_counted(const AlignedSession& s, const EmgRangeOptions& o) { return std::min(o.skip_samples, s.size() / 2); }

}  // namespace

EmgRange fit_emg_range(const std::vector<const AlignedSession*>& training, const EmgRangeOptions& o) {
  if (!(o.low_quantile >= 0.0 && o.low_quantile < o.high_quantile && o.high_quantile <= 1.0))
    throw ConfigError("normalisation quantiles must satisfy 0 <= low < high <= 1 (got " + std::to_string(o.low_quantile) + ", " +
                      std::to_string(o.high_quantile) + ")");
  EmgRange r;
  for (const AlignedSession* s : training) {
    if (r.min.size() == 0) {
      r.min = Eigen::VectorXd::Constant(s->channels(), std::numeric_limits<double>::infinity());
      r.max = Eigen::VectorXd::Constant(s->channels(), -std::numeric_limits<double>::infinity());
    }
    if (s->channels() != r.min.size())
      throw InputError("session " + s->session + " has " + std::to_string(s->channels()) + " sEMG channels, the others " +
                       std::to_string(r.min.size()));
    for (std::size_t k = first_counted(*s, o); k < s->size(); ++k) {
      if (!s->valid[k]) continue;
      const Eigen::VectorXd x = s->emg.row(Eigen::Index(k)).cast<double>().transpose();
      r.min = r.min.cwiseMin(x);
      r.max = r.max.cwiseMax(x);
    }
  }
  if (r.min.size() == 0 || !std::isfinite(r.min.sum())) throw InputError("no valid sEMG samples to fit the normalisation range on");
  if (o.low_quantile > 0.0 || o.high_quantile < 1.0) {
    // One channel at a time: the samples of every session, then the quantiles.
    std::vector<double> v;
    for (Eigen::Index c = 0; c < r.min.size(); ++c) {
      v.clear();
      for (const AlignedSession* s : training)
        for (std::size_t k = first_counted(*s, o); k < s->size(); ++k)
          if (s->valid[k]) v.push_back(double(s->emg(Eigen::Index(k), c)));
      r.min[c] = percentile_in_place(v, o.low_quantile);
      r.max[c] = percentile_in_place(v, o.high_quantile);
    }
  }
  for (Eigen::Index c = 0; c < r.min.size(); ++c)
    if (!(r.max[c] > r.min[c])) r.max[c] = r.min[c] + 1.0;
  return r;
}

}  // namespace midhmi::signal
