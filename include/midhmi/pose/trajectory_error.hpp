#pragma once
// Position error of an inertial trajectory against motion capture, by the
// PyShoe authors' metric (Wagstaff et al.; the foot-mounted data set in
// docs/evaluation.md), so that figures compare with theirs:
//  1. both trajectories are shifted to start at the origin;
//  2. the estimate is turned about the vertical so that its position at the
//     first sample where its horizontal distance from the start reaches
//     0.8 m points like the ground truth's at that sample (if it never gets
//     that far, sample 300 is used, as the authors do);
//  3. ARMSE = mean over samples of sqrt(mean over the d axes of err^2),
//     for d = 2 (x, y) or 3. Note the mean over axes inside the root: the
//     2-D figure is the Euclidean horizontal error divided by sqrt(2).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace midhmi {

/// The PyShoe authors' error figures of one trajectory (pyshoe_trajectory_error()).
struct TrajectoryError {
  double armse_2d = 0.0;        ///< m, the authors' headline figure
  double armse_3d = 0.0;        ///< m
  double mean_horizontal = 0.0; ///< m, mean Euclidean x-y error (= sqrt(2) x armse_2d for isotropic errors)
  double path_length_2d = 0.0;  ///< m, horizontal distance travelled by the ground truth
  double heading_rad = 0.0;     ///< the rotation applied to the estimate
  std::size_t align_index = 0;  ///< the sample whose direction set heading_rad
  /// armse_2d as a fraction of the distance travelled.
  double fraction_of_distance() const noexcept { return path_length_2d > 0 ? armse_2d / path_length_2d : 0.0; }
};

/// The rotation about z that takes the estimate's direction at `index` to
/// the truth's (both relative to their first sample).
double heading_alignment(const Eigen::Vector3d& est_rel, const Eigen::Vector3d& truth_rel) noexcept;

/// The PyShoe authors' metric of `estimate` against `truth` (one position
/// per sample, same length, m), as the top of this file describes:
/// `align_distance` (m) and `fallback_index` are the alignment rule's
/// 0.8 m and sample 300. ConfigError for trajectories of different lengths
/// or empty ones.
TrajectoryError pyshoe_trajectory_error(const std::vector<Eigen::Vector3d>& estimate,
                                        const std::vector<Eigen::Vector3d>& truth, double align_distance = 0.8,
                                        std::size_t fallback_index = 300);

}  // namespace midhmi
