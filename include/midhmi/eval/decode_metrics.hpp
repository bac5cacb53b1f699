#pragma once
// How well a decoding agrees with a recording's ground truth
// (`midhmi decode --metrics`, the demo): gesture accuracy before and after
// the debounce, transition delays, grasp force per gesture, and the hand
// pose against motion capture.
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
  int predicted = -1, gesture = 0;
  double force_estimate = 0, grip_force = 0;
  bool pose_valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Quatd orientation;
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
  long windows = 0, valid_windows = 0, labelled_windows = 0;
  double ca_raw = 0;        ///< arg-max of each valid window against the label at its centre
  double ca_debounced = 0;  ///< the debounced gesture against the same labels
  int transitions = 0, missed_transitions = 0;
  double mean_delay_s = 0, median_delay_s = 0;  ///< label onset to the debounced gesture's change
  std::map<std::string, ForceFit> force;         ///< per grasp: force estimate against the window's true force
  ForceFit force_all;
  long pose_samples = 0;
  double position_rmse_m = 0;        ///< displacement from the start against motion capture's
  double position_drift_m_per_min = 0;
  double orientation_error_deg = 0;  ///< mean angle between W_q_H and motion capture's
  double orientation_p95_deg = 0;
  std::map<std::string, GraspOutcome> grasp_success;  ///< per grasp gesture (rest is not a grasp)
  double grasp_onset_s = 1.0;
  std::vector<std::vector<long>> confusion;  ///< true x debounced, over labelled valid windows
  std::vector<std::string> classes;
  nlohmann::json to_json() const;
};

/// `window_length_s` is the model's window (for the centre of each window).
/// Classes are matched to the recording's label names by name. A grasp
/// succeeds when the debounced gesture turns to it within `grasp_onset_s`
/// of the labelled onset and stays until the labelled release (0.2 s early
/// is allowed).
DecodeMetrics decode_metrics(const io::Recording& truth, const std::vector<DecodedWindow>& decoded,
                             const std::vector<std::string>& classes, double window_length_s, double grasp_onset_s = 1.0);

}  // namespace midhmi::eval
