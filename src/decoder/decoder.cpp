#include "midhmi/decoder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/signal/preprocessing.hpp"

namespace midhmi {
namespace {

// The newest samples of one IMU's orientation, for interpolation at sEMG
// times. Fixed capacity: push never allocates.
class QuatRing {
 public:
  explicit QuatRing(std::size_t capacity) : t_(capacity), q_(capacity) {}

  bool push(double t, const Quatd& q) noexcept {
    if (size_ && !(t > newest())) return false;  // out of order or repeated
    head_ = (head_ + 1) % t_.size();
    t_[head_] = t;
    q_[head_] = q;
    size_ = std::min(size_ + 1, t_.size());
    return true;
  }
  bool empty() const noexcept { return size_ == 0; }
  double newest() const noexcept { return t_[head_]; }
  double oldest() const noexcept { return t_[index(size_ - 1)]; }

  enum class Cover { yes, not_yet, gap, lost };
  /// The orientation at t by slerp between the samples around it, as
  /// signal::resample_slerp computes it offline.
  Cover at(double t, double max_gap_s, Quatd& out) const noexcept {
    if (size_ == 0 || t > newest()) return Cover::not_yet;
    if (t < oldest()) return Cover::lost;
    std::size_t k = 0;  // k-th newest; walk back to the first sample at or before t
    while (k + 1 < size_ && t_[index(k)] > t) ++k;
    const std::size_t i = index(k);
    if (t == t_[i]) {
      out = q_[i];
      return Cover::yes;
    }
    const std::size_t j = index(k - 1);  // the sample after t (k >= 1 here)
    const double span = t_[j] - t_[i];
    if (span > max_gap_s) return Cover::gap;
    out = slerp(q_[i], q_[j], (t - t_[i]) / span);
    return Cover::yes;
  }

