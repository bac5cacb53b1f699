#include "midhmi/report/emg_energy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "midhmi/report/html.hpp"

namespace midhmi::report {

GridShape grid_shape(const std::string& layout, int channels) {
  std::string s;
  for (char c : layout)
    if (c != ' ') s += c;
  const auto x = s.find_first_of("xX");
  if (x != std::string::npos && x > 0 && x + 1 < s.size()) {
    try {
      std::size_t used_r = 0, used_c = 0;
      const int r = std::stoi(s.substr(0, x), &used_r), c = std::stoi(s.substr(x + 1), &used_c);
      if (used_r == x && used_c == s.size() - x - 1 && r > 0 && c > 0 && r * c == channels) return {r, c};
    } catch (const std::exception&) {
      // not a layout: the single row below
    }
  }
  return {1, std::max(channels, 1)};
}

std::vector<double> channel_rms(const io::EmgStream& emg, double t_from, double t_to) {
  const int c = emg.channels();
  std::vector<double> out(std::size_t(std::max(c, 0)), std::numeric_limits<double>::quiet_NaN());
  const auto b = std::lower_bound(emg.t.begin(), emg.t.end(), t_from);
  const auto e = std::lower_bound(emg.t.begin(), emg.t.end(), t_to);
  const Eigen::Index i0 = Eigen::Index(b - emg.t.begin()), n = Eigen::Index(e - b);
  if (n <= 0) return out;
  for (int ch = 0; ch < c; ++ch) {
    const auto col = emg.data.col(ch).segment(i0, n).cast<double>();
    const double mean = col.mean();
    out[std::size_t(ch)] = std::sqrt((col.array() - mean).square().mean());
  }
  return out;
}

std::vector<EnergyMoment> energy_moments(const io::Recording& r, std::size_t max_panels) {
  std::vector<EnergyMoment> all;
  if (max_panels == 0 || !r.emg || r.emg->size() == 0) return all;
  if (r.labels && r.labels->size() > 0) {
    const auto& l = *r.labels;
    for (std::size_t i = 0; i < l.size(); ++i) {
      const double len = l.t_end[i] - l.t_start[i], mid = 0.5 * (l.t_start[i] + l.t_end[i]);
      const double half = 0.5 * std::min(1.0, 0.5 * len);
      const int g = l.gesture[i];
      const std::string name = g >= 0 && std::size_t(g) < l.names.size() ? l.names[std::size_t(g)] : std::to_string(g);
      all.push_back({mid - half, mid + half, name + "  " + format_fixed(mid, 1) + " s"});
    }
  } else {
    const double t0 = r.emg->t.front(), t1 = r.emg->t.back();
    for (std::size_t k = 0; k < max_panels; ++k) {
      const double mid = t0 + (t1 - t0) * (double(k) + 0.5) / double(max_panels);
      const double half = std::min(0.5, 0.5 * (t1 - t0) / double(max_panels));
      all.push_back({mid - half, mid + half, format_fixed(mid, 1) + " s"});
    }
  }
  if (all.size() <= max_panels) return all;
  if (max_panels == 1) return {all[all.size() / 2]};
  std::vector<EnergyMoment> kept;
  for (std::size_t k = 0; k < max_panels; ++k)
    kept.push_back(all[std::size_t(std::llround(double(k) * double(all.size() - 1) / double(max_panels - 1)))]);
  return kept;
}

}  // namespace midhmi::report
