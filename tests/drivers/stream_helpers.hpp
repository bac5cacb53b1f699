#pragma once
// Byte-stream helpers for the protocol tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace midhmi::drivers::test {

using Bytes = std::vector<std::uint8_t>;

/// "3A 01 00" as bytes.
inline Bytes hex(const std::string& text) {
  Bytes out;
  std::istringstream in(text);
  std::string tok;
  while (in >> tok) out.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
  return out;
}

inline void append(Bytes& to, std::span<const std::uint8_t> from) { to.insert(to.end(), from.begin(), from.end()); }

/// `n` random bytes, none of them in `avoid`.
inline Bytes junk(std::mt19937& rng, std::size_t n, std::initializer_list<std::uint8_t> avoid = {}) {
  Bytes out;
  std::uniform_int_distribution<int> byte(0, 255);
  while (out.size() < n) {
    const auto b = static_cast<std::uint8_t>(byte(rng));
    if (std::find(avoid.begin(), avoid.end(), b) == avoid.end()) out.push_back(b);
  }
  return out;
}

/// The first n bytes of a frame (a frame cut short).
inline Bytes prefix(const Bytes& b, std::size_t n) { return Bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n)); }

/// A copy with one bit flipped.
inline Bytes flip(Bytes b, std::size_t at, int bit) {
  b.at(at) ^= static_cast<std::uint8_t>(1u << bit);
  return b;
}

/// How many times `b` occurs in `bytes` from `from` on.
inline std::size_t occurrences(std::span<const std::uint8_t> bytes, std::uint8_t b, std::size_t from = 0) {
  return static_cast<std::size_t>(std::count(bytes.begin() + static_cast<std::ptrdiff_t>(from), bytes.end(), b));
}

/// How many times the sequence `pattern` starts in `bytes`.
inline std::size_t occurrences(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> pattern) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + pattern.size() <= bytes.size(); ++i)
    n += std::equal(pattern.begin(), pattern.end(), bytes.begin() + static_cast<std::ptrdiff_t>(i));
  return n;
}

/// Feeds `stream` in chunks: 0 all at once, n > 0 chunks of n bytes, and
/// with `rng` chunks of random sizes 1..n.
template <class Feed>
void feed_chunked(std::span<const std::uint8_t> stream, std::size_t n, Feed&& feed, std::mt19937* rng = nullptr) {
  if (n == 0) {
    feed(stream);
    return;
  }
  std::size_t i = 0;
  while (i < stream.size()) {
    std::size_t c = n;
    if (rng) c = std::uniform_int_distribution<std::size_t>(1, n)(*rng);
    c = std::min(c, stream.size() - i);
    feed(stream.subspan(i, c));
    i += c;
  }
}

/// What a streaming parser (feed, finish, counters) made of a whole stream:
/// the sink its output went to, and its counters at the end.
template <class Sink, class Counters>
struct Parsed {
  Sink out;
  Counters counters;
};

/// Feeds `stream` to `parser` in chunks as feed_chunked does, then finishes it.
template <class Sink, class Parser>
auto parse_whole(Parser& parser, std::span<const std::uint8_t> stream, std::size_t n, std::mt19937* rng = nullptr) {
  Parsed<Sink, std::decay_t<decltype(parser.counters())>> r;
  feed_chunked(stream, n, [&](std::span<const std::uint8_t> c) { parser.feed(c, r.out); }, rng);
  parser.finish(r.out);
  r.counters = parser.counters();
  return r;
}

}  // namespace midhmi::drivers::test
