#include "midhmi/decoder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "midhmi/core/number_format.hpp"
#include "midhmi/core/ring_buffer.hpp"
#include "midhmi/decoder/debouncer.hpp"
#include "midhmi/decoder/grasp_evidence.hpp"
#include "midhmi/decoder/probability_average.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/pose/pose_factory.hpp"
#include "midhmi/signal/session_aligner.hpp"

namespace midhmi {
namespace {

std::unique_ptr<StationarityDetector> pose_detector(models::Model<float>& model, const DecoderOptions& o, double imu_rate) {
  const DetectorKind kind = o.pose_detector.value_or(model.zupt() ? DetectorKind::mlp : DetectorKind::shoe);
  if (kind == DetectorKind::mlp) {
    if (!model.zupt()) throw ConfigError(model.source() + ": the pose detector 'mlp' needs a model file with a 'zupt' network");
    return model.take_zupt();
  }
  if (kind == DetectorKind::labels) throw ConfigError("the pose detector 'labels' reads labels in the samples, which a Decoder never gets");
  DetectorConfig d;
  d.kind = kind;
  return make_detector(d, imu_rate);
}

decoder::DebounceWindows debounce_windows(const DecoderOptions& o) {
  return {.change = o.debounce_windows, .regrasp = o.regrasp_debounce_windows, .onset = o.regrasp_onset_windows};
}

decoder::EvidenceOptions evidence_options(const DecoderOptions& o) {
  if (o.evidence_restart_windows < 0)
    throw ConfigError("DecoderOptions::evidence_restart_windows is " + std::to_string(o.evidence_restart_windows) +
                      ": 0 (never) or more windows");
  if (!(o.evidence_margin >= 0))
    throw ConfigError("DecoderOptions::evidence_margin is " + format_number(o.evidence_margin) + ": 0 (none) or more nats");
  return {.change = o.debounce_windows, .restart = o.evidence_restart_windows, .margin = o.evidence_margin};
}

signal::SessionAlignerConfig aligner_config(const models::Model<float>& model, const DecoderOptions& o, int channels, bool need_wrist) {
  const auto& meta = model.metadata();
  signal::SessionAlignerConfig c;
  c.channels = channels;
  c.rate_hz = meta.window.rate_hz;
  c.preprocessing = signal::Preprocessing::from_json(meta.preprocessing);
  if (!c.preprocessing.empty() && std::abs(c.preprocessing.rate_hz() - c.rate_hz) > 1e-6 * c.rate_hz)
    throw ConfigError(model.source() + ": preprocessing designed for " + std::to_string(c.preprocessing.rate_hz()) + " Hz, windows at " +
                      std::to_string(c.rate_hz) + " Hz");
  c.wrist = meta.wrist;
  c.q_offset = o.q_offset ? *o.q_offset : meta.q_offset;
  c.max_gap_s = o.max_gap_s;
  c.need_wrist = need_wrist;
  c.imu_wait_s = o.watchdog_s;
  c.history = std::size_t(meta.window.length + meta.window.step);
  return c;
}

}  // namespace

std::string describe_flags(std::uint32_t flags) {
  if (flags == 0) return "ok";
  std::string s;
  for_each_flag(flags, [&](std::string_view name) {
    if (!s.empty()) s += ',';
    s += name;
  });
  return s;
}

std::string_view to_string(Admission a) noexcept {
  switch (a) {
    case Admission::accepted: return "accepted";
    case Admission::wrong_channel_count: return "wrong_channel_count";
    case Admission::not_finite: return "not_finite";
    case Admission::out_of_range: return "out_of_range";
    case Admission::not_unit_quaternion: return "not_unit_quaternion";
    case Admission::out_of_order: return "out_of_order";
  }
  return "?";
}

struct Decoder::Impl {
  models::Model<float> model;
  DecoderOptions o;
  models::AdfNet<float>* adf = nullptr;
  std::vector<models::McfNet<float>*> mcf_by_class;  // nullptr for rest and grasps without a network
  std::vector<std::string> classes;
  int channels = 0, length = 0, step = 0;
  double rate = 0;
  bool need_wrist = true;

