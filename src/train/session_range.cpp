#include "midhmi/train/session_range.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi::train {
namespace {

// Every counted row of the spilled sessions (valid, past the skip), a block at a time.
template <class F>
void for_each_counted_row(const std::vector<const SessionData*>& sessions, std::size_t skip, F&& f) {
  for (const SessionData* s : sessions) {
    const SpilledRows& r = *s->spilled;
    for_each_row_block(r, std::min(skip, r.rows / 2), [&](std::size_t, const io::Rows<float>& block) {
      for (Eigen::Index k = 0; k < block.rows(); ++k)
        if (block(k, r.layout.valid()) != 0.0f) f(block.row(k).data());
    });
  }
}

// A float's bits as an unsigned key in the floats' order (negatives
// reversed below the positives), and back.
std::uint32_t key_of(float x) noexcept {
  const auto u = std::bit_cast<std::uint32_t>(x);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}
float float_of(std::uint32_t key) noexcept { return std::bit_cast<float>((key & 0x80000000u) ? (key & 0x7fffffffu) : ~key); }

// The value of rank `rank` (0-based, ascending) of each channel among the
// counted rows: by the top 16 bits of the key in one pass, then the low 16
// within that bucket in a second.
std::vector<float> order_statistic(const std::vector<const SessionData*>& sessions, std::size_t skip, int channels, std::uint64_t rank) {
  std::vector<std::uint64_t> high(std::size_t(channels) << 16, 0);
  for_each_counted_row(sessions, skip, [&](const float* row) {
    for (int c = 0; c < channels; ++c) ++high[(std::size_t(c) << 16) | (key_of(row[c]) >> 16)];
  });
  auto bucket = std::vector<std::uint32_t>(std::size_t(channels));
  auto within = std::vector<std::uint64_t>(std::size_t(channels));
  for (int c = 0; c < channels; ++c) {
    std::uint64_t below = 0;
    std::uint32_t b = 0;
    while (below + high[(std::size_t(c) << 16) | b] <= rank) below += high[(std::size_t(c) << 16) | b++];
    bucket[std::size_t(c)] = b;
    within[std::size_t(c)] = rank - below;
  }
  std::vector<std::uint64_t> low(std::size_t(channels) << 16, 0);
  for_each_counted_row(sessions, skip, [&](const float* row) {
    for (int c = 0; c < channels; ++c) {
      const std::uint32_t k = key_of(row[c]);
      if ((k >> 16) == bucket[std::size_t(c)]) ++low[(std::size_t(c) << 16) | (k & 0xffffu)];
    }
  });
  auto out = std::vector<float>(std::size_t(channels));
  for (int c = 0; c < channels; ++c) {
    std::uint64_t below = 0;
    std::uint32_t b = 0;
    while (below + low[(std::size_t(c) << 16) | b] <= within[std::size_t(c)]) below += low[(std::size_t(c) << 16) | b++];
    out[std::size_t(c)] = float_of((bucket[std::size_t(c)] << 16) | b);
  }
  return out;
}

// percentile_in_place's arithmetic (core/statistics.hpp) on ranks chosen here.
Eigen::VectorXd quantile(const std::vector<const SessionData*>& sessions, std::size_t skip, int channels, std::uint64_t n, double q) {
  const double pos = q * double(n - 1);
  const auto lo = std::uint64_t(std::floor(pos));
  const double frac = pos - double(lo);
  const std::vector<float> a = order_statistic(sessions, skip, channels, lo);
  Eigen::VectorXd out(channels);
  if (frac == 0.0 || lo + 1 == n) {
    for (int c = 0; c < channels; ++c) out[c] = double(a[std::size_t(c)]);
    return out;
  }
  const std::vector<float> b = order_statistic(sessions, skip, channels, lo + 1);
  for (int c = 0; c < channels; ++c) out[c] = double(a[std::size_t(c)]) + frac * (double(b[std::size_t(c)]) - double(a[std::size_t(c)]));
  return out;
}

}  // namespace

signal::EmgRange fit_session_range(const std::vector<const SessionData*>& sessions, const signal::EmgRangeOptions& o) {
  if (sessions.empty() || !sessions.front()->spilled) {
    std::vector<const signal::AlignedSession*> aligned;
    for (const SessionData* s : sessions) aligned.push_back(s->aligned.get());
    return signal::fit_emg_range(aligned, o);
  }
  if (!(o.low_quantile >= 0.0 && o.low_quantile < o.high_quantile && o.high_quantile <= 1.0))
    throw ConfigError("normalisation quantiles must satisfy 0 <= low < high <= 1 (got " + std::to_string(o.low_quantile) + ", " +
                      std::to_string(o.high_quantile) + ")");
  const int channels = sessions.front()->spilled->layout.channels;
  for (const SessionData* s : sessions)
    if (!s->spilled || s->spilled->layout.channels != channels)
      throw InputError("session " + s->source + " has " + std::to_string(s->aligned->channels()) + " sEMG channels, the others " +
                       std::to_string(channels));
  signal::EmgRange r;
  r.min = Eigen::VectorXd::Constant(channels, std::numeric_limits<double>::infinity());
  r.max = Eigen::VectorXd::Constant(channels, -std::numeric_limits<double>::infinity());
  std::uint64_t n = 0;
  for_each_counted_row(sessions, o.skip_samples, [&](const float* row) {
    ++n;
    for (int c = 0; c < channels; ++c) {
      r.min[c] = std::min(r.min[c], double(row[c]));
      r.max[c] = std::max(r.max[c], double(row[c]));
    }
  });
  if (n == 0 || !std::isfinite(r.min.sum())) throw InputError("no valid sEMG samples to fit the normalisation range on");
  if (o.low_quantile > 0.0) r.min = quantile(sessions, o.skip_samples, channels, n, o.low_quantile);
  if (o.high_quantile < 1.0) r.max = quantile(sessions, o.skip_samples, channels, n, o.high_quantile);
  for (Eigen::Index c = 0; c < channels; ++c)
    if (!(r.max[c] > r.min[c])) r.max[c] = r.min[c] + 1.0;
  return r;
}

}  // namespace midhmi::train
