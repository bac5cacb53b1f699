// A build without Cyclone DDS: the same API, which says clearly that ROS 2
// support is not in this build (cmake/ros2.cmake compiles this file only then).
#include "midhmi/core/error.hpp"
#include "midhmi/online/ros2_publisher.hpp"

namespace midhmi::online {

struct Ros2Publisher::Impl {};

bool ros2_available() noexcept { return false; }

Ros2Publisher::Ros2Publisher(const Ros2Options&) {
  throw ConfigError(
      "ROS 2 support was not built: midhmi was configured without Cyclone DDS (install cyclonedds-dev and cyclonedds-tools, "
      "e.g. with scripts/install-deps.sh, and configure again)");
}
Ros2Publisher::~Ros2Publisher() = default;
Ros2Publisher::Ros2Publisher(Ros2Publisher&&) noexcept = default;
Ros2Publisher& Ros2Publisher::operator=(Ros2Publisher&&) noexcept = default;

// Unreachable: no Ros2Publisher can be constructed in this build.
void Ros2Publisher::publish(const DecoderOutput&, std::span<const std::string>) {}
std::optional<RobotPose> Ros2Publisher::take_robot_pose() { return std::nullopt; }
std::vector<std::string> Ros2Publisher::take_warnings() { return {}; }
const Ros2Counters& Ros2Publisher::counters() const noexcept {
  static const Ros2Counters none;
  return none;
}
int Ros2Publisher::domain() const noexcept { return -1; }
const std::string& Ros2Publisher::ros_namespace() const noexcept {
  static const std::string none;
  return none;
}

}  // namespace midhmi::online
