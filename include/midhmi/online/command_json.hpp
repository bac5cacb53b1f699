#pragma once
// The JSON-lines command format (docs/protocols.md, "Commands (JSON
// lines)"): the wire format of `midhmi serve`'s commands, one Decoder
// output per line. The encoder writes by hand into a reused string, with
// the shortest numbers that read back exactly, and allocates nothing once
// the string has grown to a line's size; the decoder is for the robot side
// (examples/teleop_client.cpp) and for tests.
#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "midhmi/decoder.hpp"
#include "midhmi/geometry/quaternion.hpp"

namespace midhmi::online {

/// What the session knows of a window beyond the Decoder's output.
struct CommandContext {
  long concealed = 0;                ///< sEMG samples of the window concealed after lost frames
  std::optional<double> latency_s;   ///< its last sample's arrival to now (none for a hold or offline)
};

/// Replaces `line` with the JSON object of `o` and a newline.
void format_command(std::string& line, const DecoderOutput& o, std::span<const std::string> classes, const CommandContext& context);

/// One command line read back.
struct Command {
  double t = 0;
  long window = -1;
  bool valid = false;
  std::vector<std::string> flags;
  std::string reason;
  bool gesture_valid = false;  ///< the networks ran on this window (gesture and grip are good)
  int predicted = -1;
  std::string gesture;
  int gesture_index = 0;
  std::vector<std::pair<std::string, double>> probabilities;  ///< in the model's class order
  double force_estimate = 0, grip_force = 0;
  bool pose_valid = false;
  /// false for a session without a hand pose: the five pose and target
  /// fields are null on the line, and zero here.
  bool has_pose = true;
  Eigen::Vector3d hand_position = Eigen::Vector3d::Zero();
  Quatd hand_orientation;
  Eigen::Vector3d delta_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d robot_position = Eigen::Vector3d::Zero();
  Quatd robot_orientation;
  long concealed = 0;
  std::optional<double> latency_s;
};

/// Parses one line (with or without its newline). InputError naming the
/// field that is missing or of the wrong type, or where the JSON breaks.
Command parse_command(std::string_view line);

}  // namespace midhmi::online
