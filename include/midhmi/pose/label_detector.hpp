#pragma once
// Stationarity from external labels carried by the samples (a recording's
// `stationary` column, motion-capture zero-velocity labels): stationary
// when the newest sample is labelled 1. Unlabelled samples count as moving.
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi {

class LabelDetector final : public StationarityDetector {
 public:
  std::size_t window_samples() const noexcept override { return 1; }
  std::string_view name() const noexcept override { return "labels"; }
  bool is_stationary(const ImuHistory& recent) noexcept override { return recent.from_back(0).stationary_label == 1; }
};

}  // namespace midhmi
