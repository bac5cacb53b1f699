#include "midhmi/eval/pose_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "midhmi/core/error.hpp"
#include "midhmi/core/statistics.hpp"

namespace midhmi::eval {
namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::vector<double> PoseEvaluation::median_armse_2d() const {
  std::vector<double> out;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<double> v;
    for (const auto& t : trials) v.push_back(t.errors[m].armse_2d);
    out.push_back(median(v));
  }
  return out;
}

std::vector<double> PoseEvaluation::median_fraction() const {
  std::vector<double> out;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<double> v;
    for (const auto& t : trials) v.push_back(t.errors[m].fraction_of_distance());
    out.push_back(median(v));
  }
  return out;
}

double PoseEvaluation::median_stay_at_start() const {
  std::vector<double> v;
  for (const auto& t : trials) v.push_back(t.stay_at_start.armse_2d);
  return median(v);
}

std::vector<Eigen::Vector3d> run_pose(const io::ImuCsv& trial, const PoseConfig& config) {
  HandPoseEstimator estimator = make_hand_pose_estimator(config, trial.rate_hz);
  const bool with_quat = config.options.attitude == AttitudeSource::imu_quaternion;
  if (with_quat && trial.imuworld_q_body.empty())
    throw InputError(trial.source + ": the attitude source is the IMU quaternion, but the file has no qw, qx, qy, qz");
  std::vector<Eigen::Vector3d> p;
  p.reserve(trial.samples.size());
  for (std::size_t k = 0; k < trial.samples.size(); ++k) {
    const auto& pose = estimator.update(trial.samples[k], with_quat ? &trial.imuworld_q_body[k] : nullptr);
    p.push_back(pose.world_p_hand);
  }
  return p;
}

std::vector<std::filesystem::path> find_trials(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir.string() + ": not a directory");
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".csv") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir.string() + ": no .csv trials found");
  return out;
}

PoseEvaluation evaluate_pose(const std::vector<std::filesystem::path>& trials, const std::vector<PoseMethod>& methods,
                             const PoseEvaluationOptions& options) {
  PoseEvaluation e;
  for (const auto& m : methods) e.methods.push_back(m.label);
  for (const auto& path : trials) {
    // One read per label column that the methods use.
    std::map<std::string, io::ImuCsv> by_column;
    auto trial_with = [&](const std::string& column) -> const io::ImuCsv& {
      auto it = by_column.find(column);
      if (it != by_column.end()) return it->second;
      io::ImuCsvOptions read_options;
      read_options.stationary_column = column;
      read_options.require_positions = true;
      io::ImuCsv trial = io::read_imu_csv(path, read_options);
      if (options.reference_left_handed) {
        for (auto& p : trial.positions) p.y() = -p.y();
      }
      return by_column.emplace(column, std::move(trial)).first->second;
    };
    const io::ImuCsv& first = trial_with(options.label_column);
    PoseTrialResult r;
    r.trial = path.stem().string();
    r.duration_s = first.samples.back().t - first.samples.front().t;
    for (const auto& m : methods) {
      const std::string& column = m.label_column.empty() ? options.label_column : m.label_column;
      const io::ImuCsv& trial = trial_with(column);
      if (m.config.detector.kind == DetectorKind::labels && !trial.has_stationary)
        throw InputError(trial.source + ": method '" + m.label + "' needs the label column '" + column + "'");
      r.errors.push_back(pyshoe_trajectory_error(run_pose(trial, m.config), trial.positions));
    }
    const io::ImuCsv& trial = first;
    r.stay_at_start = pyshoe_trajectory_error(std::vector<Eigen::Vector3d>(trial.positions.size(), Eigen::Vector3d::Zero()),
                                              trial.positions);
    r.path_length_m = r.stay_at_start.path_length_2d;
    e.trials.push_back(std::move(r));
  }
  return e;
}

