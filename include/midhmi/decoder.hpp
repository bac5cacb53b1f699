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
// Per window: ADF-Net's gesture probabilities and arg-max, the debounced
// gesture, MCF-Net's force for the current grasp (its LSTM reset at each
// transition; latched or continuous), the hand pose (Soft-ZUPT or the
// ZUPT-EKF at the IMU rate), and the command p_Rc(t+1) = p_R(t) + delta_p_H(t),
// W_q_Rc(t+1) = W_q_H(t). Bad samples are rejected and counted; a silent
// stream makes the outputs invalid and the command hold position and grip.
//
// Offline decoding (`midhmi decode`) pushes a recording's samples through
// this same class, so it computes exactly what a live run would.
// Real time: after warm-up, push_* and poll allocate nothing.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "midhmi/decoder/clock_map.hpp"
#include "midhmi/decoder/debouncer.hpp"
#include "midhmi/decoder/force_policy.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/pose/pose_factory.hpp"

namespace midhmi {

struct DecoderOptions {
  int debounce_windows = 3;                       ///< the paper's 3 consecutive windows
  decoder::ForcePolicy force_policy = decoder::ForcePolicy::latch;
  int latch_windows = 3;                          ///< windows averaged before the force is held
  double watchdog_s = 0.1;                        ///< a needed stream silent longer than this: hold
  double max_gap_s = 0.05;                        ///< longer gaps invalidate the samples they cover
  double max_speed_m_s = 1.0;                     ///< per-step translation limit of the command
  /// Pose: the detector "auto" uses the model's stationarity MLP when it has
  /// one, SHOE otherwise; the estimator is Soft-ZUPT (the paper's) or "ekf".
  std::string pose_detector = "auto";
  std::string pose_estimator = "soft-zupt";
  double imu_rate_hz = 400.0;                     ///< nominal hand IMU rate (for the detectors' windows)
  /// world_q_imuworld of this session (`midhmi calibrate`), in place of the
  /// model file's: the IMUs' world moves with every set-up, the networks do not.
  std::optional<Quatd> q_offset;
  GravityMode hand_gravity = GravityMode::included;
  /// Attitude from the hand IMU's own quaternion (when pushed) or the attitude filter.
  AttitudeSource hand_attitude = AttitudeSource::imu_quaternion;
  // Sample limits: beyond them a sample is rejected (never propagated).
  double max_abs_emg = 1e5;          ///< in the recording's units (uV)
  double max_acc_m_s2 = 200.0;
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
std::string describe_flags(std::uint32_t flags);

struct DecoderOutput {
  double t = 0;                    ///< session time of the window's last sEMG sample (or of the hold)
  long window = -1;                ///< window index since the start (-1 for a hold without a window)
  bool valid = false;
  std::uint32_t flags = 0;
  Eigen::VectorXf probabilities;   ///< softmax of ADF-Net's logits, one per class
  int predicted = -1;              ///< arg-max of this window
  int gesture = 0;                 ///< after the debounce
  const std::string* gesture_name = nullptr;
  double force_estimate = 0;       ///< MCF-Net's estimate this window (N)
  double grip_force = 0;           ///< the force command after the policy (N)
  bool pose_valid = false;
  Eigen::Vector3d hand_position = Eigen::Vector3d::Zero();  ///< p_hat(t), world
  Quatd hand_orientation;                                   ///< W_q_H(t)
  Eigen::Vector3d delta_p = Eigen::Vector3d::Zero();        ///< hand translation since the last output
  Eigen::Vector3d robot_position = Eigen::Vector3d::Zero(); ///< p_Rc(t+1)
  Quatd robot_orientation;                                  ///< W_q_Rc(t+1)
};

struct DecoderStats {
  long emg_samples = 0, hand_samples = 0, forearm_samples = 0;
  long rejected_emg = 0, rejected_hand = 0, rejected_forearm = 0;  ///< non-finite, out of range, out of order
  long windows = 0, invalid_windows = 0, holds = 0, dropped_outputs = 0;
  long gaps = 0;
};

class Decoder {
 public:
  Decoder(models::Model<float> model, const DecoderOptions& options = {});
  static Decoder from_file(const std::filesystem::path& model, const DecoderOptions& options = {});
  ~Decoder();
  Decoder(Decoder&&) noexcept;
  Decoder& operator=(Decoder&&) noexcept;

  /// One sEMG sample of every channel (the model's channel count), raw units.
  void push_emg(double t, std::span<const float> channels) noexcept;
  /// One hand IMU sample: body-frame acceleration (as options.hand_gravity
  /// says), angular rate, and the on-board orientation when there is one.
  void push_hand_imu(double t, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro, const Quatd* quat = nullptr) noexcept;
  /// One forearm IMU orientation (imuworld frame, like the hand's).
  void push_forearm_imu(double t, const Quatd& quat) noexcept;

  /// The next output, if a window step (or a hold) is due. `now` is the
  /// session time for the watchdog; without it, the newest sample's time.
  bool poll(DecoderOutput& out, std::optional<double> now = std::nullopt) noexcept;

  /// The streams have ended (offline decoding): every sEMG sample still
  /// waiting for the IMUs is decided now, as align_session does for the end
  /// of a recording; the windows that complete become outputs.
  void flush() noexcept;

  /// The robot's measured pose, when there is feedback: the next command is
  /// p_R(t) + delta_p instead of the previous command + delta_p.
  void set_robot_pose(const Eigen::Vector3d& position, const Quatd& orientation) noexcept;

  const DecoderStats& stats() const noexcept;
  const models::ModelMetadata& metadata() const noexcept;
  const std::vector<std::string>& class_names() const noexcept;
  int emg_channels() const noexcept;
  double window_step_s() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace midhmi
