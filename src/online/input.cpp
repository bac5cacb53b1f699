#include "midhmi/online/input.hpp"

namespace midhmi::online {

const char* role_name(StreamRole r) noexcept {
  switch (r) {
    case StreamRole::emg: return "emg";
    case StreamRole::hand_imu: return "hand_imu";
    case StreamRole::forearm_imu: return "forearm_imu";
  }
  return "?";
}

}  // namespace midhmi::online
