#include "midhmi/pose/label_detector.hpp"

namespace midhmi {

bool LabelDetector::is_stationary(const ImuHistory& recent) noexcept { return recent.from_back(0).stationary_label == 1; }

}  // namespace midhmi
