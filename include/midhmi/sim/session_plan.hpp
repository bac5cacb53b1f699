#pragma once
// The protocol of one simulated session, as in the paper: every grasp held
// for `grasp_s` seconds (15 s), with rest between them; while a grasp is
// held the arm reaches to new places and the wrist turns (pronation and
// supination, flexion and extension), with genuinely still holds in
// between. Everything here is ground truth.
#include <Eigen/Core>
#include <vector>

#include "midhmi/core/random.hpp"
#include "midhmi/geometry/quaternion.hpp"
#include "midhmi/sim/keyframes.hpp"

namespace midhmi::sim {

struct PlanOptions {
  double grasp_s = 15.0;         ///< each grasp, as the paper
  double rest_s = 3.0;           ///< rest before each grasp and at the end
  double ramp_s = 0.5;           ///< force rise and fall
  double segment_s = 2.5;        ///< during a grasp: one move (reach or wrist turn), then a still hold
  double move_s = 1.0;           ///< duration of each move within a segment
  double max_pronation_deg = 45.0, max_flexion_deg = 30.0, max_deviation_deg = 12.0;
  double reach_m = 0.25;         ///< reach targets within this distance of the home position
  int repetitions = 1;           ///< how many times each grasp appears
  bool free_wrist = true;        ///< false: the wrist stays neutral (the paper's fixed-wrist protocol)
};

/// Wrist angles, radians: pronation (+) / supination (-) about the forearm
/// axis x, flexion (+) / extension (-) about y, radial (+) / ulnar (-)
/// deviation about z.
struct WristAngles {
  double pronation = 0, flexion = 0, deviation = 0;
};

class SessionPlan {
 public:
  SessionPlan(const PlanOptions& options, int grasps, Rng& rng);

  double duration() const noexcept { return duration_; }
  /// Gesture index (0 rest, 1..grasps), and the intervals [onset, release).
  int gesture_at(double t) const noexcept;
  struct Trial {
    int gesture;
    double onset, release;
  };
  const std::vector<Trial>& trials() const noexcept { return trials_; }

  /// Force of the grasp as a fraction of its nominal force, 0 at rest.
  double force_fraction(double t) const;
  WristAngles wrist(double t) const;
  /// The wrist joint's position in the world (m) and the forearm's orientation.
  Eigen::Vector3d wrist_position(double t) const;
  Quatd world_q_forearm(double t) const;

 private:
  double duration_ = 0;
  std::vector<Trial> trials_;
  Keyframes force_{Eigen::VectorXd::Zero(1)};
  Keyframes wrist_{Eigen::VectorXd::Zero(3)};
  Keyframes arm_{Eigen::VectorXd::Zero(6)};  // wrist position (3), forearm rotation vector (3)
};

/// The forearm-to-hand rotation of the wrist angles: F_q_H = Rx(p) Ry(f) Rz(d).
Quatd forearm_q_hand(const WristAngles& w);

}  // namespace midhmi::sim
