#include "midhmi/sim/session_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "midhmi/geometry/so3.hpp"
#include "midhmi/signal/filter_design.hpp"
#include "midhmi/sim/gestures.hpp"
#include "midhmi/sim/imu_model.hpp"

namespace midhmi::sim {
namespace {

using V3 = Eigen::Vector3d;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Where the IMUs sit: the hand IMU on the back of the hand, the forearm IMU
// on the armband near the elbow (forearm frame: x towards the hand, z dorsal).
const V3 kHandImu(0.06, 0.0, 0.025);
const V3 kForearmImu(-0.15, 0.0, 0.04);

struct Pose {
  V3 p;
  Quatd q;
};

// Kinematic state of a pose function at t by central differences (the plan
// is smooth: minimum-jerk moves).
template <class PoseAt>
KinematicState differentiate(PoseAt pose_at, double t) {
  const double h = 1e-4;
  const Pose a = pose_at(t - h), b = pose_at(t), c = pose_at(t + h);
  KinematicState k;
  k.t = t;
  k.world_p_body = b.p;
  k.world_v_body = (c.p - a.p) / (2 * h);
  k.world_a_body = (c.p - 2 * b.p + a.p) / (h * h);
  k.world_q_body = b.q;
  k.body_w = so3::log(a.q.inverse() * c.q) / (2 * h);
  return k;
}

// Unit-variance band-limited noise for one muscle.
class MuscleSource {
 public:
  MuscleSource(const signal::Sos& sos, double scale) : filter_(sos, 1), scale_(scale) {}
  double next(double white) {
    Eigen::Matrix<double, 1, 1> x(white);
    filter_.process(x);
    return x[0] * scale_;
  }

 private:
  signal::SosFilter<double> filter_;
  double scale_;
};

// 1 / sqrt(power gain) of a filter, from its impulse response.
double unit_variance_scale(const signal::Sos& sos) {
  signal::SosFilter<double> f(sos, 1);
  double energy = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix<double, 1, 1> x(k == 0 ? 1.0 : 0.0);
    f.process(x);
    energy += x[0] * x[0];
  }
  return 1.0 / std::sqrt(energy);
}

double noise(Rng& rng, double std) { return rng.normal(0.0, std); }

// Three draws in a fixed order (argument evaluation order is unspecified).
V3 noise3(Rng& rng, double std) {
  V3 v;
  for (int i = 0; i < 3; ++i) v[i] = noise(rng, std);
  return v;
}

}  // namespace

std::string subject_name(int id) {
  char b[16];
  std::snprintf(b, sizeof b, "S%02d", id);
  return b;
}
std::string session_name(int session) { return "session" + std::to_string(session); }

Subject study_subject(std::uint64_t seed, int id) {
  Rng rng(mix_seed(seed, 1000 + std::uint64_t(id)));
  return draw_subject(id, rng);
}

