#include "midhmi/online/input.hpp"

namespace midhmi::online {

const char* role_name(StreamRole r) noexcept {
  switch (r) {
    case StreamRole::emg: return "emg";
    case StreamRole::hand: return "hand";
    case StreamRole::forearm: return "forearm";
  }
  return "?";
}

}  // namespace midhmi::online