  // The sEMG on its clock with its wrist quaternion: finalised samples are
  // read back from the aligner's history when a window completes.
  std::optional<signal::SessionAligner> aligner;
  long next_window_end = 0;
  double last_emg_t = -1e300, last_hand_t = -1e300, last_fore_t = -1e300;

  // Networks' inputs, contiguous.
  nn::Mat<float> emg_window, wrist_window;
  nn::Vec<float> logits;
  decoder::Debouncer debounce;
  decoder::ProbabilityAverage average;
  decoder::GraspEvidence evidence;
  decoder::ForceCommand latch;
  double force_estimate = 0;

  // Pose and command.
  std::unique_ptr<HandPoseEstimator> pose;
  HandPose last_pose;
  Eigen::Vector3d pose_at_last_output = Eigen::Vector3d::Zero();
  bool have_pose_reference = false;
  Eigen::Vector3d robot_p = Eigen::Vector3d::Zero();
  Quatd robot_q;
  double last_output_t = -1e300;
  double last_grip = 0;

  // Outputs waiting to be polled.
  RingBuffer<DecoderOutput> queue;
  DecoderStats stats;
  double newest_t = -1e300;

  Impl(models::Model<float> m, const DecoderOptions& opt)
      : model(std::move(m)), o(opt), debounce(debounce_windows(opt)), latch(opt.force) {
    adf = model.adf();
    if (!adf) throw ConfigError(model.source() + ": the decoder needs a gesture network ('adf')");
    const auto& meta = model.metadata();
    classes = adf->config().classes;
    channels = adf->config().emg_channels;
    rate = meta.window.rate_hz;
    length = meta.window.length;
    step = meta.window.step;
    need_wrist = adf->config().fusion != models::AdfFusion::emg_only;
    for (const auto& name : classes) {
      models::McfNet<float>* net = model.mcf(name);
      if (net && net->config().emg_channels != channels)
        throw ConfigError(model.source() + ": mcf." + name + " reads " + std::to_string(net->config().emg_channels) +
                          " sEMG channels, adf " + std::to_string(channels));
      if (net && net->config().fusion == models::McfFusion::dual) need_wrist = true;
      mcf_by_class.push_back(net);
      if (net) net->prepare(length);
    }
    aligner.emplace(aligner_config(model, o, channels, need_wrist));
    emg_window.setZero(channels, length);  // zero: window_rms() before the first window
    wrist_window.resize(4, length);
    logits.resize(Eigen::Index(classes.size()));
    average = decoder::ProbabilityAverage(int(classes.size()), o.probability_windows);
    evidence = decoder::GraspEvidence(int(classes.size()), evidence_options(o));
    adf->prepare(length);
    next_window_end = length;

    PoseConfig pc;
    pc.options.q_offset = aligner->config().q_offset;
    pc.options.gravity_mode = o.hand_gravity;
    pc.options.attitude = o.hand_attitude;
    pc.estimator.kind = o.pose_estimator;
    pose = std::make_unique<HandPoseEstimator>(pc.options, pose_detector(model, o, o.imu_rate_hz), make_position_estimator(pc.estimator));

    // One advance can complete every window of the aligner's history and
    // waiting room at once (a stream that went silent, flush()): the queue
    // holds at least that many, so that a caller who polls after each push
    // never loses an output.
    const std::size_t samples_held = std::size_t(length + step) + std::size_t(std::ceil(2 * std::max(o.watchdog_s, o.max_gap_s) * rate)) + 64;
    const std::size_t ring_windows = samples_held / std::size_t(step) + 2;
    DecoderOutput prototype;
    prototype.probabilities = Eigen::VectorXf::Zero(Eigen::Index(classes.size()));
    queue = RingBuffer<DecoderOutput>(std::max({std::size_t(1), o.output_queue, ring_windows}), prototype);
  }

  void see(double t) noexcept { newest_t = std::max(newest_t, t); }

