#pragma once
// How the Decoder turns each window's gesture probabilities into the
// gesture it commands (docs/decoder.md, "Gesture"):
//  - debounce (the paper's): the window's arg-max, debounced by counts of
//    consecutive windows (decoder/debouncer.hpp);
//  - evidence: whether the hand grasps at all is debounced the same way,
//    and which grasp it holds is the one with the most evidence since the
//    grasp began, every window's log-probability summed
//    (decoder/grasp_evidence.hpp).
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"

namespace midhmi::decoder {

/// The gesture decision rule of a Decoder.
enum class GesturePolicy { debounce, evidence };

/// "debounce", "evidence".
inline std::string_view to_string(GesturePolicy p) noexcept {
  switch (p) {
    case GesturePolicy::debounce: return "debounce";
    case GesturePolicy::evidence: return "evidence";
  }
  return "?";
}

/// ConfigError naming the text and the choices.
inline GesturePolicy parse_gesture_policy(std::string_view s) {
  for (GesturePolicy p : {GesturePolicy::debounce, GesturePolicy::evidence})
    if (s == to_string(p)) return p;
  throw ConfigError("unknown gesture policy '" + std::string(s) + "' (expected debounce or evidence)");
}

}  // namespace midhmi::decoder
