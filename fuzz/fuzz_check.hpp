#pragma once
// Shared by the fuzz targets. A target catches midhmi::Error only: any
// other exception, a crash, a sanitizer report or a failed FUZZ_CHECK (an
// invariant the code promises, such as "chunking does not change the
// result") is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

#define FUZZ_CHECK(cond)                                                                 \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

namespace midhmi::fuzz {

/// A file of this process for targets that read from disk, rewritten per
/// input and removed when the process exits normally. One per target.
inline const std::filesystem::path& temp_path(const char* suffix) {
  static const std::filesystem::path p = [&] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove(temp_path(""), ec);
    });
    return std::filesystem::temp_directory_path() / ("midhmi-fuzz-" + std::to_string(::getpid()) + suffix);
  }();
  return p;
}

inline void write(const std::filesystem::path& p, std::span<const std::uint8_t> bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

/// Feeds `bytes` to `feed` in pieces whose sizes come from `sizes`, cycled
/// (a size byte s gives a piece of s + 1 bytes).
template <class Feed>
void feed_in_pieces(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> sizes, Feed&& feed) {
  std::size_t i = 0, k = 0;
  while (i < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(sizes.empty() ? 1 : sizes[k++ % sizes.size()] + 1u, bytes.size() - i);
    feed(bytes.subspan(i, n));
    i += n;
  }
}

/// Feeds `bytes` to `whole` at once and to `pieces` in pieces (as
/// feed_in_pieces does), finishing both into `a` and `b`: the two runs a
/// target compares to check that chunking does not change the result.
template <class Parser, class Sink>
void feed_whole_and_in_pieces(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> sizes, Parser& whole,
                              Sink& a, Parser& pieces, Sink& b) {
  whole.feed(bytes, a);
  whole.finish(a);
  feed_in_pieces(bytes, sizes, [&](std::span<const std::uint8_t> p) { pieces.feed(p, b); });
  pieces.finish(b);
}

}  // namespace midhmi::fuzz
