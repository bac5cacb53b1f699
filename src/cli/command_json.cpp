#include "command_json.hpp"

#include <charconv>
#include <cmath>

namespace midhmi::cli {
namespace {

// Shortest text that reads back to the same value; JSON has no NaN or
// infinity, so a non-finite value (never expected) becomes null.
template <class T>
void num(std::string& s, T v) {
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) {
      s += "null";
      return;
    }
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void key(std::string& s, const char* k) {
  s += ",\"";
  s += k;
  s += "\":";
}

void vec3(std::string& s, const char* k, const Eigen::Vector3d& v) {
  key(s, k);
  s += '[';
  for (int i = 0; i < 3; ++i) {
    if (i) s += ',';
    num(s, v[i]);
  }
  s += ']';
}

void quat(std::string& s, const char* k, const Quatd& q) {
  key(s, k);
  s += '[';
  num(s, q.w());
  for (double c : {q.x(), q.y(), q.z()}) {
    s += ',';
    num(s, c);
  }
  s += ']';
}

// Class names and flag words are plain identifiers; quotes and backslashes
// are escaped all the same, so that a model's odd name cannot break a line.
void str(std::string& s, const std::string& v) {
  s += '"';
  for (char c : v) {
    if (c == '"' || c == '\\') s += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) s += c;
  }
  s += '"';
}

}  // namespace

void format_command(std::string& s, const DecoderOutput& o, const std::vector<std::string>& classes, const CommandExtras& x) {
  s.clear();
  s += "{\"t\":";
  num(s, o.t);
  key(s, "window");
  num(s, o.window);
  key(s, "valid");
  s += o.valid ? "true" : "false";
  key(s, "flags");
  s += '[';
  const std::string reason = describe_flags(o.flags);
  if (o.flags != 0) {
    std::size_t start = 0;
    while (start <= reason.size()) {
      const std::size_t comma = std::min(reason.find(',', start), reason.size());
      if (start > 0) s += ',';
      str(s, reason.substr(start, comma - start));
      start = comma + 1;
    }
  }
  s += ']';
  key(s, "reason");
  str(s, reason);
  key(s, "predicted");
  num(s, o.predicted);
  key(s, "gesture");
  str(s, o.gesture_name ? *o.gesture_name : std::string());
  key(s, "gesture_index");
  num(s, o.gesture);
  key(s, "probabilities");
  s += '{';
  for (std::size_t c = 0; c < classes.size() && Eigen::Index(c) < o.probabilities.size(); ++c) {
    if (c) s += ',';
    str(s, classes[c]);
    s += ':';
    num(s, o.probabilities[Eigen::Index(c)]);
  }
  s += '}';
  key(s, "force_estimate");
  num(s, o.force_estimate);
  key(s, "grip_force");
  num(s, o.grip_force);
  key(s, "pose_valid");
  s += o.pose_valid ? "true" : "false";
  vec3(s, "hand_position", o.hand_position);
  quat(s, "hand_orientation", o.hand_orientation);
  vec3(s, "delta_p", o.delta_p);
  vec3(s, "robot_position", o.robot_position);
  quat(s, "robot_orientation", o.robot_orientation);
  key(s, "concealed");
  num(s, x.concealed);
  key(s, "latency_s");
  if (x.latency_s)
    num(s, *x.latency_s);
  else
    s += "null";
  s += "}\n";
}

}  // namespace midhmi::cli
