#pragma once
// Which gesture class is rest: one rule for the metrics and the training,
// so that a data set's own name for it (the Myo Armband Dataset's
// "Neutral") is rest everywhere. The decision policies take rest as class 0
// of every model file (docs/models.md); this names it.
#include <cctype>
#include <string_view>

namespace midhmi {

/// "Re", "rest" or "neutral", in any case.
inline bool is_rest_class(std::string_view name) noexcept {
  const auto equals = [&](std::string_view want) {
    if (name.size() != want.size()) return false;
    for (std::size_t i = 0; i < name.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(name[i])) != want[i]) return false;
    return true;
  };
  return equals("re") || equals("rest") || equals("neutral");
}

}  // namespace midhmi
