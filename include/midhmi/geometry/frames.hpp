#pragma once
// The frame equations of MI-DHMI as named functions (docs/conventions.md).
// Frames: W world (motion capture), IMUworld (an IMU's own reference
// frame), H hand, F forearm, R robot.
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"
#include "midhmi/geometry/quaternion.hpp"

namespace midhmi {

/// W_q_H = q_offset * IMUworld_q_H, with q_offset = W_q_IMUworld: the
/// IMU's on-board orientation expressed in the world frame.
template <class T>
Quaternion<T> apply_offset(const Quaternion<T>& world_q_imuworld, const Quaternion<T>& imuworld_q_body) noexcept {
  return world_q_imuworld * imuworld_q_body;
}

/// A body-frame vector in the world frame: R(W_q_B) v_B. This is the
/// paper's Algorithm 1 form, R(q) a; its other form R^T(q) a maps the
/// other way (world to body) and is not used.
template <class T>
Eigen::Matrix<T, 3, 1> world_from_body(const Quaternion<T>& world_q_body,
                                       const Eigen::Matrix<T, 3, 1>& v_body) noexcept {
  return world_q_body * v_body;
}

/// How the hand-in-forearm (wrist) orientation is formed.
enum class WristForm {
  /// W_q_F(t)^-1 * W_q_H(t), re-referenced so that the neutral pose at t0
  /// is the identity. Forearm motion after t0 does not change it.
  relative,
  /// The paper's initialisation-based formula W_q_F(t0) * W_q_H(t0)^-1 *
  /// W_q_H(t). It uses the forearm only at t0, so forearm rotation after t0
  /// shows up as wrist rotation.
  paper,
};

/// "relative" or "paper", as model files and command lines write it.
inline std::string_view to_string(WristForm form) noexcept {
  return form == WristForm::relative ? "relative" : "paper";
}

/// ConfigError naming the text and the choices.
inline WristForm parse_wrist_form(std::string_view name) {
  if (name == "relative") return WristForm::relative;
  if (name == "paper") return WristForm::paper;
  throw ConfigError("unknown wrist form '" + std::string(name) + "' (expected 'relative' or 'paper')");
}

/// The paper's F_q_H(t) = W_q_F(t0) * W_q_H(t0)^-1 * W_q_H(t).
template <class T>
Quaternion<T> wrist_paper(const Quaternion<T>& world_q_forearm_t0, const Quaternion<T>& world_q_hand_t0,
                          const Quaternion<T>& world_q_hand_t) noexcept {
  return world_q_forearm_t0 * world_q_hand_t0.inverse() * world_q_hand_t;
}

/// The relative form: F_q_H(t) = (W_q_F(t)^-1 W_q_H(t)) (W_q_F(t0)^-1 W_q_H(t0))^-1.
/// The right factor redefines the hand frame so that it coincides with the
/// forearm frame in the neutral pose at t0 (the two IMUs are mounted
/// differently); the result is the identity at t0.
template <class T>
Quaternion<T> wrist_relative(const Quaternion<T>& world_q_forearm_t0, const Quaternion<T>& world_q_hand_t0,
                             const Quaternion<T>& world_q_forearm_t, const Quaternion<T>& world_q_hand_t) noexcept {
  const Quaternion<T> forearm_q_hand_t0 = world_q_forearm_t0.inverse() * world_q_hand_t0;
  const Quaternion<T> forearm_q_hand_t = world_q_forearm_t.inverse() * world_q_hand_t;
  return forearm_q_hand_t * forearm_q_hand_t0.inverse();
}

/// Stateful wrist orientation: holds the neutral pose taken at t0 and forms
/// the sign-canonical (w >= 0) wrist quaternion for every later sample, as
/// the networks take it.
template <class T>
class WristOrientation {
 public:
  /// The neutral pose is taken from the first call unless set_neutral() sets it.
  explicit WristOrientation(WristForm form = WristForm::relative) noexcept : form_(form) {}

  /// The neutral pose (t0) of both segments, world frame.
  void set_neutral(const Quaternion<T>& world_q_forearm_t0, const Quaternion<T>& world_q_hand_t0) noexcept {
    forearm_t0_ = world_q_forearm_t0;
    hand_t0_ = world_q_hand_t0;
    has_neutral_ = true;
  }
  /// The next call takes a new neutral pose.
  void reset() noexcept { has_neutral_ = false; }
  bool has_neutral() const noexcept { return has_neutral_; }  ///< a neutral pose has been set or taken
  WristForm form() const noexcept { return form_; }  ///< the formula used

  /// The wrist quaternion at t; the first call sets the neutral pose when
  /// none was set.
  Quaternion<T> operator()(const Quaternion<T>& world_q_forearm_t, const Quaternion<T>& world_q_hand_t) noexcept {
    if (!has_neutral_) set_neutral(world_q_forearm_t, world_q_hand_t);
    const Quaternion<T> q = form_ == WristForm::relative
                                ? wrist_relative(forearm_t0_, hand_t0_, world_q_forearm_t, world_q_hand_t)
                                : wrist_paper(forearm_t0_, hand_t0_, world_q_hand_t);
    return q.renormalized().canonical();
  }

 private:
  WristForm form_;
  bool has_neutral_ = false;
  Quaternion<T> forearm_t0_;
  Quaternion<T> hand_t0_;
};

}  // namespace midhmi
