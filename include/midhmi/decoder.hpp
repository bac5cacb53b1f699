#pragma once
// The Decoder: live sensor samples in, teleoperation commands out
// (docs/decoder.md). Built from a model file (networks, window,
// preprocessing, normalisation, q_offset, wrist form) and runtime options.
//
//   decoder.push_emg(t, channels);                     // 2 kHz, any interleaving
//   decoder.push_hand_imu(t, acc, gyro, &quat);        // 400 Hz
//   decoder.push_forearm_imu(t, quat);                 // 400 Hz
//   while (decoder.poll(out)) send(out);               // one output per window step
//
// Per window: ADF-Net's gesture probabilities and arg-max, the decided
// gesture (by evidence over the grasp, or the paper's debounce), MCF-Net's force for the current grasp (its LSTM reset at each
// transition; latched or continuous), the hand pose (Soft-ZUPT or the
// ZUPT-EKF at the IMU rate), and the command p_Rc(t+1) = p_R(t) + delta_p_H(t),
// W_q_Rc(t+1) = W_q_H(t). Bad samples are rejected, counted and reported
// by the push; a silent stream makes the outputs invalid and the command
// hold position and grip.
//
// The sEMG and the IMU orientations are aligned by signal::SessionAligner,
// the same code that builds the training windows, so that training,
// offline decoding (`midhmi decode`) and online decoding compute the same
// inputs. Real time: after warm-up, push_* and poll allocate nothing.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "midhmi/core/imu.hpp"
#include "midhmi/decoder/force_policy.hpp"
#include "midhmi/decoder/gesture_policy.hpp"
#include "midhmi/geometry/quaternion.hpp"
#include "midhmi/pose/pose_kinds.hpp"