  // Finalises what the IMUs now cover (or what waited too long) and runs
  // the windows that became complete.
  void advance(double now) noexcept {
    aligner->advance(now, [this](long index) { on_final(index); });
  }
  void on_final(long index) noexcept {
    if (index + 1 == next_window_end) {
      run_window(index + 1 - length);
      next_window_end += step;
    }
  }

  void run_window(long first) noexcept {
    bool valid = true;
    for (long k = 0; k < length; ++k) {
      const signal::AlignedSample& s = aligner->sample(first + k);
      emg_window.col(Eigen::Index(k)) = s.emg;
      wrist_window.col(Eigen::Index(k)) = s.wrist;
      valid = valid && s.valid;
    }
    const double t = aligner->sample(first + length - 1).t;
    DecoderOutput& out = emplace();
    out.t = t;
    out.window = stats.windows++;
    out.flags = 0;
    if (!valid) {
      out.flags |= kGapInWindow;
      // Only a stream this session reads can be silent: an armband-only
      // session (sEMG model, no hand pose) has no IMU to wait for.
      if (o.hand_pose && newest_t - last_hand_t > o.watchdog_s) out.flags |= kHandImuSilent;
      if (need_wrist && newest_t - last_fore_t > o.watchdog_s) out.flags |= kForearmImuSilent;
      ++stats.invalid_windows;
    }
    // Gesture: run the network even on an invalid window? No: its inputs
    // are not trusted, so the decision stays as it was.
    out.gesture_valid = valid;
    if (valid) {
      adf->forward(emg_window, wrist_window, logits);
      const float m = logits.maxCoeff();
      out.probabilities = (logits.array() - m).exp();
      out.probabilities /= out.probabilities.sum();
      Eigen::Index arg = 0;
      logits.maxCoeff(&arg);
      out.predicted = int(arg);
      const int before = gesture();
      const int g = decide(out);
      if (g != before) {
        latch.transition();
        if (models::McfNet<float>* net = mcf_by_class[std::size_t(g)]) net->reset_state();
      }
      if (models::McfNet<float>* net = mcf_by_class[std::size_t(g)]) {
        force_estimate = net->step(emg_window, wrist_window);
        last_grip = latch.update(force_estimate);
      } else {
        force_estimate = 0;
        latch.transition();
        last_grip = 0;
      }
    } else {
      out.probabilities.setConstant(0.0f);
      out.predicted = -1;
      // What the decision remembers of the windows before a gap ends there:
      // the person may have changed their grasp meanwhile.
      evidence.interrupt();
      debounce.interrupt();
      average.reset();
    }
    out.gesture = gesture();
    out.force_estimate = force_estimate;
    out.grip_force = last_grip;  // held on an invalid window
    fill_command(out, t);
    out.valid = out.flags == 0;
  }

  // The commanded gesture, and the decision of this window (its logits and probabilities).
  int gesture() const noexcept { return o.gesture_policy == decoder::GesturePolicy::evidence ? evidence.current() : debounce.current(); }
  int decide(const DecoderOutput& out) noexcept {
    if (o.gesture_policy == decoder::GesturePolicy::evidence) return evidence.update(logits);
    int decision = out.predicted;
    if (average.windows() > 1) {
      Eigen::Index mean_arg = 0;
      average.update(out.probabilities).maxCoeff(&mean_arg);
      decision = int(mean_arg);
    }
    return debounce.update(decision);
  }

