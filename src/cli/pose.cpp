// midhmi pose: hand pose from an IMU CSV, sample by sample as online.
#include <fstream>
#include <iostream>

#include "args.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "trial_selection.hpp"
#include "midhmi/eval/pose_evaluation.hpp"
#include "midhmi/io/csv.hpp"
#include "midhmi/io/imu_csv.hpp"
#include "midhmi/pose/pose_factory.hpp"

namespace midhmi::cli {

int run_pose(int argc, char** argv) {
  Args args("pose", "Estimates the hand pose (position and orientation) from an IMU CSV, one sample at a time.");
  args.required("input", "IMU.csv", "IMU samples (see the columns below)")
      .required("output", "POSE.csv", "where to write the pose, one row per sample ('-' for stdout)")
      .option("detector", "shoe|ared|mav|column|mlp",
              "stationarity detector; 'column' reads the stationarity column, 'mlp' the model's network", "shoe")
      .option("model", "M.safetensors", "with --detector mlp: a model file with a 'zupt' network (midhmi train)")
      .option("estimator", "soft-zupt|ekf|naive",
              "position estimator: the paper's Soft-ZUPT, the ZUPT-aided Kalman filter, or plain integration",
              "soft-zupt")
      .flag("zero-rate-update", "EKF: also a zero-angular-rate update while stationary")
      .option("gravity", "included|removed", "accelerometer columns hold specific force (included) or linear acceleration (removed)", "included")
      .option("attitude", "quaternion|filter", "orientation from the file's qw..qz, or from the attitude filter (default: quaternion when the file has it)")
      .option("stationary-column", "NAME", "name of the 0/1 stationarity column", "stationary")
      .option("q-offset", "W,X,Y,Z", "world_q_imuworld from `midhmi calibrate`", "1,0,0,0")
      .option("shoe-threshold", "G", "SHOE: threshold on the test statistic", format_number(ShoeDetector::Params{}.threshold))
      .option("window", "SECONDS", "detector window length", format_number(ShoeDetector::Params{}.window_s))
      .option("ared-threshold", "RAD_S", "ARED: RMS angular rate below which the IMU is at rest",
              format_number(AredDetector::Params{}.max_rate_rms))
      .option("mav-threshold", "M_S2", "moving variance: acceleration std below which the IMU is at rest",
              format_number(MavDetector::Params{}.max_acc_std))
      .epilog(
          "Input columns (by header name): t (s), ax, ay, az (m/s^2), gx, gy, gz (rad/s, body frame);\n"
          "optional qw, qx, qy, qz (the IMU's orientation, w first) and the stationarity column (0/1).\n"
          "Output columns: t, px, py, pz (m, world), qw, qx, qy, qz (world_q_hand), alpha (Soft-ZUPT state),\n"
          "s (stationarity decision).\n"
          "Errors in the input (missing columns, time not increasing, NaN, non-numeric fields) name the line\n"
          "and column and exit with code 2.");
  if (!args.parse(argc, argv, std::cout)) return 0;

  PoseConfig config;
  std::string detector = args.get_choice("detector", {"shoe", "ared", "mav", "column", "mlp"});
  config.detector.kind = detector == "column" ? DetectorKind::labels : parse_detector_kind(detector);
  if (detector == "mlp") {
    if (!args.has("model")) throw UsageError("--detector mlp needs --model");
    const std::string model = args.get("model");
    load_mlp_detector(model);  // fails here, before any output, when the file has no MLP
    config.detector.make = [model] { return load_mlp_detector(model); };
  } else if (args.has("model")) {
    throw UsageError("--model goes with --detector mlp");
  }
  config.detector.shoe.window_s = config.detector.ared.window_s = config.detector.mav.window_s = args.get_double("window");
  config.detector.shoe.threshold = args.get_double("shoe-threshold");
  config.detector.ared.max_rate_rms = args.get_double("ared-threshold");
  config.detector.mav.max_acc_std = args.get_double("mav-threshold");
  config.estimator.kind = parse_estimator_kind(args.get_choice("estimator", {"soft-zupt", "ekf", "naive"}));
  config.estimator.ekf.zero_rate_update = args.has("zero-rate-update");
  config.options.gravity_mode = parse_gravity_mode(args.get_choice("gravity", {"included", "removed"}));
  config.options.q_offset = parse_quaternion(args.get("q-offset"), "--q-offset");

  io::ImuCsvOptions read;
  read.stationary_column = args.get("stationary-column");
  read.require_stationary = detector == "column";
  const auto attitude = args.get_optional("attitude");
  read.require_quaternion = attitude && *attitude == "quaternion";
  const io::ImuCsv imu = io::read_imu_csv(args.get("input"), read);
  if (attitude) {
    config.options.attitude = parse_attitude_source(args.get_choice("attitude", {"quaternion", "filter"}));
  } else {
    config.options.attitude = imu.imuworld_q_body.empty() ? AttitudeSource::filter : AttitudeSource::imu_quaternion;
  }

  HandPoseEstimator estimator = make_hand_pose_estimator(config, imu.rate_hz);
  OutputFile out(args.get("output"));
  io::CsvWriter writer(out.stream(), {"t", "px", "py", "pz", "qw", "qx", "qy", "qz", "alpha", "s"});
  const bool with_quat = config.options.attitude == AttitudeSource::imu_quaternion;
  for (std::size_t k = 0; k < imu.samples.size(); ++k) {
    const HandPose& p = estimator.update(imu.samples[k], with_quat ? &imu.imuworld_q_body[k] : nullptr);
    const double row[] = {p.t, p.world_p_hand.x(), p.world_p_hand.y(), p.world_p_hand.z(), p.world_q_hand.w(),
                          p.world_q_hand.x(), p.world_q_hand.y(), p.world_q_hand.z(), p.alpha, p.stationary ? 1.0 : 0.0};
    writer.row(row);
  }
  out.commit();
  if (estimator.estimator().gaps() > 0) {
    std::cerr << "midhmi pose: " << estimator.estimator().gaps() << " gap(s) longer than the integrator's limit: "
              << "velocity reset, position held there\n";
  }
  return 0;
}

}  // namespace midhmi::cli
