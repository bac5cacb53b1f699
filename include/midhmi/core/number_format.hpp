#pragma once
// Numbers as text, one definition for the library: the shortest decimal
// text that reads back to the same value (std::to_chars without a
// precision), so that files, JSON lines and messages round-trip exactly.
// Appending into a reused string allocates nothing once its capacity is
// there (the JSON-lines encoder relies on that).
#include <charconv>
#include <cmath>
#include <string>
#include <type_traits>

namespace midhmi {

/// Appends the shortest round-trip text of `v` to `out`; NaN and the
/// infinities as "nan", "inf", "-inf" (std::to_chars' spelling).
template <class T>
void append_number(std::string& out, T v) {
  static_assert(std::is_arithmetic_v<T>);
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// The shortest round-trip text of `v`.
template <class T>
std::string format_number(T v) {
  std::string s;
  append_number(s, v);
  return s;
}

}  // namespace midhmi
