// Hand pose over arrays (pose/hand_pose_estimator.hpp, pose_factory.hpp):
// every detector and estimator of `midhmi pose`, one sample at a time in
// C++, as a live source would deliver them.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <mutex>

#include "arrays.hpp"
#include "bindings.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/pose/pose_factory.hpp"
#include "options.hpp"
#include "quaternions.hpp"

namespace midhmi::python {
namespace {

template <class P>
using Table = OptionTable<P>;

const Table<ShoeDetector::Params>& shoe_params() {
  using P = ShoeDetector::Params;
  static const Table<P> t = {field("window_s", &P::window_s, "window length, s"),
                             field("sigma_acc", &P::sigma_acc, "accelerometer noise std, m/s^2"),
                             field("sigma_gyro", &P::sigma_gyro, "gyroscope noise std, rad/s"),
                             field("threshold", &P::threshold, "on the test statistic"),
                             field("gravity", &P::gravity, "m/s^2")};
  return t;
}
const Table<AredDetector::Params>& ared_params() {
  using P = AredDetector::Params;
  static const Table<P> t = {field("window_s", &P::window_s, "s"),
                             field("max_rate_rms", &P::max_rate_rms, "RMS angular rate below which the IMU is at rest, rad/s")};
  return t;
}
const Table<MavDetector::Params>& mav_params() {
  using P = MavDetector::Params;
  static const Table<P> t = {field("window_s", &P::window_s, "s"),
                             field("max_acc_std", &P::max_acc_std, "acceleration std below which the IMU is at rest, m/s^2")};
  return t;
}
const Table<SoftZupt::Params>& soft_zupt_params() {
  using P = SoftZupt::Params;
  static const Table<P> t = {field("delta", &P::delta, "Algorithm 1's delta"), field("gamma", &P::gamma, "gamma"),
                             field("beta", &P::beta, "beta"), field("alpha0", &P::alpha0, "alpha0"),
                             field("max_gap_s", &P::max_gap_s, "longer steps are not integrated")};
  return t;
}
const Table<ZuptEkf::Params>& ekf_params() {
  using P = ZuptEkf::Params;
  static const Table<P> t = {
      field("acc_noise_density", &P::acc_noise_density, "m/s^2/sqrt(Hz)"),
      field("gyro_noise_density", &P::gyro_noise_density, "rad/s/sqrt(Hz)"),
      field("acc_bias_random_walk", &P::acc_bias_random_walk, "m/s^3/sqrt(Hz)"),
      field("gyro_bias_random_walk", &P::gyro_bias_random_walk, "rad/s^2/sqrt(Hz)"),
      field("estimate_biases", &P::estimate_biases, "false: a 9-state filter"),
      field("zupt_velocity_std", &P::zupt_velocity_std, "m/s"),
      field("zupt_lever_arm", &P::zupt_lever_arm, "m (0: off)"),
      field("zupt_max_rate", &P::zupt_max_rate, "rad/s (infinity: off)"),
      field("zero_rate_update", &P::zero_rate_update, "also a zero-angular-rate update while stationary"),
      field("zaru_rate_std", &P::zaru_rate_std, "rad/s"),
      field("zaru_max_rate", &P::zaru_max_rate, "rad/s"),
      field("init_velocity_std", &P::init_velocity_std, "m/s"),
      field("init_tilt_std", &P::init_tilt_std, "rad"),
      field("init_yaw_std", &P::init_yaw_std, "rad"),
      field("init_acc_bias_std", &P::init_acc_bias_std, "m/s^2"),
      field("init_gyro_bias_std", &P::init_gyro_bias_std, "rad/s"),
      field("seed_gyro_bias_at_rest", &P::seed_gyro_bias_at_rest, "initial gyro bias from the levelling interval"),
      field("init_time_s", &P::init_time_s, "longest levelling interval, s"),
      field("max_gap_s", &P::max_gap_s, "longer steps are not integrated"),
      field("gravity", &P::gravity, "m/s^2")};
  return t;
}
const Table<AttitudeFilter::Params>& filter_params() {
  using P = AttitudeFilter::Params;
  static const Table<P> t = {field("kp", &P::kp, "rad/s"), field("ki", &P::ki, "rad/s^2"),
                             field("accel_gate", &P::accel_gate, "m/s^2"), field("level_time_s", &P::level_time_s, "s"),
                             field("seed_bias_at_rest", &P::seed_bias_at_rest, ""), field("max_bias", &P::max_bias, "rad/s"),
                             field("max_dt", &P::max_dt, "s"), field("gravity", &P::gravity, "m/s^2")};
  return t;
}

template <class P>
void apply_dict(P& p, const Table<P>& table, py::handle params, const std::string& who) {
  if (params.is_none()) return;
  py::kwargs kw;
  for (auto [k, v] : params.cast<py::dict>()) kw[k] = v;
  apply_options(p, table, kw, who);
}

// The estimator with the configuration it was made from. One call at a time.
struct PyPose {
  PoseConfig config;
  double rate_hz;
  HandPoseEstimator estimator;
  std::mutex mutex;
  PyPose(const PoseConfig& c, double rate) : config(c), rate_hz(rate), estimator(make_hand_pose_estimator(c, rate)) {}
};

PyPose* make_pose(double rate_hz, const std::string& detector, const std::string& estimator, const std::string& gravity,
                  const std::string& attitude, py::handle q_offset, std::optional<std::filesystem::path> model, py::handle detector_params,
                  py::handle estimator_params, py::handle filter_params_obj) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw ConfigError("HandPoseEstimator: rate_hz must be positive");
  PoseConfig c;
  c.detector.kind = parse_detector_kind(detector);
  switch (c.detector.kind) {
    case DetectorKind::shoe: apply_dict(c.detector.shoe, shoe_params(), detector_params, "HandPoseEstimator detector_params (shoe)"); break;
    case DetectorKind::ared: apply_dict(c.detector.ared, ared_params(), detector_params, "HandPoseEstimator detector_params (ared)"); break;
    case DetectorKind::mav: apply_dict(c.detector.mav, mav_params(), detector_params, "HandPoseEstimator detector_params (mav)"); break;
    case DetectorKind::labels:
    case DetectorKind::mlp:
      if (!detector_params.is_none() && py::len(detector_params) > 0)
        throw ConfigError("HandPoseEstimator: the detector '" + detector + "' has no parameters");
      break;
  }
  if (c.detector.kind == DetectorKind::mlp) {
    if (!model) throw ConfigError("HandPoseEstimator: the detector 'mlp' needs model= (a model file with a 'zupt' network)");
    const std::filesystem::path path = *model;
    auto load = [path]() -> std::unique_ptr<StationarityDetector> {
      auto mlp = models::Model<float>::load(path).take_zupt();
      if (!mlp) throw InputError(path.string() + ": no stationarity MLP (network 'zupt') in the model file");
      return mlp;
    };
    c.detector.make = load;
  } else if (model) {
    throw ConfigError("HandPoseEstimator: model= goes with detector='mlp'");
  }
  c.estimator.kind = parse_estimator_kind(estimator);
  if (c.estimator.kind == EstimatorKind::soft_zupt)
    apply_dict(c.estimator.soft_zupt, soft_zupt_params(), estimator_params, "HandPoseEstimator estimator_params (soft-zupt)");
  else if (c.estimator.kind == EstimatorKind::ekf)
    apply_dict(c.estimator.ekf, ekf_params(), estimator_params, "HandPoseEstimator estimator_params (ekf)");
  else if (!estimator_params.is_none() && py::len(estimator_params) > 0)
    throw ConfigError("HandPoseEstimator: the estimator 'naive' has no parameters");
  apply_dict(c.options.filter, filter_params(), filter_params_obj, "HandPoseEstimator filter_params");
  c.options.gravity_mode = parse_gravity_mode(gravity);
  c.options.attitude = parse_attitude_source(attitude);
  c.options.q_offset = quaternion_arg(q_offset, "HandPoseEstimator: q_offset");
  py::gil_scoped_release unlocked;
  return new PyPose(c, rate_hz);
}

py::dict update(PyPose& self, py::handle t_obj, py::handle acc_obj, py::handle gyro_obj, py::handle quat_obj, py::handle stationary_obj) {
  const std::string who = "HandPoseEstimator.update: ";
  const Array<double> t = time_array(t_obj, who + "t");
  const py::ssize_t n = t.size();
  auto block = [&](py::handle obj, const char* name, long cols) {
    Array<double> a = as_array<double>(obj, who + name);
    check_shape(a, who + name, {{-1, "N"}, {cols, cols == 3 ? "3" : "4"}});
    check_rows(a, who + name, n, "t");
    require_finite(a, who + name);
    return a;
  };
  const Array<double> acc = block(acc_obj, "acc", 3), gyro = block(gyro_obj, "gyro", 3);
  std::vector<Quatd> quat;
  if (!quat_obj.is_none()) quat = quaternion_rows(block(quat_obj, "quat", 4), who + "quat");
  const bool with_quat = self.config.options.attitude == AttitudeSource::imu_quaternion;
  if (with_quat && quat.empty() && n > 0)
    throw ConfigError(who + "the attitude source 'quaternion' needs quat (or make the estimator with attitude='filter')");
  std::vector<std::int8_t> labels;
  if (!stationary_obj.is_none()) {
    py::array s = py::array::ensure(stationary_obj);
    if (!s || (s.dtype().kind() != 'b' && s.dtype().kind() != 'i' && s.dtype().kind() != 'u'))
      throw InputError(who + "stationary has dtype " + (s ? dtype_name(s) : std::string("?")) + ", expected bool or integer (1, 0, -1: none)");
    const Array<std::int8_t> v = Array<std::int8_t>::ensure(s.attr("astype")("int8"));
    check_shape(v, who + "stationary", {{-1, "N"}});
    check_rows(v, who + "stationary", n, "t");
    labels.assign(v.data(), v.data() + n);
  } else if (self.config.detector.kind == DetectorKind::labels) {
    throw ConfigError(who + "the detector 'labels' needs stationary (1 stationary, 0 moving per sample)");
  }
  py::array_t<double> pos({n, py::ssize_t(3)}), vel({n, py::ssize_t(3)}), dp({n, py::ssize_t(3)}), q({n, py::ssize_t(4)});
  py::array_t<double> alpha(n), t_out(n);
  py::array_t<bool> still(n), valid(n);
  double *P = pos.mutable_data(), *V = vel.mutable_data(), *D = dp.mutable_data(), *Q = q.mutable_data(), *A = alpha.mutable_data(),
         *T = t_out.mutable_data();
  bool *S = still.mutable_data(), *OK = valid.mutable_data();
  {
    py::gil_scoped_release unlocked;
    std::lock_guard lock(self.mutex);
    for (py::ssize_t k = 0; k < n; ++k) {
      ImuSample s;
      s.t = t.data()[k];
      s.acc = Eigen::Map<const Eigen::Vector3d>(acc.data() + 3 * k);
      s.gyro = Eigen::Map<const Eigen::Vector3d>(gyro.data() + 3 * k);
      if (!labels.empty()) s.stationary_label = labels[std::size_t(k)];
      const HandPose& p = self.estimator.update(s, with_quat ? &quat[std::size_t(k)] : nullptr);
      T[k] = p.t;
      for (int i = 0; i < 3; ++i) {
        P[3 * k + i] = p.world_p_hand[i];
        V[3 * k + i] = p.world_v_hand[i];
        D[3 * k + i] = p.delta_p[i];
      }
      Q[4 * k] = p.world_q_hand.w(), Q[4 * k + 1] = p.world_q_hand.x(), Q[4 * k + 2] = p.world_q_hand.y(), Q[4 * k + 3] = p.world_q_hand.z();
      A[k] = p.alpha;
      S[k] = p.stationary;
      OK[k] = p.valid;
    }
  }
  py::dict out;
  out["t"] = t_out, out["position"] = pos, out["velocity"] = vel, out["delta_p"] = dp, out["orientation"] = q;
  out["alpha"] = alpha, out["stationary"] = still, out["valid"] = valid;
  return out;
}

}  // namespace

