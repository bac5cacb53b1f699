#pragma once
// A sample as a live link delivers it to the session: its session time,
// when its bytes arrived, and the values in the very types the Decoder's
// pushes take (floats for the sEMG, the core ImuSample and a quaternion for
// an IMU), so nothing is converted between the parser and the Decoder.
#include <Eigen/Core>

#include "midhmi/core/imu.hpp"
#include "midhmi/geometry/quaternion.hpp"

namespace midhmi::online {

/// One sEMG sample of a live link.
struct EmgSample {
  double t = 0;            ///< session seconds
  double arrival = 0;      ///< host seconds its bytes arrived
  bool concealed = false;  ///< the last sample repeated in place of a lost frame's
  Eigen::VectorXf channels;  ///< one value per channel, sized once (the ring's prototype)
};

/// One IMU sample of a live link: the motion (its `t` is the session time)
/// and, when the frame carried it, the sensor's own orientation.
struct ImuReading {
  ImuSample motion;          ///< t, acc, gyro (zero when the frame carried none)
  double arrival = 0;        ///< host seconds its bytes arrived
  bool has_quat = false;     ///< the frame carried the quaternion
  Quatd quat = Quatd::identity();  ///< world_q_sensor when has_quat
};

}  // namespace midhmi::online
