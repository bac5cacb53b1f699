// ROS 2's names on DDS and its reading of ROS_DOMAIN_ID (rcl's
// rcl_get_default_domain_id: strtoul with base 0, empty means the default).
#include "midhmi/online/ros2_names.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "midhmi/core/error.hpp"

namespace midhmi::online {
namespace {

bool identifier_char(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'; }

[[noreturn]] void bad_namespace(std::string_view ns, const std::string& why) {
  throw ConfigError("ROS 2 namespace '" + std::string(ns) + "': " + why);
}

}  // namespace

void ros2_check_namespace(std::string_view ns) {
  if (ns.empty() || ns.front() != '/') bad_namespace(ns, "must start with '/' (e.g. /midhmi)");
  if (ns == "/") return;
  if (ns.back() == '/') bad_namespace(ns, "must not end with '/'");
  if (ns.size() > 200) bad_namespace(ns, "is longer than 200 characters");
  std::size_t start = 1;
  while (start <= ns.size()) {
    const std::size_t end = std::min(ns.find('/', start), ns.size());
    const std::string_view segment = ns.substr(start, end - start);
    if (segment.empty()) bad_namespace(ns, "has an empty segment ('//')");
    if (segment.front() >= '0' && segment.front() <= '9')
      bad_namespace(ns, "segment '" + std::string(segment) + "' starts with a digit");
    for (const char c : segment)
      if (!identifier_char(c)) bad_namespace(ns, "has the character '" + std::string(1, c) + "' (only letters, digits, '_' and '/')");
    start = end + 1;
  }
}

std::string ros2_topic_name(std::string_view ns, std::string_view name) {
  return (ns == "/" ? std::string() : std::string(ns)) + "/" + std::string(name);
}

std::string ros2_dds_topic_name(std::string_view ros_topic) { return "rt" + std::string(ros_topic); }

std::string ros2_dds_type_name(std::string_view ros_type) {
  const std::size_t cut = ros_type.rfind('/');
  if (cut == std::string_view::npos || cut == 0 || cut + 1 == ros_type.size())
    throw ConfigError("ROS 2 type name '" + std::string(ros_type) + "': expected pkg/msg/Name");
  std::string dds;
  for (const char c : ros_type.substr(0, cut)) {
    if (c == '/')
      dds += "::";
    else
      dds += c;
  }
  return dds + "::dds_::" + std::string(ros_type.substr(cut + 1)) + "_";
}

int ros2_parse_domain(std::string_view text, std::string_view what) {
  const std::string s(text);
  const std::string where = std::string(what) + " '" + s + "'";
  if (s.empty()) throw ConfigError(where + ": empty (a domain id 0.." + std::to_string(kRos2MaxDomainId) + ")");
  if (s.front() == '-' || s.front() == '+' || s.front() == ' ')
    throw ConfigError(where + ": not a domain id (0.." + std::to_string(kRos2MaxDomainId) + ")");
  errno = 0;
  char* end = nullptr;
  const unsigned long value = std::strtoul(s.c_str(), &end, 0);
  if (end == s.c_str() || *end != '\0') throw ConfigError(where + ": not an integral number");
  if (errno == ERANGE || value > unsigned(kRos2MaxDomainId))
    throw ConfigError(where + ": out of range (the RTPS ports allow domain ids 0.." + std::to_string(kRos2MaxDomainId) +
                      "; ROS 2 recommends 0..101)");
  return int(value);
}

int ros2_domain_from_environment() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (!env || !*env) return 0;
  return ros2_parse_domain(env, "ROS_DOMAIN_ID");
}

}  // namespace midhmi::online