void bind_pose(py::module_& m) {
  py::dict defaults;
  defaults["shoe"] = option_values(ShoeDetector::Params{}, shoe_params());
  defaults["ared"] = option_values(AredDetector::Params{}, ared_params());
  defaults["mav"] = option_values(MavDetector::Params{}, mav_params());
  defaults["soft-zupt"] = option_values(SoftZupt::Params{}, soft_zupt_params());
  defaults["ekf"] = option_values(ZuptEkf::Params{}, ekf_params());
  defaults["filter"] = option_values(AttitudeFilter::Params{}, filter_params());
  m.attr("POSE_PARAMETERS") = defaults;

  py::class_<PyPose>(m, "HandPoseEstimator",
                     "The hand pose from the hand IMU (docs/pose.md), sample by sample as online: attitude (the IMU's quaternion or\n"
                     "the attitude filter) -> q_offset -> stationarity detector -> position estimator.\n\n"
                     "  detector: 'shoe', 'ared', 'mav', 'labels' (update's `stationary`), 'mlp' (model=, a file with a 'zupt' network)\n"
                     "  estimator: 'soft-zupt' (the paper's), 'ekf' (the ZUPT-EKF), 'naive' (plain integration)\n"
                     "  gravity: what acc holds, 'included' (specific force) or 'removed'\n"
                     "  attitude: 'filter' or 'quaternion' (update's `quat`, imuworld_q_hand)\n"
                     "  q_offset: world_q_imuworld (w, x, y, z), from calibrate()\n"
                     "  detector_params, estimator_params, filter_params: dicts of the C++ Params fields (POSE_PARAMETERS has\n"
                     "  them all, with their defaults)")
      .def(py::init(&make_pose), py::kw_only(), py::arg("rate_hz") = 400.0, py::arg("detector") = "shoe", py::arg("estimator") = "soft-zupt",
           py::arg("gravity") = "included", py::arg("attitude") = "filter", py::arg("q_offset") = std::vector<double>{1, 0, 0, 0},
           py::arg("model") = py::none(), py::arg("detector_params") = py::none(), py::arg("estimator_params") = py::none(),
           py::arg("filter_params") = py::none())
      .def("update", &update, py::arg("t"), py::arg("acc"), py::arg("gyro"), py::arg("quat") = py::none(),
           py::arg("stationary") = py::none(),
           "Samples in time order: t [N] (s, increasing), acc [N, 3] (m/s^2), gyro [N, 3] (rad/s), quat [N, 4] (w x y z) or\n"
           "None, all float64; stationary [N] (bool or 1/0/-1) for the 'labels' detector. Returns a dict of arrays, one row\n"
           "per sample: t, position [N, 3] (world_p_hand, m), velocity [N, 3], delta_p [N, 3], orientation [N, 4]\n"
           "(world_q_hand), alpha (Soft-ZUPT's state), stationary (the detector's decision), valid.")
      .def(
          "reset",
          [](PyPose& self) {
            std::lock_guard lock(self.mutex);
            self.estimator.reset();
          },
          "Starts again: filter, detector, estimator.")
      .def_property_readonly("gaps", [](PyPose& self) { return self.estimator.estimator().gaps(); },
                             "steps longer than the integrator's limit so far (velocity reset, position held there)")
      .def_property_readonly("rate_hz", [](PyPose& self) { return self.rate_hz; })
      .def_property_readonly("detector", [](PyPose& self) { return std::string(to_string(self.config.detector.kind)); })
      .def_property_readonly("estimator_kind", [](PyPose& self) { return std::string(to_string(self.config.estimator.kind)); });
}

}  // namespace midhmi::python
