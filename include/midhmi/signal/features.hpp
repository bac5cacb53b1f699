#pragma once
// Classical time-domain sEMG features of one window, per channel, with
// LibEMG's names. A window is C x T, as everywhere in midhmi: column t holds
// every channel at time t (Eigen's column-major MatrixX<T>, or any block of
// one). Each feature maps a window to C values, one per channel (row):
//
//   MAV = 1/T sum_i |x_i|                          mean absolute value
//   RMS = sqrt(1/T sum_i x_i^2)                    root mean square
//   WL  = sum_{i=1}^{T-1} |x_i - x_{i-1}|          waveform length
//   ZC  = #{i : x_i x_{i+1} < 0  and  |x_i - x_{i+1}| >= zc_threshold}
//   SSC = #{i in 1..T-2 : (x_i - x_{i-1}) (x_i - x_{i+1}) >= ssc_threshold}
//   VAR = 1/(T-1) sum_i (x_i - mean(x))^2          sample variance
//
// Thresholds are in the signal's own units: microvolts for midhmi's sEMG,
// the MYO armband's raw units for that data set. ZC's threshold bounds a
// difference of samples (signal units); SSC's bounds a product of two
// differences, so it is in squared signal units (uV^2). Neither has a
// default: a threshold only means something against the recording's noise.
// A zero threshold on ZC counts every strict sign change; on SSC it also
// counts every sample of a flat stretch (the product is 0 >= 0), which is
// why SSC wants a small positive threshold on real data.
//
// A sample that is exactly 0 has no sign: ZC counts strict sign changes
// between neighbouring samples only (+ to -, - to +), as Hudgins did.
//
// Feature vectors are feature-major: all channels of the first feature,
// then all channels of the next, in the order the features were given;
// names are "<FEATURE>_ch<c>" with c the 0-based channel (row) index.
// For the Hudgins set on C channels:
//   [MAV_ch0 .. MAV_ch{C-1}, ZC_ch0 .. ZC_ch{C-1}, SSC_ch0 .., WL_ch0 ..].
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::signal {

/// One time-domain feature, named as in LibEMG ("MAV", "RMS", ...).
enum class Feature { mav, rms, wl, zc, ssc, var };

/// "MAV", "RMS", "WL", "ZC", "SSC", "VAR".
std::string_view feature_name(Feature f) noexcept;
/// The inverse of feature_name; ConfigError listing the known names.
Feature feature_from_name(std::string_view name);

/// A named feature group: "HTD" (Hudgins' time-domain set, in this order:
/// MAV, ZC, SSC, WL), or any single feature's name. ConfigError otherwise.
std::vector<Feature> feature_group(std::string_view name);

/// The thresholds of ZC and SSC, always given explicitly (see above).
struct FeatureThresholds {
  /// Both thresholds in the signal's units (there is no default: it depends on the amplifier).
  FeatureThresholds(double zc_threshold, double ssc_threshold) : zc(zc_threshold), ssc(ssc_threshold) {}
  double zc;   ///< signal units (uV for midhmi sEMG)
  double ssc;  ///< squared signal units (uV^2 for midhmi sEMG)
};

namespace detail {

/// InputError unless the window has a channel, min_samples samples and only
/// finite values; the message names the feature, channel and sample.
template <class Derived>
void check_window(const Eigen::MatrixBase<Derived>& w, Eigen::Index min_samples, std::string_view feature) {
  if (w.rows() < 1 || w.cols() < min_samples)
    throw InputError(std::string(feature) + ": window of " + std::to_string(w.rows()) + " channels x " +
                     std::to_string(w.cols()) + " samples; needs at least 1 channel and " +
                     std::to_string(min_samples) + " samples");
  for (Eigen::Index t = 0; t < w.cols(); ++t)
    for (Eigen::Index c = 0; c < w.rows(); ++c)
      if (!std::isfinite(double(w(c, t))))
        throw InputError(std::string(feature) + ": non-finite value at channel " + std::to_string(c) + ", sample " +
                         std::to_string(t));
}

inline void check_threshold(double threshold, std::string_view feature) {
  if (!std::isfinite(threshold) || threshold < 0.0)
    throw ConfigError(std::string(feature) + ": threshold must be finite and >= 0, got " + std::to_string(threshold));
}

}  // namespace detail

/// Mean absolute value per channel.
template <class Derived>
Eigen::VectorXd mav(const Eigen::MatrixBase<Derived>& window) {
  detail::check_window(window, 1, "MAV");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(window.rows());
  for (Eigen::Index t = 0; t < window.cols(); ++t)
    for (Eigen::Index c = 0; c < window.rows(); ++c) out[c] += std::abs(double(window(c, t)));
  return out / double(window.cols());
}

/// Root mean square per channel.
template <class Derived>
Eigen::VectorXd rms(const Eigen::MatrixBase<Derived>& window) {
  detail::check_window(window, 1, "RMS");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(window.rows());
  for (Eigen::Index t = 0; t < window.cols(); ++t)
    for (Eigen::Index c = 0; c < window.rows(); ++c) {
      const double x = double(window(c, t));
      out[c] += x * x;
    }
  return (out / double(window.cols())).cwiseSqrt();
}

/// Waveform length (cumulative absolute first difference) per channel.
template <class Derived>
Eigen::VectorXd wl(const Eigen::MatrixBase<Derived>& window) {
  detail::check_window(window, 1, "WL");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(window.rows());
  for (Eigen::Index t = 1; t < window.cols(); ++t)
    for (Eigen::Index c = 0; c < window.rows(); ++c) out[c] += std::abs(double(window(c, t)) - double(window(c, t - 1)));
  return out;
}

/// Zero crossings per channel: strict sign changes between neighbours whose
/// step |x_i - x_{i+1}| is at least `threshold` (signal units).
template <class Derived>
Eigen::VectorXd zc(const Eigen::MatrixBase<Derived>& window, double threshold) {
  detail::check_threshold(threshold, "ZC");
  detail::check_window(window, 1, "ZC");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(window.rows());
  for (Eigen::Index t = 0; t + 1 < window.cols(); ++t)
    for (Eigen::Index c = 0; c < window.rows(); ++c) {
      const double a = double(window(c, t)), b = double(window(c, t + 1));
      // Signs, not the product a * b, which underflows for tiny values.
      const bool crosses = (a > 0.0 && b < 0.0) || (a < 0.0 && b > 0.0);
      if (crosses && std::abs(a - b) >= threshold) out[c] += 1.0;
    }
  return out;
}

/// Slope sign changes per channel: interior samples with
/// (x_i - x_{i-1}) (x_i - x_{i+1}) >= `threshold` (squared signal units).
template <class Derived>
Eigen::VectorXd ssc(const Eigen::MatrixBase<Derived>& window, double threshold) {
  detail::check_threshold(threshold, "SSC");
  detail::check_window(window, 1, "SSC");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(window.rows());
  for (Eigen::Index t = 1; t + 1 < window.cols(); ++t)
    for (Eigen::Index c = 0; c < window.rows(); ++c) {
      const double x = double(window(c, t));
      if ((x - double(window(c, t - 1))) * (x - double(window(c, t + 1))) >= threshold) out[c] += 1.0;
    }
  return out;
}

/// Sample variance per channel, about the window's own mean (divisor T - 1);
/// needs T >= 2.
template <class Derived>
Eigen::VectorXd var(const Eigen::MatrixBase<Derived>& window) {
  detail::check_window(window, 2, "VAR");
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(window.rows());
  for (Eigen::Index t = 0; t < window.cols(); ++t)
    for (Eigen::Index c = 0; c < window.rows(); ++c) mean[c] += double(window(c, t));
  mean /= double(window.cols());
  Eigen::VectorXd out = Eigen::VectorXd::Zero(window.rows());
  for (Eigen::Index t = 0; t < window.cols(); ++t)
    for (Eigen::Index c = 0; c < window.rows(); ++c) {
      const double d = double(window(c, t)) - mean[c];
      out[c] += d * d;
    }
  return out / double(window.cols() - 1);
}

/// One feature of a window, per channel.
template <class Derived>
Eigen::VectorXd feature(Feature f, const Eigen::MatrixBase<Derived>& window, const FeatureThresholds& thresholds) {
  switch (f) {
    case Feature::mav: return mav(window);
    case Feature::rms: return rms(window);
    case Feature::wl: return wl(window);
    case Feature::zc: return zc(window, thresholds.zc);
    case Feature::ssc: return ssc(window, thresholds.ssc);
    case Feature::var: return var(window);
  }
  throw ConfigError("unknown feature");
}

/// Turns windows into feature vectors for a fixed list of features (a
/// group), feature-major (see the top of this file).
class FeatureExtractor {
 public:
  /// ConfigError for an empty or repeated feature list or a bad threshold.
  FeatureExtractor(std::vector<Feature> features, FeatureThresholds thresholds);
  /// A named group (feature_group): FeatureExtractor("HTD", {zc, ssc}).
  FeatureExtractor(std::string_view group, FeatureThresholds thresholds)
      : FeatureExtractor(feature_group(group), thresholds) {}

  /// In feature-vector order.
  const std::vector<Feature>& features() const noexcept { return features_; }
  /// As constructed.
  const FeatureThresholds& thresholds() const noexcept { return thresholds_; }

  /// Length of the feature vector for windows of `channels` channels.
  Eigen::Index size(Eigen::Index channels) const noexcept { return Eigen::Index(features_.size()) * channels; }
  /// The name of every entry of the feature vector, in order: "MAV_ch0", ...
  std::vector<std::string> names(Eigen::Index channels) const;

  /// The feature vector of one C x T window (size(C) values).
  template <class Derived>
  Eigen::VectorXd extract(const Eigen::MatrixBase<Derived>& window) const {
    const Eigen::Index c = window.rows();
    Eigen::VectorXd out(size(c));
    for (std::size_t k = 0; k < features_.size(); ++k)
      out.segment(Eigen::Index(k) * c, c) = feature(features_[k], window, thresholds_);
    return out;
  }

  /// One row per window (n x size(C)), ready for Classifier::fit. Every
  /// window must have the same channel count (InputError naming the window).
  template <class Matrix>
  Eigen::MatrixXd extract_all(const std::vector<Matrix>& windows) const {
    if (windows.empty()) return Eigen::MatrixXd(0, 0);
    const Eigen::Index c = windows.front().rows();
    Eigen::MatrixXd out(Eigen::Index(windows.size()), size(c));
    for (std::size_t i = 0; i < windows.size(); ++i) {
      if (windows[i].rows() != c)
        throw InputError("window " + std::to_string(i) + " has " + std::to_string(windows[i].rows()) +
                         " channels; window 0 has " + std::to_string(c));
      out.row(Eigen::Index(i)) = extract(windows[i]).transpose();
    }
    return out;
  }

 private:
  std::vector<Feature> features_;
  FeatureThresholds thresholds_;
};

}  // namespace midhmi::signal
