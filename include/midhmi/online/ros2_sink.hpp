#pragma once
// The ROS 2 publisher as one of a session's sinks (docs/ros2.md): every
// output is published on the topics, and before each merge the newest
// robot pose received on robot_pose goes to the Decoder
// (Decoder::set_robot_pose) and the publisher's warnings to the session's
// messages. Ros2Output owns both, as `serve --ros2` uses them.
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/online/ros2_publisher.hpp"
#include "midhmi/online/session.hpp"

namespace midhmi::online {

/// A Ros2Publisher as a Session's sink; attach() also feeds the robot pose to the Decoder each step.
class Ros2Sink final : public CommandSink {
 public:
  /// `publisher` must outlive the sink.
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

/// A session's ROS 2 topics, one output among others: when the publisher
/// cannot start (no DDS, a bad domain) and other sinks carry the commands,
/// the session goes on without it and says why; alone, its error stands.
class Ros2Output {
 public:
  /// Starts the publisher and attaches its sink to `session` (which it must
  /// outlive). midhmi::Error from Ros2Publisher unless `others_carry_commands`.
  Ros2Output(Session& session, const Ros2Options& options, bool others_carry_commands)
      : Ros2Output(session, [&options] { return options; }, others_carry_commands) {}
  /// The same with options made by `make_options()`, whose errors (a domain
  /// id given as text, say) stand aside as the publisher's do.
  template <class MakeOptions, class = std::enable_if_t<std::is_invocable_r_v<Ros2Options, MakeOptions>>>
  Ros2Output(Session& session, MakeOptions&& make_options, bool others_carry_commands) {
    try {
      sink_.emplace(publisher_.emplace(make_options())).attach(session);
    } catch (const Error& e) {
      if (!others_carry_commands) throw;
      publisher_.reset();
      not_started_ = e.what();
    }
  }
  Ros2Output(const Ros2Output&) = delete;
  Ros2Output& operator=(const Ros2Output&) = delete;

  /// The topics are published.
  bool running() const noexcept { return publisher_.has_value(); }
  /// Why the publisher did not start (empty while running).
  const std::string& not_started() const noexcept { return not_started_; }
  /// The publisher's counters as summary fields (ros2_...); none when it did not start.
  std::vector<std::pair<std::string, std::string>> summary_fields() const {
    return publisher_ ? ros2_summary_fields(publisher_->counters()) : std::vector<std::pair<std::string, std::string>>{};
  }

 private:
  std::optional<Ros2Publisher> publisher_;
  std::optional<Ros2Sink> sink_;
  std::string not_started_;
};

}  // namespace midhmi::online
