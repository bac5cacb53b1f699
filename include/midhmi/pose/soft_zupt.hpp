#pragma once
// Soft-ZUPT position integration (SZPR), the paper's Algorithm 1, exactly:
//
//   alpha(t) = clip(alpha(t-1) + delta s(t) - gamma (1 - s(t)), 0, 1)
//   v(t)     = (1 - beta alpha(t)) (v(t-1) + dt a(t))
//   p(t)     = p(t-1) + dt v(t)
//
// a(t) is the world (nav) frame linear acceleration, gravity removed; s(t)
// the stationarity decision (1 = stationary). While the hand rests, alpha
// rises by delta per sample and damps the velocity towards zero; while it
// moves, alpha falls by gamma per sample and the integration runs free.
// Defaults are the paper's: delta 0.05, gamma 0.1, beta 0.6, alpha(t0) 0.4,
// s(t0) 0, v = p = 0.
//
// dt comes from the timestamps. A step with dt <= 0 is ignored (the state
// is unchanged). A gap, dt > max_gap_s, cannot be integrated honestly: the
// velocity is set to zero, alpha to alpha0, the position is held, and the
// gap is counted (gaps()).
//
// With beta = 0 the same code is naive double integration (no ZUPT).
#include "midhmi/pose/position_estimator.hpp"

namespace midhmi {

class SoftZupt final : public PositionEstimator {
 public:
  struct Params {
    double delta = 0.05;
    double gamma = 0.1;
    double beta = 0.6;
    double alpha0 = 0.4;
    double max_gap_s = 0.1;
  };

  SoftZupt() : SoftZupt(Params{}) {}
  explicit SoftZupt(const Params& p);

  /// Naive integration: the same recursion with beta = 0.
  static SoftZupt naive();

  void reset() noexcept override;

  /// Algorithm 1, one step.
  const InertialState& step(double dt, const Eigen::Vector3d& a_nav, bool stationary) noexcept;

  const InertialState& update(const InertialInput& in) noexcept override;

  const InertialState& state() const noexcept override { return s_; }
  long gaps() const noexcept override { return gaps_; }
  std::string_view name() const noexcept override { return p_.beta == 0.0 ? "naive" : "soft-zupt"; }
  const Params& params() const noexcept { return p_; }

 private:
  Params p_;
  InertialState s_;
  long gaps_ = 0;
};

}  // namespace midhmi
