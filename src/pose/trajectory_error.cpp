#include "midhmi/pose/trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi {

double heading_alignment(const Eigen::Vector3d& est_rel, const Eigen::Vector3d& truth_rel) noexcept {
  const double a = std::atan2(est_rel.y(), est_rel.x());
  const double b = std::atan2(truth_rel.y(), truth_rel.x());
  return std::remainder(b - a, 2.0 * 3.14159265358979323846);
}

TrajectoryError pyshoe_trajectory_error(const std::vector<Eigen::Vector3d>& estimate,
                                        const std::vector<Eigen::Vector3d>& truth, double align_distance,
                                        std::size_t fallback_index) {
  if (estimate.size() != truth.size() || estimate.empty()) {
    throw ConfigError("trajectory error needs two non-empty trajectories of equal length (got " +
                      std::to_string(estimate.size()) + " and " + std::to_string(truth.size()) + " samples)");
  }
  const std::size_t n = estimate.size();
  const Eigen::Vector3d e0 = estimate.front(), g0 = truth.front();
  TrajectoryError r;
  r.align_index = std::min(fallback_index, n - 1);
  for (std::size_t k = 0; k < n; ++k) {
    if ((estimate[k] - e0).head<2>().norm() >= align_distance) {
      r.align_index = k;
      break;
    }
  }
  r.heading_rad = heading_alignment(estimate[r.align_index] - e0, truth[r.align_index] - g0);
  const double c = std::cos(r.heading_rad), s = std::sin(r.heading_rad);
  double sum2 = 0.0, sum3 = 0.0, sum_h = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d e = estimate[k] - e0, g = truth[k] - g0;
    const Eigen::Vector3d er(c * e.x() - s * e.y(), s * e.x() + c * e.y(), e.z());
    const Eigen::Vector3d d = er - g;
    sum2 += std::sqrt(d.head<2>().squaredNorm() / 2.0);
    sum3 += std::sqrt(d.squaredNorm() / 3.0);
    sum_h += d.head<2>().norm();
    if (k > 0) r.path_length_2d += (truth[k] - truth[k - 1]).head<2>().norm();
  }
  r.armse_2d = sum2 / double(n);
  r.armse_3d = sum3 / double(n);
  r.mean_horizontal = sum_h / double(n);
  return r;
}

}  // namespace midhmi
