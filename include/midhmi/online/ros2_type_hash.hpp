#pragma once
// ROS 2 type descriptions and their RIHS01 hashes (REP 2011), the hash that
// ROS 2 from Iron on announces for every topic endpoint (USER_DATA
// "typehash=RIHS01_<64 hex>;") and compares between publishers and
// subscriptions. Computed here the way rosidl_generator_type_description
// does: the type and every type it references (sorted by name) as JSON,
// without default values, hashed with SHA-256 (docs/ros2.md).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace midhmi::online {

/// The field type ids of ROS 2's type_description_interfaces/msg/FieldType.
namespace ros2_field_type {
inline constexpr int nested = 1;
inline constexpr int int8 = 2, uint8 = 3, int16 = 4, uint16 = 5, int32 = 6, uint32 = 7, int64 = 8, uint64 = 9;
inline constexpr int float32 = 10, float64 = 11, long_double = 12, character = 13, wide_character = 14;
inline constexpr int boolean = 15, byte = 16, string = 17, wstring = 18, bounded_string = 21, bounded_wstring = 22;
/// Added to a value type's id for a fixed array, a bounded or an unbounded sequence of it.
inline constexpr int array = 48, bounded_sequence = 96, unbounded_sequence = 144;
}  // namespace ros2_field_type

struct Ros2Field {
  std::string name;
  int type_id = 0;
  std::uint64_t capacity = 0;         ///< the size of a fixed array, the bound of a bounded sequence, else 0
  std::uint64_t string_capacity = 0;  ///< the bound of a bounded string, else 0
  std::string nested_type_name;       ///< "pkg/msg/Name" of a nested type, else empty
};

/// One message type: its ROS name ("pkg/msg/Name") and fields in declaration order.
struct Ros2TypeDescription {
  std::string type_name;
  std::vector<Ros2Field> fields;
};

/// The JSON text that RIHS01 hashes for `type_name`: the type's description
/// and those of all types it references, found in `known` (sorted by name),
/// without default values, in Python's json.dumps form (", " and ": "
/// separators, ASCII only). Throws ConfigError for a type or a referenced
/// type missing from `known`, or a name that is not printable ASCII.
std::string ros2_hashed_type_description(std::string_view type_name, std::span<const Ros2TypeDescription> known);

/// "RIHS01_" and the lower-case hex SHA-256 of ros2_hashed_type_description().
std::string ros2_type_hash(std::string_view type_name, std::span<const Ros2TypeDescription> known);

/// The USER_DATA value of a ROS 2 endpoint of that type: "typehash=RIHS01_...;".
std::string ros2_type_hash_user_data(std::string_view type_name, std::span<const Ros2TypeDescription> known);

}  // namespace midhmi::online
