#pragma once
// ROS 2's naming on DDS (as rmw_cyclonedds_cpp and the other middlewares
// use it): the ROS topic /ns/name is the DDS topic rt/ns/name, the ROS type
// pkg/msg/Name is the DDS type pkg::msg::dds_::Name_; and the domain id as
// ROS 2 reads it from ROS_DOMAIN_ID. No DDS needed.
#include <string>
#include <string_view>

namespace midhmi::online {

/// Checks a ROS 2 namespace ("/midhmi", "/robot1/hmi", or "/" for none) by
/// ROS 2's rules: absolute, segments of letters, digits and '_' that do not
/// start with a digit, no empty segment, no trailing '/'. Throws ConfigError
/// naming the namespace and the rule it breaks.
void ros2_check_namespace(std::string_view ns);

/// The fully qualified topic name: ("/midhmi", "target_pose") -> "/midhmi/target_pose", ("/", "x") -> "/x".
std::string ros2_topic_name(std::string_view ns, std::string_view name);

/// The DDS topic of a ROS 2 topic: "/midhmi/target_pose" -> "rt/midhmi/target_pose".
std::string ros2_dds_topic_name(std::string_view ros_topic);

/// The DDS type of a ROS 2 message type: "std_msgs/msg/Header" -> "std_msgs::msg::dds_::Header_".
std::string ros2_dds_type_name(std::string_view ros_type);

/// The largest domain id the RTPS port mapping allows (ROS 2 recommends 0..101).
inline constexpr int kRos2MaxDomainId = 232;

/// A domain id as ROS 2 reads ROS_DOMAIN_ID (strtoul with base 0: decimal,
/// 0x hex, 0 octal), checked to 0..232. `what` names the source in the
/// error ("ROS_DOMAIN_ID", "--ros2-domain"). Throws ConfigError.
int ros2_parse_domain(std::string_view text, std::string_view what);

/// The domain of ROS_DOMAIN_ID, or 0 when it is unset or empty, as rcl does.
int ros2_domain_from_environment();

}  // namespace midhmi::online