  void fill_command(DecoderOutput& out, double t) noexcept {
    out.has_pose = o.hand_pose;
    if (!o.hand_pose) {  // gesture and grip only: nothing to hold or move
      out.pose_valid = false;
      out.hand_position.setZero();
      out.hand_orientation = Quatd();
      out.delta_p.setZero();
      out.robot_position = robot_p;
      out.robot_orientation = robot_q;
      last_output_t = t;
      return;
    }
    const bool pose_fresh = last_pose.valid && t - last_pose.t <= o.watchdog_s;
    out.pose_valid = pose_fresh;
    if (!pose_fresh) out.flags |= kNoPose | (newest_t - last_hand_t > o.watchdog_s ? kHandImuSilent : 0u);
    out.hand_position = last_pose.world_p_hand;
    out.hand_orientation = last_pose.world_q_hand;
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    if (pose_fresh && have_pose_reference) delta = last_pose.world_p_hand - pose_at_last_output;
    if (pose_fresh) {
      pose_at_last_output = last_pose.world_p_hand;
      have_pose_reference = true;
    }
    // Per-step translation limit: the command never moves faster than max_speed.
    const double dt = last_output_t > -1e299 ? std::max(0.0, t - last_output_t) : step / rate;
    const double limit = o.max_speed_m_s * dt;
    if (delta.norm() > limit) delta *= limit / delta.norm();
    if (out.flags != 0) delta.setZero();  // hold position
    out.delta_p = delta;
    robot_p += delta;
    if (pose_fresh && out.flags == 0) robot_q = last_pose.world_q_hand;
    out.robot_position = robot_p;
    out.robot_orientation = robot_q;
    last_output_t = t;
  }

  // The next output slot; a full queue drops its oldest output.
  DecoderOutput& emplace() noexcept {
    if (queue.full()) {
      queue.pop_front();
      ++stats.dropped_outputs;
    }
    return queue.push_back();
  }

  // A hold when the sEMG has stopped: the command keeps position and grip.
  void maybe_hold(double now) noexcept {
    const double step_s = step / rate;
    if (now - last_emg_t <= o.watchdog_s || now - last_output_t < step_s - 1e-9) return;
    DecoderOutput& out = emplace();
    out.t = now;
    out.window = -1;
    out.flags = kEmgSilent;
    out.probabilities.setConstant(0.0f);
    out.predicted = -1;
    out.gesture = gesture();
    out.gesture_valid = false;
    out.force_estimate = force_estimate;
    out.grip_force = last_grip;
    fill_command(out, now);
    out.valid = false;
    ++stats.holds;
  }

  void reset() noexcept {
    aligner->reset();
    next_window_end = length;
    last_emg_t = last_hand_t = last_fore_t = -1e300;
    debounce = decoder::Debouncer(debounce_windows(o));
    average.reset();
    evidence.reset();
    latch = decoder::ForceCommand(o.force);
    for (models::McfNet<float>* net : mcf_by_class)
      if (net) net->reset_state();
    force_estimate = 0;
    pose->reset();
    last_pose = HandPose{};
    pose_at_last_output.setZero();
    have_pose_reference = false;
    robot_p.setZero();
    robot_q = Quatd();
    last_output_t = -1e300;
    last_grip = 0;
    queue.clear();
    stats = DecoderStats{};
    newest_t = -1e300;
  }
};

Decoder::Decoder(models::Model<float> model, const DecoderOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), options)) {}
Decoder Decoder::from_file(const std::filesystem::path& model, const DecoderOptions& options) {
  return Decoder(models::Model<float>::load(model), options);
}
Decoder::~Decoder() = default;
Decoder::Decoder(Decoder&&) noexcept = default;
Decoder& Decoder::operator=(Decoder&&) noexcept = default;

Admission Decoder::push_emg(double t, std::span<const float> x) noexcept {
  Impl& d = *impl_;
  Admission a = Admission::accepted;
  if (int(x.size()) != d.channels) a = Admission::wrong_channel_count;
  else if (!std::isfinite(t)) a = Admission::not_finite;
  else if (!(t > d.last_emg_t)) a = Admission::out_of_order;
  for (std::size_t c = 0; a == Admission::accepted && c < x.size(); ++c) {
    if (!std::isfinite(x[c])) a = Admission::not_finite;
    else if (std::abs(x[c]) > d.o.max_abs_emg) a = Admission::out_of_range;
  }
  if (a != Admission::accepted) {
    ++d.stats.rejected_emg;
    return a;
  }
  d.aligner->push_emg(t, x, [&d](long index) { d.on_final(index); });
  d.stats.gaps = d.aligner->emg_gaps();
  d.last_emg_t = t;
  ++d.stats.emg_samples;
  d.see(t);
  d.advance(d.newest_t);
  return a;
}

