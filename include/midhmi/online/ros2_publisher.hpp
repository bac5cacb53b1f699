#pragma once
// The Decoder's outputs as ordinary ROS 2 topics, and the robot's measured
// pose from one, over Eclipse Cyclone DDS (docs/ros2.md). No ROS 2 needed on
// this side: the DDS topics, types, QoS and type hashes are those a ROS 2
// node on rmw_cyclonedds_cpp uses, so `ros2 topic echo /midhmi/target_pose`
// works on the robot's machine, with any of ROS 2's middlewares.
//
//   online::Ros2Options o;                  // namespace /midhmi, frame "world", ROS_DOMAIN_ID, CYCLONEDDS_URI
//   online::Ros2Publisher ros(o);
//   while (decoder.poll(out)) ros.publish(out, decoder.class_names());
//   if (auto p = ros.take_robot_pose()) decoder.set_robot_pose(p->position, p->orientation);
//
// Topics under the namespace (default /midhmi): target_pose and hand_pose
// (geometry_msgs/msg/PoseStamped), grip_force (std_msgs/msg/Float64, N),
// gesture (std_msgs/msg/String), gesture_probabilities
// (std_msgs/msg/Float32MultiArray, the class names in its layout label),
// valid (std_msgs/msg/Bool); subscribed: robot_pose (PoseStamped).
//
// One thread at a time uses a publisher (Cyclone's own threads run inside).
// This header has no DDS in it. In a build without Cyclone DDS,
// ros2_available() is false and the constructor throws ConfigError saying so.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "midhmi/decoder.hpp"

namespace midhmi::online {

/// Where and how the ROS 2 topics appear: namespace, frame, DDS domain and Cyclone configuration.
struct Ros2Options {
  std::string ns = "/midhmi";      ///< ROS 2 namespace of the topics
  std::string frame_id = "world";  ///< header.frame_id of the poses; robot_pose must be in it too
  /// DDS domain; by default ROS_DOMAIN_ID as ROS 2 reads it, else 0.
  std::optional<int> domain;
  /// Cyclone DDS's configuration (file:// URIs and/or XML, comma-separated,
  /// as CYCLONEDDS_URI takes them); by default the CYCLONEDDS_URI environment
  /// variable, as rmw_cyclonedds_cpp reads it; unset or empty: Cyclone's defaults.
  std::optional<std::string> cyclone_config;
};

/// A robot pose received on robot_pose, checked: finite position, the
/// orientation normalised (a zero or non-finite quaternion is refused).
struct RobotPose {
  /// Metres, in frame_id.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// The orientation, in frame_id.
  Quatd orientation;
  double stamp_s = 0;  ///< its header stamp, seconds since the epoch
};

/// What the publisher did since construction.
struct Ros2Counters {
  long outputs = 0;         ///< DecoderOutputs published (one message on each topic)
  long failed_writes = 0;   ///< messages Cyclone refused (a subscriber far behind; writes never block)
  long robot_poses = 0;     ///< robot poses taken
  long rejected_poses = 0;  ///< robot poses refused (not finite, zero quaternion, another frame)
};

/// The counters as key=value pairs for online::summary_line: ros2_outputs,
/// ros2_failed_writes, ros2_robot_poses, ros2_rejected_poses.
std::vector<std::pair<std::string, std::string>> ros2_summary_fields(const Ros2Counters& c);

/// Whether this build of midhmi has ROS 2 support (Cyclone DDS found).
bool ros2_available() noexcept;

/// The topic names under the namespace, in publishing order; robot_pose last.
inline constexpr const char* kRos2PublishedTopics[] = {"target_pose",           "hand_pose", "grip_force", "gesture",
                                                       "gesture_probabilities", "valid"};
/// The topic the robot's measured pose is read from (geometry_msgs/PoseStamped).
inline constexpr const char* kRos2RobotPoseTopic = "robot_pose";

/// Publishes each DecoderOutput on ROS 2 topics (Cyclone DDS) and reads the robot's pose.
class Ros2Publisher {
 public:
  /// Creates the DDS domain participant, the writers and the robot_pose
  /// reader. Throws ConfigError for a bad namespace, domain id or Cyclone
  /// configuration (with Cyclone's own message), for a second publisher on
  /// the same namespace and domain in this process, and in a build without
  /// Cyclone DDS.
  explicit Ros2Publisher(const Ros2Options& options = {});
  ~Ros2Publisher();
  /// Moves the DDS entities; the moved-from publisher may only be destroyed or assigned.
  Ros2Publisher(Ros2Publisher&&) noexcept;
  /// Moves the DDS entities; the moved-from publisher may only be destroyed or assigned.
  Ros2Publisher& operator=(Ros2Publisher&&) noexcept;

  /// One message on each topic for this output: the target (robot_position,
  /// robot_orientation) and the hand pose stamped now on the host clock, the
  /// grip force, the debounced gesture's name (class_names[out.gesture]), the
  /// probabilities, and out.valid. Never blocks; a message Cyclone refuses is
  /// counted and reported once by take_warnings().
  void publish(const DecoderOutput& out, std::span<const std::string> class_names);

  /// The newest robot pose received since the last call, if any; never blocks.
  std::optional<RobotPose> take_robot_pose();

  /// Problems seen since the last call, one sentence each: another DDS
  /// writer on one of these topics (a second midhmi, or a wrong type or type
  /// hash), robot poses refused, messages refused. Empty most of the time.
  std::vector<std::string> take_warnings();

  /// Since construction.
  const Ros2Counters& counters() const noexcept;
  /// The DDS domain in use.
  int domain() const noexcept;
  /// The topics' namespace, as given in the options.
  const std::string& ros_namespace() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace midhmi::online