namespace midhmi {

namespace models {
template <class T>
class Model;
struct ModelMetadata;
}  // namespace models

/// Runtime choices of a Decoder: debounce, force policy, limits, watchdog and the pose pipeline.
struct DecoderOptions {
  /// How each window's gesture probabilities become the commanded gesture
  /// (decoder/gesture_policy.hpp). By evidence by default: the grasp held
  /// is the most likely over the whole hold, which gave the highest
  /// accuracy and grasp success measured on simulated people kept apart
  /// for the choice (docs/decoder.md); the paper's arg-max and debounce is
  /// `GesturePolicy::debounce`.
  decoder::GesturePolicy gesture_policy = decoder::GesturePolicy::evidence;
  int debounce_windows = 3;                       ///< a change to or from rest: the paper's 3 consecutive windows (both policies)
  /// evidence: consecutive windows leaning to another grasp after which a
  /// held grasp is decided anew from them (80, 3 s at the 37.5 ms step:
  /// shorter ones broke more holds than they mended); 0: never.
  int evidence_restart_windows = 80;
  /// evidence: nats by which another grasp's summed log-probability must
  /// exceed the held grasp's before the decision turns to it (4: a
  /// likelihood ratio of about 55; with none, a hold's first windows
  /// flickered between neighbouring grasps, docs/decoder.md); 0: none.
  double evidence_margin = 4.0;
  // debounce: the counts below, and the probability average.
  /// A change from a held grasp straight to another (decoder/debouncer.hpp):
  /// a hand lets go before it takes another grasp, so such a change is more
  /// often a confusion of two grasps than an intention. 20 windows (0.75 s
  /// at the 37.5 ms step), except in the first `regrasp_onset_windows` of a
  /// grasp (12, 0.45 s, while its force rises), were the best of those
  /// measured on simulated people kept apart for the choice (docs/decoder.md);
  /// set it to `debounce_windows` for the paper's debounce.
  int regrasp_debounce_windows = 20;
  int regrasp_onset_windows = 12;  ///< a grasp's first windows, in which a change to another grasp needs only `debounce_windows`
  /// The gesture decision (the debounce's input) is the arg-max of the mean
  /// probabilities of this many windows (decoder/probability_average.hpp);
  /// 1: each window's own arg-max, the paper's.
  int probability_windows = 1;
  /// What the grip command does with MCF-Net's estimates (decoder/force_policy.hpp).
  /// Smoothed by default: as close to the force as the estimate, 40 % of
  /// the continuous command's jerk (docs/evaluation.md); the paper's latch
  /// is `ForcePolicy::latch`.
  decoder::ForcePolicyParams force;
  double watchdog_s = 0.1;                        ///< a needed stream silent longer than this: hold
  double max_gap_s = 0.05;                        ///< longer gaps invalidate the samples they cover
  double max_speed_m_s = 1.0;                     ///< per-step translation limit of the command
  /// Pose: the stationarity detector (none given: the model's stationarity
  /// MLP when it has one, SHOE otherwise) and the position estimator
  /// (Soft-ZUPT, the paper's, or the ZUPT-EKF).
  std::optional<DetectorKind> pose_detector;
  /// Soft-ZUPT (the paper's), naive integration or the ZUPT-EKF.
  EstimatorKind pose_estimator = EstimatorKind::ekf;  ///< the ZUPT-EKF: 11 times less drift than Soft-ZUPT (docs/evaluation.md)
  double imu_rate_hz = 400.0;                     ///< nominal hand IMU rate (for the detectors' windows)
  /// world_q_imuworld of this session (`midhmi calibrate`), in place of the
  /// model file's: the IMUs' world moves with every set-up, the networks do not.
  std::optional<Quatd> q_offset;
  /// What the hand IMU's acceleration holds.
  GravityMode hand_gravity = GravityMode::included;
  /// Attitude from the hand IMU's own quaternion (when pushed) or the attitude filter.
  AttitudeSource hand_attitude = AttitudeSource::imu_quaternion;
  /// The session has a hand pose (a hand IMU). Without one (an armband
  /// alone, a prosthesis-like set-up), the outputs carry gesture and grip
  /// only: no pose, no position target, and their validity does not wait
  /// for a pose (no `no_pose` flag).
  bool hand_pose = true;
  // Sample limits: beyond them a sample is rejected (never propagated).
  double max_abs_emg = 1e5;          ///< in the recording's units (uV)
  /// m/s^2, per component.
  double max_acc_m_s2 = 200.0;
  /// rad/s, per component.
  double max_gyro_rad_s = 50.0;
  double max_quat_norm_error = 0.1;  ///< | |q| - 1 | above this: not a unit quaternion
  std::size_t output_queue = 16;     ///< outputs kept until polled (older ones are dropped and counted); at least the windows of the sample ring
};

/// Why an output is not valid (bit flags; 0 = valid).
enum DecoderFlag : std::uint32_t {
  kGapInWindow = 1u << 0,        ///< a needed stream had a gap inside the window
  kEmgSilent = 1u << 1,          ///< no sEMG for longer than the watchdog limit
  kHandImuSilent = 1u << 2,
  kForearmImuSilent = 1u << 3,
  kNoPose = 1u << 4,             ///< the hand pose is not available (yet)
};
/// The names of the DecoderFlag bits, bit 0 first (the output table's flags column).
inline constexpr std::string_view kDecoderFlagNames[] = {"gap", "emg_silent", "hand_imu_silent", "forearm_imu_silent", "no_pose"};

/// Calls f(name) for every flag set in `flags`, in bit order.
template <class F>
void for_each_flag(std::uint32_t flags, F&& f) {
  for (std::size_t bit = 0; bit < std::size(kDecoderFlagNames); ++bit)
    if (flags & (1u << bit)) f(kDecoderFlagNames[bit]);
}
/// The flags' names, comma-separated ("gap,no_pose"); "ok" for none.
std::string describe_flags(std::uint32_t flags);

/// What a push did with its sample.
enum class Admission : std::uint8_t {
  accepted,
  wrong_channel_count,  ///< sEMG with another number of values than the model's channels
  not_finite,           ///< a NaN or infinity in the time or a value
  out_of_range,         ///< beyond the options' limits (max_abs_emg, max_acc_m_s2, max_gyro_rad_s)
  not_unit_quaternion,  ///< | |q| - 1 | above max_quat_norm_error
  out_of_order,         ///< not after the stream's previous accepted sample
};
/// "accepted", "wrong_channel_count", ...
std::string_view to_string(Admission a) noexcept;

/// One decode step: gesture, force and pose of one sEMG window, and the robot command they give.
struct DecoderOutput {
  double t = 0;                    ///< session time of the window's last sEMG sample (or of the hold)
  long window = -1;                ///< window index since the start (-1 for a hold without a window)
  /// False when any flag is set: hold the robot.
  bool valid = false;
  /// DecoderFlag bits: why the output is not valid.
  std::uint32_t flags = 0;
  Eigen::VectorXf probabilities;   ///< softmax of ADF-Net's logits, one per class
  int predicted = -1;              ///< arg-max of this window
  int gesture = 0;                 ///< the decided gesture (evidence or debounce): an index into Decoder::class_names()
  /// The networks ran on this window's inputs: `probabilities`, `predicted`
  /// and `force_estimate` are this window's (false for a window with a gap,
  /// and for a hold). The gesture and grip parts of the command are good
  /// whenever this is, whatever the pose.
  bool gesture_valid = false;
  double force_estimate = 0;       ///< MCF-Net's estimate this window (N)
  double grip_force = 0;           ///< the force command after the policy (N)
  /// The session has a hand pose (DecoderOptions::hand_pose): without one,
  /// the pose and position fields below are absent (zero) and mean nothing.
  bool has_pose = true;
  /// hand_position and hand_orientation hold an estimate.
  bool pose_valid = false;
  Eigen::Vector3d hand_position = Eigen::Vector3d::Zero();  ///< p_hat(t), world
  Quatd hand_orientation;                                   ///< W_q_H(t)
  Eigen::Vector3d delta_p = Eigen::Vector3d::Zero();        ///< hand translation since the last output
  Eigen::Vector3d robot_position = Eigen::Vector3d::Zero(); ///< p_Rc(t+1)
  Quatd robot_orientation;                                  ///< W_q_Rc(t+1)
};

/// Counts since construction or reset(), for monitoring a session.
struct DecoderStats {
  /// Samples accepted, per stream.
  ///@{
  long emg_samples = 0, hand_imu_samples = 0, forearm_imu_samples = 0;
  ///@}
  /// Samples rejected, per stream (see Admission).
  ///@{
  long rejected_emg = 0, rejected_hand = 0, rejected_forearm = 0;
  ///@}
  /// Windows decoded, those not valid, outputs without a window (watchdog
  /// holds), and outputs dropped because the queue was full.
  ///@{
  long windows = 0, invalid_windows = 0, holds = 0, dropped_outputs = 0;
  ///@}
  long gaps = 0;  ///< sEMG gaps longer than max_gap_s
};

/// Live sensor samples in, one DecoderOutput per window step out (docs/decoder.md); real time after warm-up.
class Decoder {
 public:
  /// ConfigError naming the model file and what does not fit (no gesture
  /// network, channel counts that disagree, a detector the file cannot give).
  Decoder(models::Model<float> model, const DecoderOptions& options = {});
  /// Reads a model file (models::Model<float>::load); InputError or ConfigError naming the file and the problem.
  static Decoder from_file(const std::filesystem::path& model, const DecoderOptions& options = {});
  ~Decoder();
  /// Moves the whole state; the moved-from Decoder may only be destroyed or assigned.
  Decoder(Decoder&&) noexcept;
  /// Moves the whole state; the moved-from Decoder may only be destroyed or assigned.
  Decoder& operator=(Decoder&&) noexcept;

