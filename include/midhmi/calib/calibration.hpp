#pragma once
// Calibration of the IMU-to-world offset q_offset = world_q_imuworld
// (docs/calibration.md): given the IMU's on-board orientation
// imuworld_q_imubody(t) and the motion-capture orientation
// world_q_mocapbody(t) of the same body,
//
//   world_q_mocapbody(t) = q_offset * imuworld_q_imubody(t) * q_mount
//
// with q_mount = imubody_q_mocapbody the identity unless it is estimated.
// A robust (Huber) nonlinear least-squares fit on the rotation manifold,
// started from closed forms.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "midhmi/calib/degenerate_data.hpp"
#include "midhmi/calib/orientation_series.hpp"
#include "midhmi/calib/pairing.hpp"

namespace midhmi::calib {

struct CalibrationOptions {
  /// Also estimate q_mount (otherwise the identity: the IMU body is the
  /// motion-capture body). Needs rotation about at least two axes.
  bool estimate_mount = false;
  /// Estimate the clock offset by cross-correlation first, and pair the
  /// samples with it (otherwise the clocks are taken to agree).
  bool estimate_time_offset = false;
  /// Huber scale a, in degrees: residual angles below a count
  /// quadratically, above it linearly.
  double huber_deg = 2.0;
  /// A sample is an inlier when its residual angle is below this.
  double inlier_deg = 5.0;
  /// Motion-capture samples further apart than this are not interpolated
  /// across (occlusions).
  double max_gap_s = 0.1;
  /// Search range of the clock offset.
  double max_time_offset_s = 0.5;
  /// Fewer paired samples than this are refused (DegenerateData). At least 3.
  std::size_t min_samples = 10;
  /// With estimate_mount, the relative-rotation axes must spread at least
  /// this far from one direction (axis_spread_deg()).
  double min_axis_spread_deg = 5.0;
  int max_iterations = 100;
};

struct CalibrationReport {
  /// world_q_imuworld, canonical.
  Quatd q_offset;
  /// imubody_q_mocapbody, canonical; set when estimated.
  std::optional<Quatd> q_mount;
  /// Added to IMU timestamps to put them on the motion-capture clock; set
  /// when estimated.
  std::optional<double> time_offset_s;
  /// Normalised cross-correlation at the time-offset peak; set with it.
  std::optional<double> time_offset_correlation;

  /// The closed-form initial values the fit started from.
  Quatd q_offset_closed_form;
  std::optional<Quatd> q_mount_closed_form;

  /// Residual angles |log(measured^-1 * predicted)| after the fit, over
  /// all paired samples (outliers included), and over the inliers.
  double rms_deg = 0.0;
  double max_deg = 0.0;
  double inlier_rms_deg = 0.0;
  /// Fraction of paired samples with residual angle below inlier_deg.
  double inlier_fraction = 0.0;
  /// Below this inlier fraction the report carries a warning.
  static constexpr double kMinInlierFraction = 0.5;
  /// Paired samples the fit used.
  std::size_t samples = 0;
  /// IMU samples dropped outside the overlap or in motion-capture gaps.
  std::size_t dropped = 0;

  /// 1-sigma uncertainty of q_offset, in degrees, as rotation angles about
  /// the world x, y, z axes (a left perturbation q_offset -> exp(phi)
  /// q_offset with phi in world axes).
  std::array<double, 3> sigma_deg{};
  /// The same for q_mount, about the IMU body x, y, z axes; set with q_mount.
  std::optional<std::array<double, 3>> sigma_mount_deg;
  /// The covariance of that perturbation phi (rad^2, world axes), whose
  /// diagonal sigma_deg is; and of q_mount's (body axes), set with q_mount.
  Eigen::Matrix3d q_offset_covariance = Eigen::Matrix3d::Zero();
  std::optional<Eigen::Matrix3d> q_mount_covariance;
  /// The relative-rotation axis spread (axis_spread_deg()); set with q_mount.
  std::optional<double> axis_spread_deg;

  int iterations = 0;
  bool converged = false;
  /// Signs that the estimate may not mean what it should, in words: most
  /// samples outliers (the model does not fit: an unestimated mount or clock
  /// offset?), or the solver stopping before convergence.
  std::vector<std::string> warnings;
};

/// The whole calibration: time offset (optional), pairing, degeneracy
/// checks, closed-form initial values, the robust fit and its covariance.
/// Throws InputError for malformed series, DegenerateData for data that do
/// not determine the estimate, ConfigError for invalid options.
CalibrationReport calibrate(const OrientationSeries& imu, const OrientationSeries& mocap,
                            const CalibrationOptions& options = {});

/// The closed form of q_offset for a known mount: the quaternion average of
/// the per-sample estimates world_q_mocapbody * q_mount^-1 *
/// imuworld_q_imubody^-1.
Quatd offset_closed_form(const PairedSamples& samples, const Quatd& q_mount = Quatd::identity());

}  // namespace midhmi::calib
