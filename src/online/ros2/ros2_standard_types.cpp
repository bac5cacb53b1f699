// The message types midhmi publishes, field for field as ROS 2 defines them
// (builtin_interfaces, std_msgs, geometry_msgs; docs/ros2.md names the
// sources). Default values (Quaternion's w = 1) are not part of the hash and
// are left out.
#include "midhmi/online/ros2_standard_types.hpp"

namespace midhmi::online {
namespace {

namespace ft = ros2_field_type;

Ros2Field field(std::string name, int type_id, std::string nested = {}) {
  return Ros2Field{std::move(name), type_id, 0, 0, std::move(nested)};
}

}  // namespace

const std::vector<Ros2TypeDescription>& ros2_standard_types() {
  static const std::vector<Ros2TypeDescription> types{
      {"builtin_interfaces/msg/Time", {field("sec", ft::int32), field("nanosec", ft::uint32)}},
      {"std_msgs/msg/Header", {field("stamp", ft::nested, "builtin_interfaces/msg/Time"), field("frame_id", ft::string)}},
      {"std_msgs/msg/Float64", {field("data", ft::float64)}},
      {"std_msgs/msg/String", {field("data", ft::string)}},
      {"std_msgs/msg/Bool", {field("data", ft::boolean)}},
      {"std_msgs/msg/MultiArrayDimension", {field("label", ft::string), field("size", ft::uint32), field("stride", ft::uint32)}},
      {"std_msgs/msg/MultiArrayLayout",
       {field("dim", ft::nested + ft::unbounded_sequence, "std_msgs/msg/MultiArrayDimension"), field("data_offset", ft::uint32)}},
      {"std_msgs/msg/Float32MultiArray",
       {field("layout", ft::nested, "std_msgs/msg/MultiArrayLayout"), field("data", ft::float32 + ft::unbounded_sequence)}},
      {"geometry_msgs/msg/Point", {field("x", ft::float64), field("y", ft::float64), field("z", ft::float64)}},
      {"geometry_msgs/msg/Quaternion",
       {field("x", ft::float64), field("y", ft::float64), field("z", ft::float64), field("w", ft::float64)}},
      {"geometry_msgs/msg/Pose",
       {field("position", ft::nested, "geometry_msgs/msg/Point"), field("orientation", ft::nested, "geometry_msgs/msg/Quaternion")}},
      {"geometry_msgs/msg/PoseStamped",
       {field("header", ft::nested, "std_msgs/msg/Header"), field("pose", ft::nested, "geometry_msgs/msg/Pose")}},
  };
  return types;
}

}  // namespace midhmi::online
