// midhmi calibrate: q_offset (and optionally the mount and the clock
// offset) from an IMU orientation CSV and a motion-capture orientation CSV.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "midhmi/calib/calibration.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/io/csv.hpp"

namespace midhmi::cli {
namespace {

constexpr const char* kEpilog =
    "Input: two CSV files with a header row and the columns\n"
    "  t              timestamp in seconds, strictly increasing (each file on its own clock)\n"
    "  qw, qx, qy, qz orientation quaternion, Hamilton, (w, x, y, z) order; normalised on reading\n"
    "The IMU file holds the on-board orientation imuworld_q_imubody; the motion-capture\n"
    "file holds world_q_mocapbody. Other columns are ignored; '#' lines are comments.\n"
    "The model is world_q_mocapbody = q_offset * imuworld_q_imubody * q_mount, with\n"
    "q_mount the identity unless --estimate-mount. time_offset_s is added to the IMU\n"
    "timestamps to put them on the motion-capture clock.\n"
    "\n"
    "Output: one JSON object on stdout: q_offset [w,x,y,z], q_mount (with\n"
    "--estimate-mount), time_offset_s (with --estimate-time-offset), rms_deg (all\n"
    "samples), inlier_rms_deg, max_deg, sigma_deg [x,y,z] (1-sigma, about the world\n"
    "axes), sigma_mount_deg [x,y,z] (about the IMU body axes, with --estimate-mount),\n"
    "inliers (fraction with residual under --inlier-deg), samples (paired).\n"
    "Warnings (a poor fit) go to stderr. See docs/calibration.md.\n"
    "\n"
    "Example:\n"
    "  midhmi calibrate --imu imu.csv --mocap mocap.csv --estimate-time-offset\n";

calib::OrientationSeries read_orientations(const std::string& path) {
  const io::CsvTable table = io::CsvTable::read(path);
  const std::size_t t = table.column_index("t"), w = table.column_index("qw"), x = table.column_index("qx"),
                    y = table.column_index("qy"), z = table.column_index("qz");
  table.require_increasing("t");
  calib::OrientationSeries s;
  s.t.reserve(table.rows());
  s.q.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    try {
      s.q.push_back(Quatd::from_wxyz(table.value(r, w), table.value(r, x), table.value(r, y), table.value(r, z)));
    } catch (const InputError& e) {
      // from_wxyz says what is wrong with the values; add where they are.
      throw InputError(table.source() + ":" + std::to_string(table.line_of(r)) +
                       ": columns 'qw, qx, qy, qz': " + e.what());
    }
    s.t.push_back(table.value(r, t));
  }
  return s;
}

nlohmann::ordered_json wxyz(const Quatd& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace

int run_calibrate(int argc, char** argv) {
  Args args("calibrate",
            "Estimate q_offset = world_q_imuworld, the rotation from an IMU's own reference frame to the\n"
            "motion-capture world, by a robust (Huber) least-squares fit on the quaternion manifold.");
  calib::CalibrationOptions options;  // its defaults are the options' defaults
  args.required("imu", "FILE", "IMU orientations: t, qw, qx, qy, qz (imuworld_q_imubody)")
      .required("mocap", "FILE", "motion-capture orientations: t, qw, qx, qy, qz (world_q_mocapbody)")
      .flag("estimate-mount", "also estimate q_mount = imubody_q_mocapbody (needs rotation about two or more axes)",
            &options.estimate_mount)
      .flag("estimate-time-offset", "estimate the clock offset by cross-correlating the angular rates first",
            &options.estimate_time_offset)
      .option("huber-deg", "DEG", "Huber scale: residual angles above it count linearly", &options.huber_deg)
      .option("inlier-deg", "DEG", "residual angle below which a sample counts as an inlier", &options.inlier_deg)
      .option("max-time-offset", "SECONDS", "search range of the clock offset", &options.max_time_offset_s)
      .option("max-gap", "SECONDS", "do not interpolate the motion capture across gaps wider than this",
              &options.max_gap_s)
      .epilog(kEpilog);
  if (!args.parse(argc, argv, std::cout)) return 0;
  for (const char* name : {"huber-deg", "inlier-deg", "max-time-offset", "max-gap"}) {
    if (!(args.get_double(name) > 0)) throw UsageError(std::string("--") + name + " must be positive");
  }

  const calib::OrientationSeries imu = read_orientations(args.get("imu"));
  const calib::OrientationSeries mocap = read_orientations(args.get("mocap"));
  const calib::CalibrationReport r = calib::calibrate(imu, mocap, options);

  nlohmann::ordered_json out;  // keys in the order written
  out["q_offset"] = wxyz(r.q_offset);
  if (r.q_mount) out["q_mount"] = wxyz(*r.q_mount);
  if (r.time_offset_s) out["time_offset_s"] = *r.time_offset_s;
  out["rms_deg"] = r.rms_deg;
  out["inlier_rms_deg"] = r.inlier_rms_deg;
  out["max_deg"] = r.max_deg;
  out["sigma_deg"] = r.sigma_deg;
  if (r.sigma_mount_deg) out["sigma_mount_deg"] = *r.sigma_mount_deg;
  out["inliers"] = r.inlier_fraction;
  out["samples"] = r.samples;
  std::cout << out.dump(2) << "\n";
  for (const auto& w : r.warnings) std::cerr << "midhmi calibrate: warning: " << w << "\n";
  return 0;
}

}  // namespace midhmi::cli
