#include "midhmi/pose/soft_zupt.hpp"

#include <algorithm>

namespace midhmi {

SoftZupt::SoftZupt(const Params& p) : p_(p) { reset(); }

SoftZupt SoftZupt::naive() { return SoftZupt(Params{0.05, 0.1, 0.0, 0.0, 0.1}); }

void SoftZupt::reset() noexcept {
  s_ = InertialState{};
  s_.alpha = p_.alpha0;
  s_.stationary = false;
  gaps_ = 0;
}

const InertialState& SoftZupt::step(double dt, const Eigen::Vector3d& a_nav, bool stationary) noexcept {
  if (!(dt > 0.0)) return s_;
  if (dt > p_.max_gap_s) {
    s_.nav_v_body.setZero();
    s_.alpha = p_.alpha0;
    s_.stationary = stationary;
    ++gaps_;
    return s_;
  }
  const double s = stationary ? 1.0 : 0.0;
  s_.alpha = std::clamp(s_.alpha + p_.delta * s - p_.gamma * (1.0 - s), 0.0, 1.0);
  s_.nav_v_body = (1.0 - p_.beta * s_.alpha) * (s_.nav_v_body + dt * a_nav);
  s_.nav_p_body += dt * s_.nav_v_body;
  s_.stationary = stationary;
  return s_;
}

const InertialState& SoftZupt::update(const InertialInput& in) noexcept {
  s_.t = in.t;
  s_.nav_q_body = in.nav_q_body;
  return step(in.dt, in.linear_acc_nav, in.stationary);
}

}  // namespace midhmi
