#include "midhmi/online/command_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"

namespace midhmi::online {
namespace {

// JSON has no NaN or infinity: a non-finite value (never expected) is null.
template <class T>
void num(std::string& s, T v) {
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) {
      s += "null";
      return;
    }
  }
  append_number(s, v);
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
void str(std::string& s, std::string_view v) {
  s += '"';
  for (char c : v) {
    if (c == '"' || c == '\\') s += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) s += c;
  }
  s += '"';
}

}  // namespace

void format_command(std::string& s, const DecoderOutput& o, std::span<const std::string> classes, const CommandContext& x) {
  s.clear();
  s += "{\"t\":";
  num(s, o.t);
  key(s, "window");
  num(s, o.window);
  key(s, "valid");
  s += o.valid ? "true" : "false";
  key(s, "flags");
  s += '[';
  bool first = true;
  for_each_flag(o.flags, [&](std::string_view name) {
    if (!first) s += ',';
    first = false;
    str(s, name);
  });
  s += ']';
  key(s, "reason");
  if (o.flags == 0) {
    str(s, "ok");
  } else {
    s += '"';
    first = true;
    for_each_flag(o.flags, [&](std::string_view name) {
      if (!first) s += ',';
      first = false;
      s += name;
    });
    s += '"';
  }
  key(s, "gesture_valid");
  s += o.gesture_valid ? "true" : "false";
  key(s, "predicted");
  num(s, o.predicted);
  key(s, "gesture");
  str(s, o.gesture >= 0 && std::size_t(o.gesture) < classes.size() ? std::string_view(classes[std::size_t(o.gesture)]) : std::string_view());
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
  if (o.has_pose) {
    vec3(s, "hand_position", o.hand_position);
    quat(s, "hand_orientation", o.hand_orientation);
    vec3(s, "delta_p", o.delta_p);
    vec3(s, "robot_position", o.robot_position);
    quat(s, "robot_orientation", o.robot_orientation);
  } else {  // a session without a hand pose: no pose, no position target
    for (const char* k : {"hand_position", "hand_orientation", "delta_p", "robot_position", "robot_orientation"}) {
      key(s, k);
      s += "null";
    }
  }
  key(s, "concealed");
  num(s, x.concealed);
  key(s, "latency_s");
  if (x.latency_s)
    num(s, *x.latency_s);
  else
    s += "null";
  s += "}\n";
}

namespace {

using json = nlohmann::ordered_json;  // keeps the line's order (the model's class order)

const json& field(const json& j, const char* name) {
  const auto it = j.find(name);
  if (it == j.end()) throw InputError(std::string("command: no field '") + name + "'");
  return *it;
}

double number_of(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_number()) throw InputError(std::string("command: field '") + name + "' is not a number");
  return v.get<double>();
}

long integer_of(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_number_integer()) throw InputError(std::string("command: field '") + name + "' is not an integer");
  return v.get<long>();
}

bool bool_of(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_boolean()) throw InputError(std::string("command: field '") + name + "' is not true or false");
  return v.get<bool>();
}

std::string string_of(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_string()) throw InputError(std::string("command: field '") + name + "' is not a string");
  return v.get<std::string>();
}

template <int N>
Eigen::Matrix<double, N, 1> array_of(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_array() || v.size() != std::size_t(N))
    throw InputError(std::string("command: field '") + name + "' is not an array of " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    if (!v[std::size_t(i)].is_number()) throw InputError(std::string("command: field '") + name + "' has a non-number");
    out[i] = v[std::size_t(i)].get<double>();
  }
  return out;
}

Quatd quaternion_of(const json& j, const char* name) {
  const Eigen::Vector4d q = array_of<4>(j, name);
  if (auto u = Quatd::try_from_wxyz(q[0], q[1], q[2], q[3])) return *u;
  throw InputError(std::string("command: field '") + name + "' is not a quaternion");
}

}  // namespace

Command parse_command(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  json j;
  try {
    j = json::parse(line);
  } catch (const json::parse_error& e) {
    throw InputError(std::string("command: not JSON (") + e.what() + ")");
  } catch (const json::out_of_range&) {  // a number beyond double's range: 1e999
    throw InputError("command: a number out of range");
  }
  if (!j.is_object()) throw InputError("command: not a JSON object");
  Command c;
  c.t = number_of(j, "t");
  c.window = integer_of(j, "window");
  c.valid = bool_of(j, "valid");
  const json& flags = field(j, "flags");
  if (!flags.is_array()) throw InputError("command: field 'flags' is not an array");
  for (const auto& f : flags) {
    if (!f.is_string()) throw InputError("command: field 'flags' has a non-string");
    c.flags.push_back(f.get<std::string>());
  }
  c.reason = string_of(j, "reason");
  c.gesture_valid = bool_of(j, "gesture_valid");
  c.predicted = int(integer_of(j, "predicted"));
  c.gesture = string_of(j, "gesture");
  c.gesture_index = int(integer_of(j, "gesture_index"));
  const json& p = field(j, "probabilities");
  if (!p.is_object()) throw InputError("command: field 'probabilities' is not an object");
  for (auto it = p.begin(); it != p.end(); ++it) {
    if (!it->is_number()) throw InputError("command: probability of '" + it.key() + "' is not a number");
    c.probabilities.emplace_back(it.key(), it->get<double>());
  }
  c.force_estimate = number_of(j, "force_estimate");
  c.grip_force = number_of(j, "grip_force");
  c.pose_valid = bool_of(j, "pose_valid");
  c.has_pose = !field(j, "robot_position").is_null();
  if (c.has_pose) {
    c.hand_position = array_of<3>(j, "hand_position");
    c.hand_orientation = quaternion_of(j, "hand_orientation");
    c.delta_p = array_of<3>(j, "delta_p");
    c.robot_position = array_of<3>(j, "robot_position");
    c.robot_orientation = quaternion_of(j, "robot_orientation");
  }
  c.concealed = integer_of(j, "concealed");
  const json& latency = field(j, "latency_s");
  if (latency.is_number()) c.latency_s = latency.get<double>();
  else if (!latency.is_null()) throw InputError("command: field 'latency_s' is neither a number nor null");
  return c;
}

}  // namespace midhmi::online
