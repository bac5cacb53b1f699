#pragma once
// How well a decoding agrees with a recording's ground truth
// (`midhmi decode --metrics`, the demo, `midhmi eval-online`): gesture
// accuracy before and after the debounce, transition delays, online grasp
// success, the grasp force (MCF-Net's estimate and the grip command the
// robot gets), the hand pose and the position target against motion
// capture, and how smooth the commands are while a grasp is held. Whatever
// the session can be scored on is scored: a session without a hand pose
// has gesture and force figures and no pose ones.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "midhmi/decoder.hpp"
#include "midhmi/io/recording.hpp"

namespace midhmi::eval {

/// What is kept of each output to score it.
struct DecodedWindow {
  double t = 0;
  long window = -1;
  bool valid = false;
  bool gesture_valid = false;  ///< the networks ran on this window
  int predicted = -1, gesture = 0;
  double force_estimate = 0, grip_force = 0;
  bool has_pose = true, pose_valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the hand's, world
  Quatd orientation;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();    ///< the position command p_Rc, world
  static DecodedWindow of(const DecoderOutput& o);
};

struct ForceFit {
  long windows = 0;
  double r2 = 0, rmse = 0;
};

/// One grasp gesture's online success: grasps it was asked for, and those
/// the debounced output caught within the onset time and held to release.
struct GraspOutcome {
  int attempts = 0, successes = 0;
};

struct DecodeMetrics {
  long windows = 0, valid_windows = 0;
  long gesture_windows = 0;   ///< windows the networks ran on (gesture_valid)
  long labelled_windows = 0;  ///< of those, with a label at their centre: what CA is over
  double ca_raw = 0;        ///< arg-max of each window against the label at its centre
  double ca_debounced = 0;  ///< the debounced gesture against the same labels
  int transitions = 0, missed_transitions = 0;
  double mean_delay_s = 0, median_delay_s = 0;  ///< label onset to the debounced gesture's change
  /// Per grasp, over its labelled windows that the decoder also decided as
  /// that grasp (where MCF-Net's estimate exists): the estimate and the
  /// grip command against the force sensor, on the same windows.
  std::map<std::string, ForceFit> force, grip;
  ForceFit force_all, grip_all;  ///< the same, all grasps pooled
  /// The grip command against the sensor over every labelled window that
  /// has a force value, rest and misclassified windows included: what the
  /// robot's hand actually got.
  ForceFit grip_session;
  long pose_samples = 0;
  double position_rmse_m = 0;        ///< displacement from the start against motion capture's
  double position_drift_m_per_min = 0;
  double target_rmse_m = 0;          ///< the position command's displacement against motion capture's
  double target_drift_m_per_min = 0;
  double orientation_error_deg = 0;  ///< mean angle between W_q_H and motion capture's
  double orientation_p95_deg = 0;
  /// While grasps are held (from onset + grasp_onset_s to the release, the
  /// decoder on that grasp): grip command changes (steps of more than
  /// 0.01 N) per second, and the RMS jerk of the grip command (N/s^3) and
  /// of the position command (m/s^3), by third differences over windows.
  double held_s = 0, grip_changes_per_s = 0, grip_jerk_rms = 0, target_jerk_rms = 0;
  std::map<std::string, GraspOutcome> grasp_success;  ///< per grasp gesture (rest is not a grasp)
  double grasp_onset_s = 1.0;
  std::vector<std::vector<long>> confusion;  ///< true x debounced, over labelled valid windows
  std::vector<std::string> classes;
  nlohmann::json to_json() const;
};

/// The JSON object: LibEMG's metric names (CA, R2, RMSE_N, confusion_matrix,
/// as the training metrics), with the earlier lowercase keys (ca_raw,
/// ca_debounced, force.*.r2, confusion) kept as aliases for this release.
/// `window_length_s` is the model's window (for the centre of each window).
/// Classes are matched to the recording's label names by name. A grasp
/// succeeds when the debounced gesture turns to it within `grasp_onset_s`
/// of the labelled onset and stays until the labelled release (0.2 s early
/// is allowed).
DecodeMetrics decode_metrics(const io::Recording& truth, const std::vector<DecodedWindow>& decoded,
                             const std::vector<std::string>& classes, double window_length_s, double grasp_onset_s = 1.0);

}  // namespace midhmi::eval