std::string to_markdown(const PoseEvaluation& e) {
  std::ostringstream os;
  os << "| trial | duration (s) | distance (m) |";
  for (const auto& m : e.methods) os << " " << m << " |";
  os << " reference: stays at the start |";
  os << "\n|---|---:|---:|";
  for (std::size_t m = 0; m <= e.methods.size(); ++m) os << "---:|";
  os << "\n";
  for (const auto& t : e.trials) {
    os << "| " << t.trial << " | " << fixed(t.duration_s, 1) << " | " << fixed(t.path_length_m, 1) << " |";
    for (const auto& err : t.errors) {
      os << " " << fixed(100 * err.armse_2d, 1) << " cm (" << fixed(100 * err.fraction_of_distance(), 1) << " %) |";
    }
    os << " " << fixed(100 * t.stay_at_start.armse_2d, 1) << " cm |\n";
  }
  const auto med = e.median_armse_2d();
  const auto frac = e.median_fraction();
  os << "| **median** | | |";
  for (std::size_t m = 0; m < e.methods.size(); ++m)
    os << " **" << fixed(100 * med[m], 1) << " cm (" << fixed(100 * frac[m], 1) << " %)** |";
  os << " **" << fixed(100 * e.median_stay_at_start(), 1) << " cm** |\n";
  return os.str();
}

ShoeDetector::Params pyshoe_shoe_params(double threshold) {
  ShoeDetector::Params p;
  p.window_s = 0.025;  // 5 samples at 200 Hz, as OpenShoe and PyShoe
  p.sigma_acc = 0.01;
  p.sigma_gyro = 0.1 * 3.14159265358979323846 / 180.0;
  p.threshold = threshold;
  return p;
}

std::vector<std::filesystem::path> pyshoe_tuning_trials(const std::vector<std::filesystem::path>& trials) {
  std::vector<std::filesystem::path> out;
  std::string day;
  for (const auto& t : trials) {  // names are YYYY-MM-DD-hh-mm-ss, sorted
    const std::string d = t.stem().string().substr(0, 10);
    if (d != day) out.push_back(t);
    day = d;
  }
  return out;
}

ZuptEkf::Params pyshoe_ekf_params() {
  // Chosen on the first trial of each recording day (docs/evaluation.md).
  ZuptEkf::Params p;
  p.estimate_biases = false;    // bias states did not pay on these trials (measured)
  p.init_acc_bias_std = 0.05;
  p.zupt_velocity_std = 0.005;
  p.zupt_lever_arm = 0.05;      // a stance foot rolls: trust v = 0 less while it turns
  p.zupt_max_rate = 1.0;        // and not at all past 1 rad/s
  return p;
}

ZuptEkf::Params pyshoe_authors_ekf_params() {
  // PyShoe's INS (ins_tools/INS.py): per-sample noise 0.5 m/s^2 and 0.5 deg/s
  // at 200 Hz, ZUPT std 0.01 m/s, no bias states, their local gravity.
  ZuptEkf::Params p;
  p.estimate_biases = false;
  p.acc_noise_density = 0.5 * std::sqrt(1.0 / 200.0);
  p.gyro_noise_density = 0.5 * 3.14159265358979323846 / 180.0 * std::sqrt(1.0 / 200.0);
  p.zupt_velocity_std = 0.01;
  p.init_velocity_std = 1e-5;
  p.init_yaw_std = 0.1 * 3.14159265358979323846 / 180.0;
  p.gravity = 9.8029;
  return p;
}

std::vector<PoseMethod> pyshoe_methods(double shoe_threshold) {
  PoseConfig base;
  base.options.attitude = AttitudeSource::filter;
  base.options.gravity_mode = GravityMode::included;
  auto method = [&](std::string label, EstimatorKind estimator, DetectorKind detector) {
    PoseMethod m{std::move(label), base, ""};
    m.config.estimator.kind = estimator;
    m.config.estimator.ekf = pyshoe_ekf_params();
    m.config.detector.kind = detector;
    m.config.detector.shoe = pyshoe_shoe_params(shoe_threshold);
    return m;
  };
  std::vector<PoseMethod> methods;
  methods.push_back(method("naive integration", EstimatorKind::naive, DetectorKind::labels));  // naive integration ignores s(t)
  methods.push_back(method("Soft-ZUPT, zv_vicon labels", EstimatorKind::soft_zupt, DetectorKind::labels));
  methods.push_back(method("Soft-ZUPT, SHOE", EstimatorKind::soft_zupt, DetectorKind::shoe));
  methods.push_back(method("ZUPT-EKF, zv_vicon labels", EstimatorKind::ekf, DetectorKind::labels));
  methods.push_back(method("ZUPT-EKF, SHOE", EstimatorKind::ekf, DetectorKind::shoe));
  PoseMethod authors = method("ZUPT-EKF as PyShoe, zv_shoe labels", EstimatorKind::ekf, DetectorKind::labels);
  authors.config.estimator.ekf = pyshoe_authors_ekf_params();
  authors.label_column = "zv_shoe";
  methods.push_back(authors);
  return methods;
}

}  // namespace midhmi::eval
