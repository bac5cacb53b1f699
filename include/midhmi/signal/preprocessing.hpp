#pragma once
// The sEMG preprocessing of a model file (`__metadata__.midhmi.preprocessing`):
// causal filters applied to raw sEMG, in order, before the network's
// normalisation; the same object filters training data and the live stream,
// sample by sample, so that both see identical inputs.
//
//   {"rate_hz": 2000,
//    "filters": [{"type": "bandpass", "order": 4, "low_hz": 20, "high_hz": 450},
//                {"type": "notch", "freq_hz": 50, "q": 30}]}
//
// Types: bandpass (order, low_hz, high_hz), highpass / lowpass (order,
// cutoff_hz), notch (freq_hz, q). `{}` or no key: no filtering.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "midhmi/signal/biquad.hpp"

namespace midhmi::signal {

/// One causal filter of the preprocessing chain, as a model file writes it.
struct FilterSpec {
  std::string type;        ///< bandpass | highpass | lowpass | notch
  /// Butterworth order (bandpass, highpass, lowpass).
  int order = 4;
  /// Bandpass edges, Hz.
  ///@{
  double low_hz = 20.0, high_hz = 450.0;
  ///@}
  double cutoff_hz = 20.0;                ///< highpass / lowpass
  /// Notch centre frequency (Hz) and quality factor.
  ///@{
  double freq_hz = 50.0, q = 30.0;
  ///@}
};

/// The sEMG preprocessing of a model file: causal filters in order, designed for one sampling rate.
class Preprocessing {
 public:
  Preprocessing() = default;
  /// Designs every filter for `rate_hz`; ConfigError naming the filter and what is wrong.
  Preprocessing(double rate_hz, std::vector<FilterSpec> filters);

  /// The paper's chain at `rate_hz`: 4th-order Butterworth band-pass
  /// 20-450 Hz, then a notch at `mains_hz` (50 or 60; 0 for none), Q 30.
  static Preprocessing standard(double rate_hz, double mains_hz = 50.0);

  /// ConfigError naming the filter and the field.
  static Preprocessing from_json(const nlohmann::json& j);
  /// The `preprocessing` JSON of a model file.
  nlohmann::json to_json() const;

  /// No filter: raw sEMG.
  bool empty() const noexcept { return filters_.empty(); }
  /// Hz the filters are designed for.
  double rate_hz() const noexcept { return rate_hz_; }
  /// In order.
  const std::vector<FilterSpec>& filters() const noexcept { return filters_; }
  /// The whole chain as one cascade.
  const Sos& sos() const noexcept { return sos_; }
  /// A fresh (zero-state) filter for `channels` channels; start it with
  /// start_steady(first sample) as align_session and the Decoder do.
  SosFilter<double> make_filter(int channels) const { return SosFilter<double>(sos_, channels); }
  /// Samples until the chain's impulse response has decayed below
  /// `tolerance` of its peak for good: how long the filters take to settle
  /// from their start (0 without filters). The normalisation statistics
  /// leave these samples of each session out.
  int settling_samples(double tolerance = 1e-3) const;

 private:
  double rate_hz_ = 0.0;
  std::vector<FilterSpec> filters_;
  Sos sos_;
};

}  // namespace midhmi::signal