  /// One sEMG sample of every channel (the model's channel count), raw units.
  Admission push_emg(double t, std::span<const float> channels) noexcept;
  /// One hand IMU sample: body-frame acceleration (as options.hand_gravity
  /// says), angular rate, and the on-board orientation when there is one.
  Admission push_hand_imu(double t, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro, const Quatd* quat = nullptr) noexcept;
  /// One forearm IMU orientation (imuworld frame, like the hand's).
  Admission push_forearm_imu(double t, const Quatd& quat) noexcept;

  /// The next output, if a window step (or a hold) is due. `now` is the
  /// session time for the watchdog; without it, the newest sample's time.
  bool poll(DecoderOutput& out, std::optional<double> now = std::nullopt) noexcept;

  /// The streams have ended (offline decoding): every sEMG sample still
  /// waiting for the IMUs is decided now, as align_session does for the end
  /// of a recording; the windows that complete become outputs.
  void flush() noexcept;

  /// A new session with the same model and options: every stream, filter,
  /// network state, debounce, pose and command starts again; the statistics
  /// are zeroed. No file is read.
  void reset() noexcept;

  /// The robot's measured pose, when there is feedback: the next command is
  /// p_R(t) + delta_p instead of the previous command + delta_p.
  void set_robot_pose(const Eigen::Vector3d& position, const Quatd& orientation) noexcept;

  /// Counts since construction or reset().
  const DecoderStats& stats() const noexcept;
  /// The options it runs with, as given (the output queue it holds may be
  /// larger: see DecoderOptions::output_queue).
  const DecoderOptions& options() const noexcept;
  /// The model file's `__metadata__.midhmi`.
  const models::ModelMetadata& metadata() const noexcept;
  /// The gesture classes, in the networks' order: DecoderOutput::gesture
  /// and DecoderOutput::predicted index them.
  const std::vector<std::string>& class_names() const noexcept;
  /// sEMG channels each push_emg() must give.
  int emg_channels() const noexcept;
  /// The model's sEMG rate, Hz: pushes are expected at it.
  double emg_rate_hz() const noexcept;
  /// sEMG samples per window and between windows.
  int window_length() const noexcept;
  /// sEMG samples between windows (windows overlap by window_length() - window_step()).
  int window_step() const noexcept;
  /// window_step() in seconds at emg_rate_hz().
  double window_step_s() const noexcept;
  /// The RMS of each sEMG channel over the newest window the networks read
  /// (after the causal filters, in the stream's units), for monitoring the
  /// electrodes' contact: `rms` holds emg_channels() values (fewer are
  /// filled as far as they go). Zero before the first window.
  void window_rms(std::span<float> rms) const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace midhmi
