#pragma once
// The ROS 2 message types midhmi uses, described as ROS 2 (Jazzy) defines
// them: names, fields and field order, the input of their RIHS01 hashes
// (ros2_type_hash.hpp). The same layout as src/online/ros2/ros2_messages.idl,
// from which the wire code is generated; the tests check that the two agree
// and that the hashes equal those ROS 2 publishes.
#include <vector>

#include "midhmi/online/ros2_type_hash.hpp"

namespace midhmi::online {

/// builtin_interfaces/msg/Time, std_msgs/msg/{Header, Float64, String, Bool,
/// MultiArrayDimension, MultiArrayLayout, Float32MultiArray},
/// geometry_msgs/msg/{Point, Quaternion, Pose, PoseStamped}.
const std::vector<Ros2TypeDescription>& ros2_standard_types();

}  // namespace midhmi::online
