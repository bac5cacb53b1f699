#pragma once
// Where the session's commands go: one call per Decoder output. The
// JSON-lines sink writes the documented wire format to a byte sink (TCP,
// UDP, a file); a teleop stack adds its own sink (its robot interface, a
// ROS 2 publisher) by implementing send().
#include <functional>
#include <span>
#include <string>

#include "midhmi/online/command_json.hpp"
#include "midhmi/transport/byte_stream.hpp"

namespace midhmi::online {

class CommandSink {
 public:
  virtual ~CommandSink() = default;
  /// One output, with the gesture classes it indexes and what the session
  /// knows of its window. Called on the session's thread; must not block
  /// for long (the decoding waits meanwhile).
  virtual void send(const DecoderOutput& out, std::span<const std::string> classes, const CommandContext& context) = 0;
};

/// Each output as one JSON line (docs/protocols.md) on a byte sink.
class JsonLinesSink final : public CommandSink {
 public:
  explicit JsonLinesSink(transport::ByteSink& sink) : sink_(sink) {}
  void send(const DecoderOutput& out, std::span<const std::string> classes, const CommandContext& context) override {
    format_command(line_, out, classes, context);
    sink_.write(std::span(reinterpret_cast<const std::uint8_t*>(line_.data()), line_.size()));
  }

 private:
  transport::ByteSink& sink_;
  std::string line_;  // reused: no allocation once a line's size has been seen
};

/// Each output to a function (offline decoding, tests).
class CallbackSink final : public CommandSink {
 public:
  using Callback = std::function<void(const DecoderOutput&, const CommandContext&)>;
  explicit CallbackSink(Callback f) : f_(std::move(f)) {}
  void send(const DecoderOutput& out, std::span<const std::string>, const CommandContext& context) override { f_(out, context); }

 private:
  Callback f_;
};

}  // namespace midhmi::online
