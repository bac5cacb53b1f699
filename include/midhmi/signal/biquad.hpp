#pragma once
// Second-order IIR sections (biquads) and cascades of them, the form every
// causal filter of midhmi runs in: stable to round-off, sample by sample,
// per channel, with explicit state so that offline and online filtering are
// the same computation.
//
//   y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2]   (a0 = 1)
//
// Direct form II transposed.
#include <Eigen/Core>
#include <complex>
#include <vector>

namespace midhmi::signal {

/// One second-order section, a0 = 1 (the difference equation at the top of this file).
struct Biquad {
  /// The section's coefficients.
  ///@{
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  ///@}

  /// The frequency response at f_hz for sampling rate fs_hz.
  std::complex<double> response(double f_hz, double fs_hz) const noexcept {
    const std::complex<double> z1 = std::polar(1.0, -2.0 * 3.14159265358979323846 * f_hz / fs_hz);  // z^-1
    return (b0 + b1 * z1 + b2 * z1 * z1) / (1.0 + a1 * z1 + a2 * z1 * z1);
  }
};

/// A cascade of biquads.
struct Sos {
  /// Applied in order.
  std::vector<Biquad> sections;
  /// The cascade's frequency response at f_hz for sampling rate fs_hz.
  std::complex<double> response(double f_hz, double fs_hz) const noexcept {
    std::complex<double> h = 1.0;
    for (const auto& s : sections) h *= s.response(f_hz, fs_hz);
    return h;
  }
  /// |response|, linear.
  double gain(double f_hz, double fs_hz) const noexcept { return std::abs(response(f_hz, fs_hz)); }
};

/// A cascade applied to C channels at once, one sample vector per call.
template <class T = double>
class SosFilter {
 public:
  SosFilter() = default;
  /// Zero state for `channels` channels.
  SosFilter(Sos sos, int channels)
      : sos_(std::move(sos)), s1_(Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>::Zero(channels, sos_.sections.size())),
        s2_(s1_) {}

  /// Channels filtered per call.
  int channels() const noexcept { return int(s1_.rows()); }
  /// The cascade, as constructed.
  const Sos& sos() const noexcept { return sos_; }
  /// Zeroes the state: a new stream.
  void reset() noexcept {
    s1_.setZero();
    s2_.setZero();
  }

  /// Starts every channel in the steady state of a constant input equal
  /// to `x` (scipy.signal.sosfilt_zi times the first sample): a constant
  /// then passes with the cascade's DC gain from the first sample on, so
  /// an electrode's DC offset at the start of a session makes no ring. Call
  /// it with the first sample, before process().
  template <class Derived>
  void start_steady(const Eigen::MatrixBase<Derived>& x) noexcept {
    for (Eigen::Index c = 0; c < x.size(); ++c) {
      double u = double(x[c]);  // the section's constant input
      for (std::size_t k = 0; k < sos_.sections.size(); ++k) {
        const Biquad& q = sos_.sections[k];
        const double den = 1.0 + q.a1 + q.a2;
        if (den == 0.0) {  // a pole at z = 1 has no steady state: this section starts at rest
          s1_(c, Eigen::Index(k)) = s2_(c, Eigen::Index(k)) = T(0);
          continue;
        }
        const double y = (q.b0 + q.b1 + q.b2) / den * u;
        // Direct form II transposed held at u: out = b0 u + s1 = y, the states unchanged.
        s2_(c, Eigen::Index(k)) = T(q.b2 * u - q.a2 * y);
        s1_(c, Eigen::Index(k)) = T((q.b1 + q.b2) * u - (q.a1 + q.a2) * y);
        u = y;
      }
    }
  }

  /// Filters one sample of every channel in place.
  template <class Derived>
  void process(Eigen::MatrixBase<Derived>& x) noexcept {
    for (std::size_t k = 0; k < sos_.sections.size(); ++k) {
      const Biquad& q = sos_.sections[k];
      for (Eigen::Index c = 0; c < x.size(); ++c) {
        const T in = x[c];
        const T out = T(q.b0) * in + s1_(c, k);
        s1_(c, k) = T(q.b1) * in - T(q.a1) * out + s2_(c, k);
        s2_(c, k) = T(q.b2) * in - T(q.a2) * out;
        x[c] = out;
      }
    }
  }

 private:
  Sos sos_;
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> s1_, s2_;
};

}  // namespace midhmi::signal
