#pragma once
// Mapping a device's timestamps onto the session (host) clock, online, as
// Lab Streaming Layer does: an offset and a drift estimated from pairs of
// (device time, host receive time). Transport delay only ever adds to the
// receive time, so the estimate follows the lower envelope of
// host - device: an exponentially weighted least-squares line fitted to
// the pairs that are not later than the current line by more than
// `jitter_s` (the others are delayed packets). Its slope stays within
// `max_drift` of 1: quartz clocks agree to a few hundred ppm, so a steeper
// or flatter line is a burst of delayed arrivals (a sender or a receiver
// descheduled on a loaded machine), which would otherwise squeeze the
// session's time and reject every later, timely pair as delayed.
#include <algorithm>
#include <cmath>

namespace midhmi::online {

/// Device time to session time: offset and drift fitted online to the lower envelope of host - device.
class ClockMap {
 public:
  /// How fast the fit forgets and what counts as a delayed packet.
  struct Params {
    double time_constant_s = 30.0;  ///< how fast old pairs are forgotten
    double jitter_s = 0.005;        ///< pairs later than the line by more are delay outliers
    double max_drift = 1e-3;        ///< s/s: the most the fitted rate may differ from 1
  };

  ClockMap() : ClockMap(Params{}) {}
  /// Parameters as given (time_constant_s > 0).
  explicit ClockMap(const Params& p) noexcept : p_(p) {}

  /// One observation: a sample with device time d was received at host time h.
  void observe(double device_s, double host_s) noexcept {
    if (n_ == 0) {
      d0_ = device_s;
      h0_ = host_s;
    }
    const double x = device_s - d0_, y = host_s - h0_;
    if (n_ > 2 && y - predict_rel(x) > p_.jitter_s) {  // delayed: it says nothing about the clock
      ++outliers_;
      return;
    }
    const double w = n_ ? std::exp(-std::max(0.0, x - last_x_) / p_.time_constant_s) : 0.0;
    sw_ = w * sw_ + 1;
    sx_ = w * sx_ + x;
    sy_ = w * sy_ + y;
    sxx_ = w * sxx_ + x * x;
    sxy_ = w * sxy_ + x * y;
    last_x_ = x;
    ++n_;
    const double det = sw_ * sxx_ - sx_ * sx_;
    if (n_ >= 2 && det > 1e-12 * sw_ * sw_) {
      slope_ = std::clamp((sw_ * sxy_ - sx_ * sy_) / det, 1.0 - p_.max_drift, 1.0 + p_.max_drift);
      offset_ = (sy_ - slope_ * sx_) / sw_;  // the least-squares offset for that slope
    } else {
      slope_ = 1.0;
      offset_ = (sy_ - sx_) / sw_;
    }
  }

  /// The session time of a device time (identity before any observation).
  double to_session(double device_s) const noexcept { return n_ ? h0_ + predict_rel(device_s - d0_) : device_s; }
  /// s/s: the device clock's rate error (0 for a perfect clock).
  double drift() const noexcept { return slope_ - 1.0; }
  /// Pairs accepted into the fit.
  long observations() const noexcept { return n_; }
  /// Pairs rejected as delayed (later than the line by more than jitter_s).
  long outliers() const noexcept { return outliers_; }

 private:
  double predict_rel(double x) const noexcept { return offset_ + slope_ * x; }

  Params p_;
  long n_ = 0, outliers_ = 0;
  double d0_ = 0, h0_ = 0, last_x_ = 0;
  double sw_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, sxy_ = 0;
  double slope_ = 1.0, offset_ = 0.0;
};

}  // namespace midhmi::online
