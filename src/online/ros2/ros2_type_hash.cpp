// RIHS01 as rosidl_generator_type_description computes it: the JSON of the
// type description, written here field by field in the exact form of Python's
// json.dumps(separators=(', ', ': '), ensure_ascii=True), then SHA-256.
#include "midhmi/online/ros2_type_hash.hpp"


#include <algorithm>
#include <array>
#include <set>

#include "midhmi/core/error.hpp"
#include "midhmi/core/sha256.hpp"

namespace midhmi::online {
namespace {

// ROS names are ASCII identifiers; anything else is refused rather than
// escaped, so that the text hashed here is the one Python would write.
void append_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7e)
      throw ConfigError("ROS 2 type description: the name '" + std::string(s) + "' has a byte (" + std::to_string(u) +
                        ") outside printable ASCII");
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

void append_individual(std::string& out, const Ros2TypeDescription& t) {
  out += "{\"type_name\": ";
  append_string(out, t.type_name);
  out += ", \"fields\": [";
  for (std::size_t i = 0; i < t.fields.size(); ++i) {
    const Ros2Field& f = t.fields[i];
    if (i) out += ", ";
    out += "{\"name\": ";
    append_string(out, f.name);
    out += ", \"type\": {\"type_id\": " + std::to_string(f.type_id) + ", \"capacity\": " + std::to_string(f.capacity) +
           ", \"string_capacity\": " + std::to_string(f.string_capacity) + ", \"nested_type_name\": ";
    append_string(out, f.nested_type_name);
    out += "}}";
  }
  out += "]}";
}

const Ros2TypeDescription& find(std::string_view name, std::span<const Ros2TypeDescription> known, std::string_view referrer) {
  const auto it = std::find_if(known.begin(), known.end(), [&](const Ros2TypeDescription& t) { return t.type_name == name; });
  if (it == known.end())
    throw ConfigError("ROS 2 type description: no description of '" + std::string(name) + "'" +
                      (referrer.empty() ? std::string() : " (referenced by '" + std::string(referrer) + "')"));
  return *it;
}

}  // namespace

std::string ros2_hashed_type_description(std::string_view type_name, std::span<const Ros2TypeDescription> known) {
  const Ros2TypeDescription& top = find(type_name, known, "");
  // Every type reachable through nested fields, once, in name order (a std::set orders
  // as Python's sorted() does for ASCII).
  std::set<std::string> referenced;
  std::vector<const Ros2TypeDescription*> pending{&top};
  while (!pending.empty()) {
    const Ros2TypeDescription* t = pending.back();
    pending.pop_back();
    for (const Ros2Field& f : t->fields)
      if (!f.nested_type_name.empty() && referenced.insert(f.nested_type_name).second)
        pending.push_back(&find(f.nested_type_name, known, t->type_name));
  }
  std::string out = "{\"type_description\": ";
  append_individual(out, top);
  out += ", \"referenced_type_descriptions\": [";
  bool first = true;
  for (const std::string& name : referenced) {
    if (!first) out += ", ";
    first = false;
    append_individual(out, find(name, known, ""));
  }
  out += "]}";
  return out;
}

std::string ros2_type_hash(std::string_view type_name, std::span<const Ros2TypeDescription> known) {
  const std::string text = ros2_hashed_type_description(type_name, known);
  // The one SHA-256 of the library (libsodium's).
  return "RIHS01_" + sha256_hex({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

std::string ros2_type_hash_user_data(std::string_view type_name, std::span<const Ros2TypeDescription> known) {
  return "typehash=" + ros2_type_hash(type_name, known) + ";";
}

}  // namespace midhmi::online