io::Recording simulate_session(const SimulationOptions& o, const Subject& subject, int session) {
  const DeviceProfile& dev = o.device;
  const std::uint64_t session_seed = mix_seed(mix_seed(o.seed, std::uint64_t(subject.id)), std::uint64_t(session));
  Rng rng(session_seed);
  const Donning donning = draw_donning(dev, rng);
  const auto& gs = gestures();
  const SessionPlan plan(o.plan, int(gs.size()) - 1, rng);
  const auto& muscles = subject.muscles;
  const int n_muscles = int(muscles.size());

  // The IMUs' shared world frame: turned about the vertical and slightly
  // tilted from the motion-capture world (q_offset = world_q_imuworld).
  const double yaw = rng.uniform(-3.0, 3.0);
  const Quatd world_q_imuworld =
      Quatd::from_axis_angle(V3::UnitZ(), yaw) * so3::exp(V3(noise3(rng, 0.5 * kDeg).cwiseProduct(V3(1, 1, 0))));
  auto imu_model = [&](unsigned stream) {
    ImuModelParams p;
    p.acc_noise_std = o.acc_noise_std;
    p.gyro_noise_std = o.gyro_noise_std;
    p.acc_bias = noise3(rng, o.acc_bias_std);
    p.gyro_bias = noise3(rng, o.gyro_bias_std);
    p.quat_noise_std = o.quat_noise_deg * kDeg;
    p.imuworld_q_world = world_q_imuworld.inverse();
    return ImuModel(p, mix_seed(rng.next(), stream));
  };
  ImuModel hand_imu = imu_model(1), forearm_imu = imu_model(2);

  auto hand_pose = [&](double t) {
    const Quatd q = plan.world_q_forearm(t) * forearm_q_hand(plan.wrist(t));
    return Pose{plan.wrist_position(t) + q * kHandImu, q};
  };
  auto forearm_pose = [&](double t) {
    const Quatd q = plan.world_q_forearm(t);
    return Pose{plan.wrist_position(t) + q * kForearmImu, q};
  };

  io::Recording rec;
  rec.subject = subject_name(subject.id);
  rec.session = session_name(session);
  rec.device = "simulated " + dev.name;
  rec.notes = "synthetic session from midhmi's simulator (docs/simulator.md), seed " + std::to_string(o.seed);

  // Labels: rest between the grasps, the grasp from onset to release.
  io::LabelStream labels;
  labels.names = gesture_names();
  double t_prev = 0;
  for (const auto& tr : plan.trials()) {
    labels.t_start.push_back(t_prev);
    labels.t_end.push_back(tr.onset);
    labels.gesture.push_back(0);
    labels.t_start.push_back(tr.onset);
    labels.t_end.push_back(tr.release);
    labels.gesture.push_back(tr.gesture);
    t_prev = tr.release;
  }
  labels.t_start.push_back(t_prev);
  labels.t_end.push_back(plan.duration());
  labels.gesture.push_back(0);
  rec.labels = labels;

  // IMUs, truth and the muscles' slow fluctuation, at the IMU rate.
  const std::size_t n_imu = std::size_t(std::floor(plan.duration() * dev.imu_rate_hz));
  io::ImuStream hand, forearm;
  for (io::ImuStream* s : {&hand, &forearm}) {
    s->rate_hz = dev.imu_rate_hz;
    s->gravity = GravityMode::included;
    s->t.resize(n_imu);
    s->acc.resize(Eigen::Index(n_imu), 3);
    s->gyro.resize(Eigen::Index(n_imu), 3);
    s->quat.resize(Eigen::Index(n_imu), 4);
  }
  io::TruthStream truth;
  truth.t.resize(n_imu);
  io::Rows<double> stationary(Eigen::Index(n_imu), 1), wrist_q(Eigen::Index(n_imu), 4), wrist_a(Eigen::Index(n_imu), 3),
      force_t(Eigen::Index(n_imu), 1), gesture_t(Eigen::Index(n_imu), 1), hand_p(Eigen::Index(n_imu), 3);
  for (std::size_t k = 0; k < n_imu; ++k) {
    const double t = double(k) / dev.imu_rate_hz;
    const KinematicState hk = differentiate(hand_pose, t), fk = differentiate(forearm_pose, t);
    const ImuReading hr = hand_imu.read(hk), fr = forearm_imu.read(fk);
    const Eigen::Index r = Eigen::Index(k);
    for (auto [s, rd] : {std::pair{&hand, &hr}, std::pair{&forearm, &fr}}) {
      s->t[k] = t;
      s->acc.row(r) << rd->specific_force.x(), rd->specific_force.y(), rd->specific_force.z();
      s->gyro.row(r) << rd->gyro.x(), rd->gyro.y(), rd->gyro.z();
      s->quat.row(r) << rd->imuworld_q_body.w(), rd->imuworld_q_body.x(), rd->imuworld_q_body.y(), rd->imuworld_q_body.z();
    }
    truth.t[k] = t;
    stationary(r, 0) = hk.world_v_body.norm() < 0.005 && hk.body_w.norm() < 0.05 ? 1.0 : 0.0;
    const WristAngles w = plan.wrist(t);
    const Quatd fq = forearm_q_hand(w).canonical();
    wrist_q.row(r) << fq.w(), fq.x(), fq.y(), fq.z();
    wrist_a.row(r) << w.pronation, w.flexion, w.deviation;
    const int g = plan.gesture_at(t);
    force_t(r, 0) = plan.force_fraction(t) * gs[std::size_t(plan.gesture_at(t) ? g : 0)].nominal_force_n;
    gesture_t(r, 0) = g;
    hand_p.row(r) << hk.world_p_body.x(), hk.world_p_body.y(), hk.world_p_body.z();
  }
  truth.series = {{"hand_stationary", stationary}, {"wrist_quat", wrist_q}, {"wrist_angles", wrist_a},
                  {"force_n", force_t}, {"gesture", gesture_t}, {"world_p_hand_imu", hand_p}};
  truth.constants = {{"q_offset", {world_q_imuworld.w(), world_q_imuworld.x(), world_q_imuworld.y(), world_q_imuworld.z()}},
                     {"armband_rotation_deg", {donning.rotation_deg}},
                     {"subject", {double(subject.id)}},
                     {"session", {double(session)}}};
  rec.hand_imu = std::move(hand);
  rec.forearm_imu = std::move(forearm);
  rec.truth = std::move(truth);

  // Force sensor: the grasp force with noise, only during grasps (and 0 N at rest).
  io::ForceStream force;
  force.rate_hz = dev.force_rate_hz;
  for (std::size_t k = 0; double(k) / dev.force_rate_hz < plan.duration(); ++k) {
    const double t = double(k) / dev.force_rate_hz;
    const int g = plan.gesture_at(t);
    const double f = g ? plan.force_fraction(t) * gs[std::size_t(g)].nominal_force_n : 0.0;
    force.t.push_back(t);
    force.value.push_back(std::max(0.0, f + noise(rng, o.force_noise_n)));
  }
  rec.force = std::move(force);

  // Motion capture of the hand (the hand IMU's pose).
  io::MocapStream mocap;
  mocap.rate_hz = dev.mocap_rate_hz;
  const std::size_t n_mocap = std::size_t(std::floor(plan.duration() * dev.mocap_rate_hz));
  mocap.position.resize(Eigen::Index(n_mocap), 3);
  mocap.quat.resize(Eigen::Index(n_mocap), 4);
  for (std::size_t k = 0; k < n_mocap; ++k) {
    const double t = double(k) / dev.mocap_rate_hz;
    const Pose p = hand_pose(t);
    const Quatd q = (p.q * so3::exp(noise3(rng, o.mocap_angle_noise_deg * kDeg))).canonical();
    mocap.t.push_back(t);
    const V3 measured = p.p + noise3(rng, o.mocap_position_noise_m);
    mocap.position.row(Eigen::Index(k)) << measured.x(), measured.y(), measured.z();
    mocap.quat.row(Eigen::Index(k)) << q.w(), q.x(), q.y(), q.z();
  }
  rec.mocap = std::move(mocap);

  // sEMG: each muscle a band-limited source whose amplitude follows its
  // activation, seen by each electrode through the gains of this wrist angle.
  const double fs = dev.emg_rate_hz;
  const signal::Sos band = signal::butterworth_bandpass(2, dev.band_low_hz, dev.band_high_hz, fs);
  const double scale = unit_variance_scale(band);
  std::vector<MuscleSource> sources(std::size_t(n_muscles), MuscleSource(band, scale));
  const std::size_t n_emg = std::size_t(std::floor(plan.duration() * fs));
  io::EmgStream emg;
  emg.rate_hz = fs;
  emg.layout = std::to_string(dev.rings) + "x" + std::to_string(dev.per_ring);
  emg.pitch_mm = dev.ring_pitch_mm;
  emg.t.resize(n_emg);
  emg.data.resize(Eigen::Index(n_emg), dev.channels());
  Eigen::VectorXd dc_offset = Eigen::VectorXd::Zero(dev.channels());
  if (o.emg_dc_offset_min_uv != 0.0 || o.emg_dc_offset_max_uv != 0.0) {
    Rng dc(mix_seed(session_seed, 0xDC));
    for (int c = 0; c < dev.channels(); ++c) dc_offset[c] = dc.uniform(o.emg_dc_offset_min_uv, o.emg_dc_offset_max_uv);
  }
  Eigen::MatrixXd gains;
  Eigen::VectorXd activation(n_muscles), drift = Eigen::VectorXd::Zero(n_muscles), s(n_muscles), x(dev.channels());
  const double drift_step = 1.0 / (fs * 2.0);  // Ornstein-Uhlenbeck with a 2 s time constant
  double gains_at = -1;
  for (std::size_t k = 0; k < n_emg; ++k) {
    const double t = double(k) / fs;
    const WristAngles w = plan.wrist(t);
    if (t - gains_at >= 1.0 / 400.0) {  // the anatomy moves slowly: refresh at 400 Hz
      gains = electrode_gains(dev, subject, donning, w.pronation);
      gains_at = t;
    }
    const int g = plan.gesture_at(t);
    const double fraction = g ? plan.force_fraction(t) : 0.0;
    for (int m = 0; m < n_muscles; ++m) {
      drift[m] += -drift[m] * drift_step + 0.1 * std::sqrt(2 * drift_step) * rng.normal();
      const Muscle& mu = muscles[std::size_t(m)];
      double a = o.tone + gs[std::size_t(g)].synergy[m] * fraction * subject.force_gain;
      if (mu.wrist_muscle) {
        // Holding the wrist flexed, extended or rotated takes its own muscles.
        if (mu.name.find("flexor carpi") != std::string::npos) a += 0.25 * std::max(0.0, w.flexion) / (30 * kDeg);
        if (mu.name.find("extensor carpi") != std::string::npos) a += 0.25 * std::max(0.0, -w.flexion) / (30 * kDeg);
        if (mu.name.find("pronator") != std::string::npos) a += 0.2 * std::abs(w.pronation) / (45 * kDeg);
      }
      activation[m] = std::max(0.0, a * (1.0 + drift[m]));
      s[m] = mu.amplitude_uv * activation[m] * sources[std::size_t(m)].next(rng.normal());
    }
    x.noalias() = gains * s;
    for (int c = 0; c < dev.channels(); ++c) {
      double v = x[c] + dev.emg_noise_uv * rng.normal() + dc_offset[c];
      if (dev.int8_units) v = std::clamp(std::round(v * dev.units_per_uv), -128.0, 127.0);
      emg.data(Eigen::Index(k), c) = float(v);
    }
    emg.t[k] = t;
  }
  rec.emg = std::move(emg);
  return rec;
}

}  // namespace midhmi::sim
