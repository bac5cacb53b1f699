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

/// Soft-ZUPT position integration (the paper's Algorithm 1): velocity damped by a stationarity-driven alpha.
class SoftZupt final : public PositionEstimator {
 public:
  /// The recursion's constants (defaults are the paper's).
  struct Params {
    double delta = 0.05;  ///< per stationary sample, how much alpha rises
    double gamma = 0.1;  ///< per moving sample, how much alpha falls
    double beta = 0.6;  ///< damping of the velocity at alpha = 1 (0: naive integration)
    double alpha0 = 0.4;  ///< alpha at start and after a gap
    double max_gap_s = 0.1;  ///< s: longer steps are not integrated (see gaps())
  };

  SoftZupt() : SoftZupt(Params{}) {}
  /// Parameters as given (the paper's ranges: 0 <= delta, gamma, beta, alpha0 <= 1).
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
  const Params& params() const noexcept { return p_; }  ///< as constructed

 private:
  Params p_;
  InertialState s_;
  long gaps_ = 0;
};

}  // namespace midhmi