 private:
  std::size_t index(std::size_t k) const noexcept { return (head_ + t_.size() - k) % t_.size(); }
  std::vector<double> t_;
  std::vector<Quatd> q_;
  std::size_t head_ = 0, size_ = 0;
};

std::unique_ptr<StationarityDetector> pose_detector(models::Model<float>& model, const DecoderOptions& o, double imu_rate) {
  const bool mlp = o.pose_detector == "mlp" || (o.pose_detector == "auto" && model.zupt());
  if (mlp) {
    if (!model.zupt()) throw ConfigError("the pose detector 'mlp' needs a model file with a 'zupt' network");
    return model.take_zupt();
  }
  DetectorConfig d;
  d.name = o.pose_detector == "auto" ? "shoe" : o.pose_detector;
  return make_detector(d, imu_rate);
}

}  // namespace

std::string describe_flags(std::uint32_t flags) {
  if (flags == 0) return "ok";
  std::string s;
  auto add = [&](std::uint32_t bit, const char* what) {
    if (!(flags & bit)) return;
    if (!s.empty()) s += ',';
    s += what;
  };
  add(kGapInWindow, "gap");
  add(kEmgSilent, "emg_silent");
  add(kHandImuSilent, "hand_imu_silent");
  add(kForearmImuSilent, "forearm_imu_silent");
  add(kNoPose, "no_pose");
  return s;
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

  // sEMG after preprocessing, with its wrist quaternion and validity, in a ring.
  signal::SosFilter<double> filter;
  bool filtering = false;
  Eigen::VectorXd filter_in;
  std::size_t capacity = 0;
  Eigen::MatrixXf emg_ring, wrist_ring;
  std::vector<double> t_ring;
  std::vector<std::uint8_t> valid_ring;
  long pushed = 0;     // sEMG samples in (absolute index of the next)
  long finalized = 0;  // samples whose wrist is known (or given up)
  long next_window_end = 0;
  double last_emg_t = -1e300;

  QuatRing hand_q, fore_q;
  double last_hand_t = -1e300, last_fore_t = -1e300;
  WristOrientation<double> wrist;

  // Networks' inputs, contiguous.
  nn::Mat<float> emg_window, wrist_window;
  nn::Vec<float> logits;
  decoder::Debouncer debounce;
  decoder::ForceLatch latch;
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
  std::vector<DecoderOutput> queue;
  Quatd q_offset;  ///< the options' or the model file's
  std::size_t queue_head = 0, queue_size = 0;
  DecoderStats stats;
  double newest_t = -1e300;

  Impl(models::Model<float> m, const DecoderOptions& opt)
      : model(std::move(m)), o(opt), hand_q(512), fore_q(512), debounce(opt.debounce_windows),
        latch(opt.force_policy, opt.latch_windows) {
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
    wrist = WristOrientation<double>(meta.wrist);
    const signal::Preprocessing pre = signal::Preprocessing::from_json(meta.preprocessing);
    if (!pre.empty()) {
      if (std::abs(pre.rate_hz() - rate) > 1e-6 * rate)
        throw ConfigError(model.source() + ": preprocessing designed for " + std::to_string(pre.rate_hz()) + " Hz, windows at " +
                          std::to_string(rate) + " Hz");
      filter = pre.make_filter(channels);
      filtering = true;
    }
    filter_in.resize(channels);
    // Samples wait in the ring for the IMUs for up to the watchdog limit.
    capacity = std::size_t(length + step) + std::size_t(std::ceil(2 * o.watchdog_s * rate)) + 64;
    emg_ring.resize(channels, Eigen::Index(capacity));
    wrist_ring.resize(4, Eigen::Index(capacity));
    t_ring.resize(capacity);
    valid_ring.resize(capacity);
    emg_window.resize(channels, length);
    wrist_window.resize(4, length);
    logits.resize(Eigen::Index(classes.size()));
    adf->prepare(length);
    next_window_end = length;

    PoseConfig pc;
    q_offset = o.q_offset ? *o.q_offset : meta.q_offset;
    pc.options.q_offset = q_offset;
    pc.options.gravity_mode = o.hand_gravity;
    pc.options.attitude = o.hand_attitude;
    pc.estimator.name = o.pose_estimator;
    pose = std::make_unique<HandPoseEstimator>(pc.options, pose_detector(model, o, o.imu_rate_hz), make_position_estimator(pc.estimator));

    // One advance can complete every window of the sample ring at once (a
    // stream that went silent, flush()): the queue holds at least that many,
    // so that a caller who polls after each push never loses an output.
    const std::size_t ring_windows = capacity / std::size_t(step) + 2;
    queue.resize(std::max({std::size_t(1), o.output_queue, ring_windows}));
    for (auto& q : queue) q.probabilities.resize(Eigen::Index(classes.size()));
  }

  std::size_t slot(long index) const noexcept { return std::size_t(index % long(capacity)); }

  void see(double t) noexcept { newest_t = std::max(newest_t, t); }

  // Gives every waiting sEMG sample its wrist quaternion once the IMUs cover
  // it (or marks it invalid), then runs the windows that became complete.
  void advance(double now) noexcept {
    while (finalized < pushed) {
      const std::size_t s = slot(finalized);
      const double t = t_ring[s];
      bool valid = valid_ring[s] != 0;
      if (need_wrist) {
        Quatd h, f;
        const auto ch = hand_q.at(t, o.max_gap_s, h), cf = fore_q.at(t, o.max_gap_s, f);
        // Wait for the IMUs while they may still deliver; give up after the watchdog limit.
        const bool hand_waiting = ch == QuatRing::Cover::not_yet && now - t <= o.watchdog_s;
        const bool fore_waiting = cf == QuatRing::Cover::not_yet && now - t <= o.watchdog_s;
        if (hand_waiting || fore_waiting) break;
        if (ch == QuatRing::Cover::yes && cf == QuatRing::Cover::yes) {
          const Quatd q = wrist(apply_offset(q_offset, f), apply_offset(q_offset, h));
          wrist_ring.col(Eigen::Index(s)) << float(q.w()), float(q.x()), float(q.y()), float(q.z());
        } else {
          valid = false;
          wrist_ring.col(Eigen::Index(s)) << 1.0f, 0.0f, 0.0f, 0.0f;
        }
      } else {
        wrist_ring.col(Eigen::Index(s)) << 1.0f, 0.0f, 0.0f, 0.0f;
      }
      valid_ring[s] = valid;
      ++finalized;
      if (finalized == next_window_end) {
        run_window(finalized - length);
        next_window_end += step;
      }
    }
  }

  void run_window(long first) noexcept {
    bool valid = true;
    for (long k = 0; k < length; ++k) {
      const std::size_t s = slot(first + k);
      emg_window.col(Eigen::Index(k)) = emg_ring.col(Eigen::Index(s));
      wrist_window.col(Eigen::Index(k)) = wrist_ring.col(Eigen::Index(s));
      valid = valid && valid_ring[s];
    }
    const double t = t_ring[slot(first + length - 1)];
    DecoderOutput& out = emplace();
    out.t = t;
    out.window = stats.windows++;
    out.flags = 0;
    if (!valid) {
      out.flags |= kGapInWindow;
      if (newest_t - last_hand_t > o.watchdog_s) out.flags |= kHandImuSilent;
      if (newest_t - last_fore_t > o.watchdog_s) out.flags |= kForearmImuSilent;
      ++stats.invalid_windows;
    }
    // Gesture: run the network even on an invalid window? No: its inputs
    // are not trusted, so the decision and the state stay as they were.
    if (valid) {
      adf->forward(emg_window, wrist_window, logits);
      const float m = logits.maxCoeff();
      out.probabilities = (logits.array() - m).exp();
      out.probabilities /= out.probabilities.sum();
      Eigen::Index arg = 0;
      logits.maxCoeff(&arg);
      out.predicted = int(arg);
      const int before = debounce.current();
      const int g = debounce.update(out.predicted);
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
    }
    out.gesture = debounce.current();
    out.gesture_name = &classes[std::size_t(out.gesture)];
    out.force_estimate = force_estimate;
    out.grip_force = last_grip;  // held on an invalid window
    fill_command(out, t);
    out.valid = out.flags == 0;
  }

  void fill_command(DecoderOutput& out, double t) noexcept {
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

  DecoderOutput& emplace() noexcept {
    if (queue_size == queue.size()) {  // full: drop the oldest
      queue_head = (queue_head + 1) % queue.size();
      --queue_size;
      ++stats.dropped_outputs;
    }
    DecoderOutput& out = queue[(queue_head + queue_size) % queue.size()];
    ++queue_size;
    return out;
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
    out.gesture = debounce.current();
    out.gesture_name = &classes[std::size_t(out.gesture)];
    out.force_estimate = force_estimate;
    out.grip_force = last_grip;
    fill_command(out, now);
    out.valid = false;
    ++stats.holds;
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

void Decoder::push_emg(double t, std::span<const float> x) noexcept {
  Impl& d = *impl_;
  bool ok = int(x.size()) == d.channels && std::isfinite(t) && t > d.last_emg_t;
  for (std::size_t c = 0; ok && c < x.size(); ++c) ok = std::isfinite(x[c]) && std::abs(x[c]) <= d.o.max_abs_emg;
  if (!ok) {
    ++d.stats.rejected_emg;
    return;
  }
  // A sample that would overwrite one still waiting for the IMUs: give those up first.
  if (d.pushed - d.finalized >= long(d.capacity) - 1) d.advance(std::numeric_limits<double>::infinity());
  const std::size_t s = d.slot(d.pushed);
  if (d.filtering) {
    for (int c = 0; c < d.channels; ++c) d.filter_in[c] = x[std::size_t(c)];
    if (d.pushed == 0) d.filter.start_steady(d.filter_in);  // as training's align_session: no ring from a DC offset
    d.filter.process(d.filter_in);
    for (int c = 0; c < d.channels; ++c) d.emg_ring(c, Eigen::Index(s)) = float(d.filter_in[c]);
  } else {
    for (int c = 0; c < d.channels; ++c) d.emg_ring(c, Eigen::Index(s)) = x[std::size_t(c)];
  }
  d.valid_ring[s] = !(d.pushed > 0 && t - d.last_emg_t > d.o.max_gap_s);  // after an sEMG gap
  if (!d.valid_ring[s]) ++d.stats.gaps;
  d.t_ring[s] = t;
  d.last_emg_t = t;
  ++d.pushed;
  ++d.stats.emg_samples;
  d.see(t);
  d.advance(d.newest_t);
}

void Decoder::push_hand_imu(double t, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro, const Quatd* quat) noexcept {
  Impl& d = *impl_;
  bool ok = std::isfinite(t) && t > d.last_hand_t && acc.allFinite() && gyro.allFinite() && acc.norm() <= d.o.max_acc_m_s2 &&
            gyro.norm() <= d.o.max_gyro_rad_s;
  if (quat) ok = ok && quat->wxyz().allFinite() && std::abs(quat->wxyz().norm() - 1.0) <= d.o.max_quat_norm_error;
  if (!ok) {
    ++d.stats.rejected_hand;
    return;
  }
  const Quatd q = quat ? quat->renormalized() : Quatd();
  if (quat) d.hand_q.push(t, q);
  d.last_hand_t = t;
  ++d.stats.hand_samples;
  ImuSample s;
  s.t = t;
  s.acc = acc;
  s.gyro = gyro;
  d.last_pose = d.pose->update(s, quat ? &q : nullptr);
  d.see(t);
  d.advance(d.newest_t);
}

void Decoder::push_forearm_imu(double t, const Quatd& quat) noexcept {
  Impl& d = *impl_;
  const bool ok = std::isfinite(t) && t > d.last_fore_t && quat.wxyz().allFinite() &&
                  std::abs(quat.wxyz().norm() - 1.0) <= d.o.max_quat_norm_error;
  if (!ok) {
    ++d.stats.rejected_forearm;
    return;
  }
  d.fore_q.push(t, quat.renormalized());
  d.last_fore_t = t;
  ++d.stats.forearm_samples;
  d.see(t);
  d.advance(d.newest_t);
}

bool Decoder::poll(DecoderOutput& out, std::optional<double> now) noexcept {
  Impl& d = *impl_;
  const double t_now = now.value_or(d.newest_t);
  d.advance(t_now);
  if (d.queue_size == 0) d.maybe_hold(t_now);
  if (d.queue_size == 0) return false;
  DecoderOutput& front = d.queue[d.queue_head];
  // Copy into the caller's object; its vector keeps its storage after the first poll.
  out.t = front.t;
  out.window = front.window;
  out.valid = front.valid;
  out.flags = front.flags;
  if (out.probabilities.size() != front.probabilities.size()) out.probabilities.resize(front.probabilities.size());
  out.probabilities = front.probabilities;
  out.predicted = front.predicted;
  out.gesture = front.gesture;
  out.gesture_name = front.gesture_name;
  out.force_estimate = front.force_estimate;
  out.grip_force = front.grip_force;
  out.pose_valid = front.pose_valid;
  out.hand_position = front.hand_position;
  out.hand_orientation = front.hand_orientation;
  out.delta_p = front.delta_p;
  out.robot_position = front.robot_position;
  out.robot_orientation = front.robot_orientation;
  d.queue_head = (d.queue_head + 1) % d.queue.size();
  --d.queue_size;
  return true;
}

void Decoder::flush() noexcept { impl_->advance(std::numeric_limits<double>::infinity()); }

void Decoder::set_robot_pose(const Eigen::Vector3d& position, const Quatd& orientation) noexcept {
  impl_->robot_p = position;
  impl_->robot_q = orientation;
}

const DecoderStats& Decoder::stats() const noexcept { return impl_->stats; }
const models::ModelMetadata& Decoder::metadata() const noexcept { return impl_->model.metadata(); }
const std::vector<std::string>& Decoder::class_names() const noexcept { return impl_->classes; }
int Decoder::emg_channels() const noexcept { return impl_->channels; }
double Decoder::window_step_s() const noexcept { return impl_->step / impl_->rate; }

}  // namespace midhmi
