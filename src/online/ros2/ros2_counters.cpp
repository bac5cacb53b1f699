// The ROS 2 sink's counters in a session's summary line; built with or
// without Cyclone DDS, as the counters are.
#include "midhmi/online/ros2_publisher.hpp"

namespace midhmi::online {

std::vector<std::pair<std::string, std::string>> ros2_summary_fields(const Ros2Counters& c) {
  return {{"ros2_outputs", std::to_string(c.outputs)},
          {"ros2_failed_writes", std::to_string(c.failed_writes)},
          {"ros2_robot_poses", std::to_string(c.robot_poses)},
          {"ros2_rejected_poses", std::to_string(c.rejected_poses)}};
}

}  // namespace midhmi::online