Admission Decoder::push_hand_imu(double t, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro, const Quatd* quat) noexcept {
  Impl& d = *impl_;
  Admission a = Admission::accepted;
  if (!std::isfinite(t) || !acc.allFinite() || !gyro.allFinite() || (quat && !quat->wxyz().allFinite())) a = Admission::not_finite;
  else if (!(t > d.last_hand_t)) a = Admission::out_of_order;
  else if (acc.norm() > d.o.max_acc_m_s2 || gyro.norm() > d.o.max_gyro_rad_s) a = Admission::out_of_range;
  else if (quat && std::abs(quat->wxyz().norm() - 1.0) > d.o.max_quat_norm_error) a = Admission::not_unit_quaternion;
  if (a != Admission::accepted) {
    ++d.stats.rejected_hand;
    return a;
  }
  const Quatd q = quat ? quat->renormalized() : Quatd();
  if (quat) d.aligner->push_hand(t, q);
  d.last_hand_t = t;
  ++d.stats.hand_imu_samples;
  ImuSample s;
  s.t = t;
  s.acc = acc;
  s.gyro = gyro;
  d.last_pose = d.pose->update(s, quat ? &q : nullptr);
  d.see(t);
  d.advance(d.newest_t);
  return a;
}

Admission Decoder::push_forearm_imu(double t, const Quatd& quat) noexcept {
  Impl& d = *impl_;
  Admission a = Admission::accepted;
  if (!std::isfinite(t) || !quat.wxyz().allFinite()) a = Admission::not_finite;
  else if (!(t > d.last_fore_t)) a = Admission::out_of_order;
  else if (std::abs(quat.wxyz().norm() - 1.0) > d.o.max_quat_norm_error) a = Admission::not_unit_quaternion;
  if (a != Admission::accepted) {
    ++d.stats.rejected_forearm;
    return a;
  }
  d.aligner->push_forearm(t, quat.renormalized());
  d.last_fore_t = t;
  ++d.stats.forearm_imu_samples;
  d.see(t);
  d.advance(d.newest_t);
  return a;
}

bool Decoder::poll(DecoderOutput& out, std::optional<double> now) noexcept {
  Impl& d = *impl_;
  const double t_now = now.value_or(d.newest_t);
  d.advance(t_now);
  if (d.queue.empty()) d.maybe_hold(t_now);
  if (d.queue.empty()) return false;
  const DecoderOutput& front = d.queue.front();
  // Copy into the caller's object; its vector keeps its storage after the first poll.
  if (out.probabilities.size() != front.probabilities.size()) out.probabilities.resize(front.probabilities.size());
  out = front;
  d.queue.pop_front();
  return true;
}

void Decoder::flush() noexcept { impl_->advance(std::numeric_limits<double>::infinity()); }

void Decoder::reset() noexcept { impl_->reset(); }

void Decoder::set_robot_pose(const Eigen::Vector3d& position, const Quatd& orientation) noexcept {
  impl_->robot_p = position;
  impl_->robot_q = orientation;
}

const DecoderStats& Decoder::stats() const noexcept { return impl_->stats; }
const DecoderOptions& Decoder::options() const noexcept { return impl_->o; }
const models::ModelMetadata& Decoder::metadata() const noexcept { return impl_->model.metadata(); }
const std::vector<std::string>& Decoder::class_names() const noexcept { return impl_->classes; }
int Decoder::emg_channels() const noexcept { return impl_->channels; }
double Decoder::emg_rate_hz() const noexcept { return impl_->rate; }
int Decoder::window_length() const noexcept { return impl_->length; }
int Decoder::window_step() const noexcept { return impl_->step; }
double Decoder::window_step_s() const noexcept { return impl_->step / impl_->rate; }
void Decoder::window_rms(std::span<float> rms) const noexcept {
  const auto& w = impl_->emg_window;
  const std::size_t n = std::min(rms.size(), std::size_t(w.rows()));
  for (std::size_t c = 0; c < n; ++c) rms[c] = std::sqrt(w.row(Eigen::Index(c)).squaredNorm() / float(w.cols()));
}

}  // namespace midhmi
