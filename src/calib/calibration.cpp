#include "midhmi/calib/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "midhmi/calib/mount_closed_form.hpp"
#include "midhmi/calib/quaternion_average.hpp"
#include "midhmi/calib/time_offset.hpp"
#include "midhmi/core/error.hpp"
#include "rotation_fit.hpp"

namespace midhmi::calib {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

void check(const CalibrationOptions& o) {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) throw ConfigError(std::string("calibration: ") + name + " must be positive");
  };
  positive(o.huber_deg, "huber_deg");
  positive(o.inlier_deg, "inlier_deg");
  positive(o.max_gap_s, "max_gap_s");
  positive(o.max_time_offset_s, "max_time_offset_s");
  if (o.min_samples < 3) throw ConfigError("calibration: min_samples must be at least 3");
  if (!(o.min_axis_spread_deg >= 0)) throw ConfigError("calibration: min_axis_spread_deg must not be negative");
  if (o.max_iterations < 1) throw ConfigError("calibration: max_iterations must be at least 1");
}

std::string span_of(const OrientationSeries& s) {
  std::ostringstream os;
  os.precision(6);
  if (s.empty()) return "no samples";
  os << s.size() << " samples, " << s.t.front() << " to " << s.t.back() << " s";
  return os.str();
}

void require_enough(const PairedSamples& paired, const OrientationSeries& imu, const OrientationSeries& mocap,
                    const CalibrationOptions& o, double time_offset_s) {
  if (paired.size() >= o.min_samples) return;
  std::ostringstream os;
  os << "calibration: only " << paired.size() << " IMU samples could be paired with the motion capture (at least "
     << o.min_samples << " are needed; IMU " << span_of(imu) << ", motion capture " << span_of(mocap);
  if (time_offset_s != 0) os << ", IMU shifted by " << time_offset_s << " s";
  os << "; " << paired.outside_overlap << " outside the common time range, " << paired.in_gaps
     << " in motion-capture gaps over " << o.max_gap_s << " s): record both streams together for longer";
  if (o.estimate_time_offset) {
    os << ", or check that the timestamps share an origin";
  } else {
    os << ", or estimate the time offset if the clocks differ";
  }
  throw DegenerateData(os.str());
}

std::array<double, 3> sigma_deg_of(const Eigen::Matrix3d& covariance) {
  return {std::sqrt(covariance(0, 0)) / kDeg, std::sqrt(covariance(1, 1)) / kDeg, std::sqrt(covariance(2, 2)) / kDeg};
}

// The mount needs rotation about two axes (docs/calibration.md, Degenerate data).
double require_spread(const RelativeRotations& relative, const CalibrationOptions& o) {
  const double spread = relative.imubody.size() >= 2 ? axis_spread_deg(relative.imubody) : 0.0;
  if (spread >= o.min_axis_spread_deg) return spread;
  std::ostringstream os;
  os.precision(3);
  os << "calibration: the IMU rotates about one axis only (relative-rotation axes spread " << spread
     << " deg from one direction, at least " << o.min_axis_spread_deg
     << " deg needed), so the mounting rotation about that axis cannot be determined: record rotations about "
        "at least two different axes, or calibrate without estimating the mount";
  throw DegenerateData(os.str());
}

void summarise_residuals(const std::vector<double>& angles, const CalibrationOptions& o, CalibrationReport& r) {
  double sum_sq = 0, inlier_sum_sq = 0, max_angle = 0;
  std::size_t inliers = 0;
  for (const double a : angles) {
    sum_sq += a * a;
    max_angle = std::max(max_angle, a);
    if (a < o.inlier_deg * kDeg) {
      ++inliers;
      inlier_sum_sq += a * a;
    }
  }
  const auto n = static_cast<double>(angles.size());
  r.rms_deg = std::sqrt(sum_sq / n) / kDeg;
  r.max_deg = max_angle / kDeg;
  r.inlier_fraction = static_cast<double>(inliers) / n;
  r.inlier_rms_deg = inliers ? std::sqrt(inlier_sum_sq / static_cast<double>(inliers)) / kDeg : 0.0;
}

void add_warnings(const CalibrationOptions& o, CalibrationReport& r) {
  if (r.inlier_fraction < CalibrationReport::kMinInlierFraction) {
    std::ostringstream os;
    os.precision(3);
    os << "only " << 100 * r.inlier_fraction << "% of the samples fit within " << o.inlier_deg << " deg (residual rms "
       << r.rms_deg << " deg): the model does not describe the data";
    if (!o.estimate_mount) os << "; is the IMU mounted rotated against the motion-capture body (estimate the mount)?";
    if (!o.estimate_time_offset) os << "; do the clocks differ (estimate the time offset)?";
    r.warnings.push_back(os.str());
  }
  if (!r.converged) {
    r.warnings.push_back("the solver stopped after " + std::to_string(r.iterations) + " iterations without converging");
  }
}

}  // namespace

Quatd offset_closed_form(const PairedSamples& samples, const Quatd& q_mount) {
  // Each sample alone gives q_offset = world_q_mocapbody q_mount^-1 imuworld_q_imubody^-1.
  std::vector<Quatd> estimates(samples.size());
  const Quatd mocapbody_q_imubody = q_mount.inverse();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    estimates[i] = samples.world_q_mocapbody[i] * mocapbody_q_imubody * samples.imuworld_q_imubody[i].inverse();
  }
  return average_quaternions(estimates);
}

CalibrationReport calibrate(const OrientationSeries& imu, const OrientationSeries& mocap,
                            const CalibrationOptions& options) {
  check(options);
  validate(imu, "IMU");
  validate(mocap, "motion capture");
  CalibrationReport report;

  if (options.estimate_time_offset) {
    TimeOffsetOptions to;
    to.max_offset_s = options.max_time_offset_s;
    to.max_gap_s = options.max_gap_s;
    const TimeOffsetEstimate e = estimate_time_offset(imu, mocap, to);
    report.time_offset_s = e.offset_s;
    report.time_offset_correlation = e.correlation;
  }
  const double time_offset_s = report.time_offset_s.value_or(0.0);
  const PairedSamples paired = pair_by_slerp(imu, mocap, time_offset_s, options.max_gap_s);
  require_enough(paired, imu, mocap, options, time_offset_s);

  if (options.estimate_mount) {
    const RelativeRotations relative = relative_rotations(paired.imuworld_q_imubody, paired.world_q_mocapbody);
    report.axis_spread_deg = require_spread(relative, options);
    report.q_mount_closed_form = mount_closed_form(relative);
  }
  report.q_offset_closed_form = offset_closed_form(paired, report.q_mount_closed_form.value_or(Quatd::identity()));

  const detail::RotationFit fit = detail::fit_rotations(paired, report.q_offset_closed_form, report.q_mount_closed_form,
                                                        options.huber_deg * kDeg, options.max_iterations);
  report.q_offset = fit.q_offset;
  report.q_mount = fit.q_mount;
  report.sigma_deg = sigma_deg_of(fit.offset_covariance);
  report.q_offset_covariance = fit.offset_covariance;
  if (fit.mount_covariance) {
    report.sigma_mount_deg = sigma_deg_of(*fit.mount_covariance);
    report.q_mount_covariance = fit.mount_covariance;
  }
  report.samples = paired.size();
  report.dropped = paired.outside_overlap + paired.in_gaps;
  report.iterations = fit.iterations;
  report.converged = fit.converged;
  summarise_residuals(fit.residual_angle, options, report);
  add_warnings(options, report);
  return report;
}

}  // namespace midhmi::calib
