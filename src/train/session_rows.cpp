#include "midhmi/train/session_rows.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/aligned_session.hpp"

namespace midhmi::train {
namespace {

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

int open_unlinked(const std::filesystem::path& dir) {
#ifdef O_TMPFILE
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) return fd;
#endif
  // A file system without O_TMPFILE: a named file, unlinked at once.
  std::string name = (dir / "midhmi-train-XXXXXX").string();
  const int named = ::mkstemp(name.data());
  if (named < 0) return -1;
  ::unlink(name.c_str());
  return named;
}

}  // namespace

std::uintmax_t physical_memory_bytes() noexcept {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? std::uintmax_t(pages) * std::uintmax_t(page) : 0;
}

std::optional<std::filesystem::path> automatic_scratch_dir(std::uintmax_t recording_bytes) {
  if (!scratch_advised(recording_bytes, physical_memory_bytes())) return std::nullopt;
  return std::filesystem::temp_directory_path();
}

ScratchFile::ScratchFile(const std::filesystem::path& dir) : dir_(dir), fd_(open_unlinked(dir)) {
  if (fd_ < 0) throw Error(system_error("cannot create a scratch file for the training data in " + dir.string()));
}

ScratchFile::~ScratchFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ScratchFile::write_bytes(std::uint64_t offset, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const char*>(data);
  std::size_t left = bytes;
  while (left > 0) {
    const ssize_t k = ::pwrite(fd_, p, left, off_t(offset));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) throw Error(system_error("cannot write the training data's scratch file in " + dir_.string()));
    p += k, offset += std::uint64_t(k), left -= std::size_t(k);
  }
  end_ = std::max(end_, offset);
}

void ScratchFile::read_bytes(std::uint64_t offset, void* out, std::size_t bytes) const {
  auto* p = static_cast<char*>(out);
  std::size_t left = bytes;
  while (left > 0) {
    const ssize_t k = ::pread(fd_, p, left, off_t(offset));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) throw Error(system_error("cannot read the training data's scratch file in " + dir_.string()));
    p += k, offset += std::uint64_t(k), left -= std::size_t(k);
  }
}

void copy_rows(const signal::AlignedSession& s, std::size_t first, std::size_t count, io::Rows<float>& out) {
  const RowLayout l{s.channels()};
  out.resize(Eigen::Index(count), l.width());
  const auto f = Eigen::Index(first), n = Eigen::Index(count);
  out.leftCols(l.channels) = s.emg.middleRows(f, n);
  if (s.wrist.rows() > 0) out.middleCols(l.wrist(), 4) = s.wrist.middleRows(f, n);
  else out.middleCols(l.wrist(), 4).setZero();
  for (Eigen::Index k = 0; k < n; ++k) {
    out(k, l.gesture()) = float(s.gesture[std::size_t(f + k)]);
    out(k, l.valid()) = s.valid[std::size_t(f + k)] ? 1.0f : 0.0f;
  }
}

SpilledRows spill_rows(const signal::AlignedSession& s, const std::shared_ptr<ScratchFile>& file) {
  SpilledRows out{file, file->size(), s.size(), RowLayout{s.channels()}};
  io::Rows<float> block;
  for (std::size_t first = 0; first < s.size(); first += kRowBlock) {
    copy_rows(s, first, std::min(kRowBlock, s.size() - first), block);
    file->append(block.data(), std::size_t(block.size()));
  }
  return out;
}

void read_rows(const SpilledRows& s, std::size_t first, std::size_t count, io::Rows<float>& out) {
  if (first + count > s.rows) throw Error("scratch rows " + std::to_string(first) + ".." + std::to_string(first + count) + " past the session's " +
                                          std::to_string(s.rows));
  out.resize(Eigen::Index(count), s.layout.width());
  s.file->read(s.offset_of(first), out.data(), std::size_t(out.size()));
}

}  // namespace midhmi::train
