#pragma once
// The library's one seeded random stream: parameter initialisation,
// dropout masks and shuffles in training, the trees of the random forest,
// the simulator. SplitMix64 with distributions of our own: the std::
// distributions (and std::shuffle) are implementation-defined, so a seed
// would give other numbers with another standard library; these give the
// same numbers with every compiler and standard library.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

namespace midhmi {

/// SplitMix64's increment (2^64 / the golden ratio).
inline constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

/// SplitMix64's finaliser: well-spread, independent-looking seeds from
/// consecutive integers (one per tree of a forest, per subject, ...).
constexpr std::uint64_t mix_seed(std::uint64_t x) noexcept {
  x += kGoldenGamma;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A seed for stream `b` of a study seeded with `a` (subject b, session b, ...).
constexpr std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) noexcept { return mix_seed(a + kGoldenGamma * b); }

/// The library's one seeded random stream (SplitMix64): the same numbers
/// on every standard library, for the classifiers, the trainer and the simulator.
class Rng {
 public:
  /// The stream of `seed`.
  explicit Rng(std::uint64_t seed = 0) noexcept : state_(seed) {}

  /// 64 random bits (SplitMix64).
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += kGoldenGamma);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform on [0, 1), 53 random bits.
  double uniform() noexcept { return double(next() >> 11) * 0x1.0p-53; }
  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Uniform on [-bound, bound).
  double symmetric(double bound) noexcept { return bound * (2.0 * uniform() - 1.0); }
  /// Uniform in 0 .. n-1 (n >= 1), by rejection: no modulo bias. (The
  /// rejection is taken with probability below n / 2^64, so this is
  /// next() % n in practice.)
  std::uint64_t below(std::uint64_t n) noexcept {
    constexpr std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
    const std::uint64_t limit = max - max % n;  // a multiple of n draws map evenly
    std::uint64_t r = next();
    while (r >= limit) r = next();
    return r % n;
  }
  /// Standard normal, by Marsaglia's polar method (the second value of a
  /// pair is kept for the next call).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }
  /// Normal with mean `mean` and standard deviation `sd` (0 when sd <= 0, drawing nothing).
  double normal(double mean, double sd) noexcept { return sd > 0 ? mean + sd * normal() : mean; }
  /// True with probability p.
  bool bernoulli(double p) noexcept { return uniform() < p; }

  /// A seed for an independent stream (a sub-layer, the dropout masks).
  std::uint64_t fork() noexcept { return next(); }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Fisher-Yates shuffle of a random-access range (std::shuffle's result
/// differs between standard libraries).
template <class V>
void shuffle(V& v, Rng& rng) noexcept {
  for (std::size_t i = v.size(); i > 1; --i) {
    using std::swap;
    swap(v[i - 1], v[std::size_t(rng.below(i))]);
  }
}

}  // namespace midhmi
