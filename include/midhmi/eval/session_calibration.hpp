#pragma once
// The calibration a user makes before teleoperating: world_q_imuworld
// (q_offset) from the first seconds of a session's hand IMU and motion
// capture orientations (calib::calibrate), for the demo and the
// multi-subject evaluation.
#include <optional>

#include "midhmi/geometry/quaternion.hpp"
#include "midhmi/io/recording.hpp"

namespace midhmi::eval {

/// q_offset from the first `seconds` of the session; none when the
/// recording has no hand IMU orientation or no motion capture.
std::optional<Quatd> session_q_offset(const io::Recording& r, double seconds = 30.0);

}  // namespace midhmi::eval
