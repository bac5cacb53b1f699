#pragma once
// Resampling a stream onto another stream's clock (the sEMG clock): vectors
// linearly, quaternions by slerp, between the two source samples that
// bracket each target time. Targets outside the source's span, or inside a
// gap longer than max_gap_s, are marked invalid and reported, never filled.
#include <optional>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"

namespace midhmi::signal {

struct Gap {
  std::string stream;
  double t_from = 0, t_to = 0;  ///< the two source samples around the gap
};

/// The rule for one target time t between two source samples at
/// t0 <= t <= t1 (t1 == t0 when t is the last source time): the fraction
/// of the way from t0 to t1, or nothing when the samples are further apart
/// than max_gap_s. On a source sample (t == t0) the fraction is 0 even at
/// the edge of a gap. Offline resampling and the streaming alignment
/// (QuaternionHistory) both decide by it.
inline std::optional<double> interpolation_fraction(double t, double t0, double t1, double max_gap_s) noexcept {
  if (t == t0) return 0.0;
  const double span = t1 - t0;
  if (span > max_gap_s) return std::nullopt;
  return (t - t0) / span;
}

/// The gaps of a stream: consecutive samples further apart than max_gap_s.
std::vector<Gap> find_gaps(const std::string& stream, const std::vector<double>& t, double max_gap_s);

struct Resampled {
  io::Rows<double> values;           ///< targets x columns
  std::vector<std::uint8_t> valid;   ///< 1 where the value was interpolated
  std::vector<Gap> gaps;             ///< the source gaps longer than the limit
};

/// Linear interpolation of each column of v (rows = samples at t_src).
Resampled resample_linear(const std::string& stream, const std::vector<double>& t_src, const io::Rows<double>& v,
                          const std::vector<double>& t_dst, double max_gap_s);

/// Slerp of unit quaternions (w, x, y, z rows), along the shorter arc.
Resampled resample_slerp(const std::string& stream, const std::vector<double>& t_src, const io::Rows<double>& q,
                         const std::vector<double>& t_dst, double max_gap_s);

}  // namespace midhmi::signal
