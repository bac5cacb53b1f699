#pragma once
// The ROS 2 publisher as one of a session's sinks (docs/ros2.md): every
// output is published on the topics, and before each merge the newest
// robot pose received on robot_pose goes to the Decoder
// (Decoder::set_robot_pose) and the publisher's warnings to the session's
// messages.
#include "midhmi/online/ros2_publisher.hpp"
#include "midhmi/online/session.hpp"

namespace midhmi::online {

class Ros2Sink final : public CommandSink {
 public:
  explicit Ros2Sink(Ros2Publisher& publisher) : publisher_(publisher) {}

  void send(const DecoderOutput& out, std::span<const std::string> classes, const CommandContext&) override {
    publisher_.publish(out, classes);
  }

  /// Adds this sink to `session`, with the robot pose feedback.
  void attach(Session& session) {
    session.add_sink(*this);
    session.add_step_hook([this, &session](Decoder& d) {
      if (auto pose = publisher_.take_robot_pose()) d.set_robot_pose(pose->position, pose->orientation);
      for (auto& w : publisher_.take_warnings()) session.report(std::move(w));
    });
  }

 private:
  Ros2Publisher& publisher_;
};

}  // namespace midhmi::online
