// Calibration of q_offset from orientation arrays (calib/calibration.hpp),
// as `midhmi calibrate` does from CSV files.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "midhmi/calib/calibration.hpp"
#include "options.hpp"
#include "quaternions.hpp"

namespace midhmi::python {
namespace {

const OptionTable<calib::CalibrationOptions>& calibration_options() {
  using O = calib::CalibrationOptions;
  static const OptionTable<O> table = {
      field("estimate_mount", &O::estimate_mount, "also estimate q_mount = imubody_q_mocapbody (rotation about two or more axes)"),
      field("estimate_time_offset", &O::estimate_time_offset, "estimate the clock offset by cross-correlating the angular rates first"),
      field("huber_deg", &O::huber_deg, "Huber scale: residual angles above it count linearly"),
      field("inlier_deg", &O::inlier_deg, "residual angle below which a sample is an inlier"),
      field("max_gap_s", &O::max_gap_s, "the motion capture is not interpolated across gaps wider than this"),
      field("max_time_offset_s", &O::max_time_offset_s, "search range of the clock offset"),
      field("min_samples", &O::min_samples, "fewer paired samples are refused (at least 3)"),
      field("min_axis_spread_deg", &O::min_axis_spread_deg, "with estimate_mount: the rotation axes' least spread"),
      field("max_iterations", &O::max_iterations, "of the solver"),
  };
  return table;
}

calib::OrientationSeries series(py::handle t_obj, py::handle q_obj, const std::string& t_name, const std::string& q_name) {
  const Array<double> t = time_array(t_obj, t_name);
  const Array<double> q = as_array<double>(q_obj, q_name);
  check_shape(q, q_name, {{-1, "N"}, {4, "4"}});
  check_rows(q, q_name, t.size(), t_name);
  calib::OrientationSeries s;
  s.t.assign(t.data(), t.data() + t.size());
  s.q = quaternion_rows(q, q_name);
  return s;
}

py::object optional_quat(const std::optional<Quatd>& q) { return q ? py::object(wxyz(*q)) : py::object(py::none()); }

py::dict report_dict(const calib::CalibrationReport& r) {
  py::dict d;
  d["q_offset"] = wxyz(r.q_offset);
  d["q_mount"] = optional_quat(r.q_mount);
  d["time_offset_s"] = r.time_offset_s ? py::object(py::float_(*r.time_offset_s)) : py::object(py::none());
  d["time_offset_correlation"] = r.time_offset_correlation ? py::object(py::float_(*r.time_offset_correlation)) : py::object(py::none());
  d["q_offset_closed_form"] = wxyz(r.q_offset_closed_form);
  d["q_mount_closed_form"] = optional_quat(r.q_mount_closed_form);
  d["rms_deg"] = r.rms_deg;
  d["max_deg"] = r.max_deg;
  d["inlier_rms_deg"] = r.inlier_rms_deg;
  d["inlier_fraction"] = r.inlier_fraction;
  d["samples"] = r.samples;
  d["dropped"] = r.dropped;
  d["sigma_deg"] = vector_array(std::vector<double>(r.sigma_deg.begin(), r.sigma_deg.end()));
  d["q_offset_covariance"] = eigen_array(r.q_offset_covariance);
  d["sigma_mount_deg"] = r.sigma_mount_deg ? py::object(vector_array(std::vector<double>(r.sigma_mount_deg->begin(), r.sigma_mount_deg->end())))
                                           : py::object(py::none());
  d["q_mount_covariance"] = r.q_mount_covariance ? py::object(eigen_array(*r.q_mount_covariance)) : py::object(py::none());
  d["axis_spread_deg"] = r.axis_spread_deg ? py::object(py::float_(*r.axis_spread_deg)) : py::object(py::none());
  d["iterations"] = r.iterations;
  d["converged"] = r.converged;
  d["warnings"] = r.warnings;
  return d;
}

}  // namespace

void bind_calibration(py::module_& m) {
  m.attr("CALIBRATION_OPTIONS") = option_values(calib::CalibrationOptions{}, calibration_options());
  const std::string doc =
      "Estimates q_offset = world_q_imuworld (docs/calibration.md) from the IMU's on-board orientations\n"
      "imu_q = imuworld_q_imubody at imu_t and the motion capture's mocap_q = world_q_mocapbody at mocap_t\n"
      "(float64; t [N] in seconds, strictly increasing, each on its own clock; q [N, 4] w x y z, normalised), by the\n"
      "robust fit of `midhmi calibrate`. Returns a dict: q_offset, q_mount, time_offset_s, the closed forms, residuals\n"
      "(rms_deg, max_deg, inlier_rms_deg, inlier_fraction), samples, dropped, sigma_deg and q_offset_covariance (rad^2,\n"
      "about the world axes; sigma_deg is the square root of its diagonal, in degrees), the same for q_mount, iterations,\n"
      "converged, warnings. InputError (DegenerateData) for data that do not determine the estimate.\n\nOptions:\n" +
      option_docs(calibration_options());
  m.def(
      "calibrate",
      [](py::handle imu_t, py::handle imu_q, py::handle mocap_t, py::handle mocap_q, const py::kwargs& kw) {
        calib::CalibrationOptions o;
        apply_options(o, calibration_options(), kw, "calibrate");
        const calib::OrientationSeries imu = series(imu_t, imu_q, "calibrate: imu_t", "calibrate: imu_q");
        const calib::OrientationSeries mocap = series(mocap_t, mocap_q, "calibrate: mocap_t", "calibrate: mocap_q");
        calib::CalibrationReport r;
        {
          py::gil_scoped_release unlocked;
          r = calib::calibrate(imu, mocap, o);
        }
        return report_dict(r);
      },
      py::arg("imu_t"), py::arg("imu_q"), py::arg("mocap_t"), py::arg("mocap_q"), doc.c_str());
}

}  // namespace midhmi::python
