#include "midhmi/signal/resample.hpp"

#include "midhmi/geometry/interpolation.hpp"

namespace midhmi::signal {
namespace {

std::size_t next(std::size_t i, std::size_t n) { return std::min(i + 1, n - 1); }

// Prepares `r` for t_dst.size() targets of `cols` columns, records the
// source gaps, and calls f(target, i, fraction) for each target that lies
// in [t_src[i], t_src[i + 1]] across no gap; the rest stay invalid. Both
// clocks increase.
template <class F>
void walk(Resampled& r, const std::string& stream, const std::vector<double>& t_src, Eigen::Index cols,
          const std::vector<double>& t_dst, double max_gap_s, F f) {
  r.values = io::Rows<double>::Zero(Eigen::Index(t_dst.size()), cols);
  r.valid.assign(t_dst.size(), 0);
  r.gaps = find_gaps(stream, t_src, max_gap_s);
  if (t_src.empty()) return;
  std::size_t i = 0;
  for (std::size_t k = 0; k < t_dst.size(); ++k) {
    const double t = t_dst[k];
    if (t < t_src.front() || t > t_src.back()) continue;
    // t_src[i] <= t < t_src[i + 1], or t is the last source time.
    while (i + 1 < t_src.size() && t_src[i + 1] <= t) ++i;
    const auto a = interpolation_fraction(t, t_src[i], t_src[next(i, t_src.size())], max_gap_s);
    if (!a) continue;
    f(k, i, *a);
    r.valid[k] = 1;
  }
}

}  // namespace

std::vector<Gap> find_gaps(const std::string& stream, const std::vector<double>& t, double max_gap_s) {
  std::vector<Gap> gaps;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] - t[i - 1] > max_gap_s) gaps.push_back({stream, t[i - 1], t[i]});
  return gaps;
}

Resampled resample_linear(const std::string& stream, const std::vector<double>& t_src, const io::Rows<double>& v,
                          const std::vector<double>& t_dst, double max_gap_s) {
  Resampled r;
  walk(r, stream, t_src, v.cols(), t_dst, max_gap_s, [&](std::size_t k, std::size_t i, double a) {
    r.values.row(Eigen::Index(k)) = (1 - a) * v.row(Eigen::Index(i)) + a * v.row(Eigen::Index(next(i, t_src.size())));
  });
  return r;
}

Resampled resample_slerp(const std::string& stream, const std::vector<double>& t_src, const io::Rows<double>& q,
                         const std::vector<double>& t_dst, double max_gap_s) {
  auto quat = [&](std::size_t i) {
    const Eigen::Index r = Eigen::Index(i);
    return Quatd::from_wxyz(q(r, 0), q(r, 1), q(r, 2), q(r, 3));
  };
  Resampled r;
  walk(r, stream, t_src, 4, t_dst, max_gap_s, [&](std::size_t k, std::size_t i, double a) {
    const Quatd s = slerp(quat(i), quat(next(i, t_src.size())), a);
    r.values.row(Eigen::Index(k)) << s.w(), s.x(), s.y(), s.z();
  });
  return r;
}

}  // namespace midhmi::signal
