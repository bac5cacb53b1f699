#pragma once
// What training reads of a session, one row of floats per sEMG sample:
//   [0, C)      the sEMG channels (after preprocessing)
//   C .. C+3    the wrist quaternion (w, x, y, z); zero without a wrist stream
//   C+4         the label index (-1 unlabelled)
//   C+5         1 where the sample is valid, 0 in a gap
// A session keeps them in memory (its AlignedSession) or spills them to a
// scratch file, from which training reads them a window at a time: the
// memory of training then holds windows and their addresses, not the
// recordings (docs/training.md, "Memory").
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <memory>
#include <string>

#include "midhmi/io/recording.hpp"

namespace midhmi::signal {
struct AlignedSession;
}

namespace midhmi::train {

/// Where the columns of a session row are, for C sEMG channels.
struct RowLayout {
  int channels = 0;  ///< C
  int wrist() const noexcept { return channels; }        ///< first of the 4 quaternion columns
  int gesture() const noexcept { return channels + 4; }  ///< the label column
  int valid() const noexcept { return channels + 5; }    ///< the valid column
  int width() const noexcept { return channels + 6; }    ///< floats per row
};

/// A file of numbers that no one else sees: created in `dir` and
/// unlinked at once (O_TMPFILE where the file system has it), so it goes
/// when the last handle closes, whatever ends the process. Reads are
/// thread-safe (pread); appends and writes are not, and come before them.
class ScratchFile {
 public:
  /// Error naming `dir` when no file can be created there.
  explicit ScratchFile(const std::filesystem::path& dir);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  /// Appends `n` values; returns where they begin (bytes).
  template <class T>
  std::uint64_t append(const T* data, std::size_t n) {
    const std::uint64_t at = end_;
    write_bytes(at, data, n * sizeof(T));
    return at;
  }
  /// Writes `n` values at `offset` over what was appended there.
  template <class T>
  void write(std::uint64_t offset, const T* data, std::size_t n) { write_bytes(offset, data, n * sizeof(T)); }
  /// Reads `n` values at `offset` into `out`.
  template <class T>
  void read(std::uint64_t offset, T* out, std::size_t n) const { read_bytes(offset, out, n * sizeof(T)); }
  /// Bytes appended.
  std::uint64_t size() const noexcept { return end_; }
  /// The directory it lives in, for messages.
  const std::filesystem::path& dir() const noexcept { return dir_; }

 private:
  void write_bytes(std::uint64_t offset, const void* data, std::size_t bytes);
  void read_bytes(std::uint64_t offset, void* out, std::size_t bytes) const;

  std::filesystem::path dir_;
  int fd_ = -1;
  std::uint64_t end_ = 0;
};

/// Whether training on recordings of `recording_bytes` in their files
/// should go through a scratch file (`midhmi train` without --scratch): in
/// memory training holds two to three times the files' bytes (the
/// recordings, their aligned copies, the windows; 18.4 GB for the 7.2 GB of
/// sixty people, docs/training.md), so spill when three times the files
/// exceed half of `memory_bytes` (0: unknown, never).
inline bool scratch_advised(std::uintmax_t recording_bytes, std::uintmax_t memory_bytes) noexcept {
  return memory_bytes > 0 && recording_bytes > memory_bytes / 6;
}

/// This machine's physical memory, bytes (0 when the system does not say).
std::uintmax_t physical_memory_bytes() noexcept;

/// Where training on recordings of `recording_bytes` goes when its caller
/// chose no scratch directory: the system's temporary directory when
/// scratch_advised() on this machine, otherwise nowhere (in memory).
std::optional<std::filesystem::path> automatic_scratch_dir(std::uintmax_t recording_bytes);

/// A session's rows in a scratch file.
struct SpilledRows {
  std::shared_ptr<ScratchFile> file;
  std::uint64_t offset = 0;  ///< of row 0, bytes
  std::size_t rows = 0;      ///< sEMG samples
  RowLayout layout;
  /// Where row `row` begins in the file, bytes.
  std::uint64_t offset_of(std::size_t row) const noexcept {
    return offset + std::uint64_t(row) * std::uint64_t(layout.width()) * sizeof(float);
  }
};

/// Rows read from the scratch file a block at a time.
inline constexpr std::size_t kRowBlock = 4096;

/// Writes every row of `s` to `file`, a block at a time.
SpilledRows spill_rows(const signal::AlignedSession& s, const std::shared_ptr<ScratchFile>& file);

/// Rows [first, first + count) of a session in memory, in the layout above,
/// into `out` (resized to count x width).
void copy_rows(const signal::AlignedSession& s, std::size_t first, std::size_t count, io::Rows<float>& out);

/// The same rows from the scratch file.
void read_rows(const SpilledRows& s, std::size_t first, std::size_t count, io::Rows<float>& out);

/// f(first, block) for the rows from `from` to the end, kRowBlock at a time.
template <class F>
void for_each_row_block(const SpilledRows& s, std::size_t from, F&& f) {
  io::Rows<float> block;
  for (std::size_t first = from; first < s.rows; first += kRowBlock) {
    read_rows(s, first, std::min(kRowBlock, s.rows - first), block);
    f(first, block);
  }
}

}  // namespace midhmi::train
