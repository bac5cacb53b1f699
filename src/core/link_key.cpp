// Key files of authenticated links: format and permission checks.
#include "midhmi/core/link_key.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "midhmi/core/error.hpp"

namespace midhmi {
namespace {

constexpr std::string_view kFirstLine = "midhmi-key-v1\n";
constexpr std::size_t kFileSize = kFirstLine.size() + 2 * LinkKey::kSize + 1;  // 79, or 78 without the last '\n'

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const noexcept { return fd_; }

 private:
  int fd_;
};

// Zeroes memory in a way the compiler may not remove.
void wipe(void* p, std::size_t n) noexcept { ::explicit_bzero(p, n); }

std::string octal_mode(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", unsigned(mode & 07777));
  return text;
}

int hex_digit(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

LinkKey::LinkKey(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != kSize)
    throw ConfigError("link key: " + std::to_string(bytes.size()) + " bytes, a key has " + std::to_string(kSize));
  if (std::all_of(bytes.begin(), bytes.end(), [](std::uint8_t b) { return b == 0; }))
    throw ConfigError("link key: all bytes are zero (a placeholder, not a key)");
  std::copy(bytes.begin(), bytes.end(), bytes_.begin());
}

LinkKey LinkKey::generate() {
  LinkKey k;
  std::size_t done = 0;
  while (done < kSize) {
    const ssize_t n = ::getrandom(k.bytes_.data() + done, kSize - done, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("link key: getrandom: ") + std::strerror(errno));
    }
    done += std::size_t(n);
  }
  return k;
}

LinkKey::~LinkKey() { wipe(bytes_.data(), bytes_.size()); }

LinkKey LinkKey::derive(std::uint64_t id, const char (&context)[9]) const {
  static_assert(crypto_kdf_KEYBYTES == kSize && crypto_kdf_CONTEXTBYTES == 8 && crypto_kdf_BYTES_MAX >= kSize);
  LinkKey k;
  if (sodium_init() < 0 || crypto_kdf_derive_from_key(k.bytes_.data(), kSize, id, context, bytes_.data()) != 0)
    throw Error("link key: libsodium's key derivation failed");
  return k;
}

LinkKey read_key_file(const std::filesystem::path& path) {
  const std::string name = "key file '" + path.string() + "'";
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK));
  if (fd.get() < 0) throw InputError(name + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  // The checks look at the file that was opened, so it cannot be swapped between check and read.
  if (::fstat(fd.get(), &st) != 0) throw InputError(name + ": cannot stat: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(name + ": not a regular file");
  if (st.st_uid != ::geteuid())
    throw InputError(name + ": owned by user id " + std::to_string(st.st_uid) + ", not by this user (" +
                     std::to_string(::geteuid()) + ")");
  if ((st.st_mode & 077) != 0) {
    const bool readable = (st.st_mode & 044) != 0;
    throw InputError(name + ": mode " + octal_mode(st.st_mode) + " lets the group or others " +
                     (readable ? "read it" : "write or execute it") + "; a key file must be the owner's only: chmod 600 " +
                     path.string());
  }
  if (st.st_size != std::streamoff(kFileSize) && st.st_size != std::streamoff(kFileSize - 1))
    throw InputError(name + ": " + std::to_string(st.st_size) + " bytes; a key file has " + std::to_string(kFileSize) +
                     " (the line '" + std::string(kFirstLine.substr(0, kFirstLine.size() - 1)) + "' and 64 hexadecimal digits)");
  char text[kFileSize + 1];
  std::size_t got = 0;
  for (;;) {
    const ssize_t n = ::read(fd.get(), text + got, sizeof text - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(name + ": cannot read: " + std::strerror(errno));
    if (n == 0) break;
    got += std::size_t(n);
    if (got == sizeof text) break;
  }
  struct Wipe {
    char* p;
    std::size_t n;
    ~Wipe() { wipe(p, n); }
  } wipe_text{text, sizeof text};
  if (got != std::size_t(st.st_size)) throw InputError(name + ": changed size while being read");
  if (std::string_view(text, std::min(got, kFirstLine.size())) != kFirstLine)
    throw InputError(name + ": line 1 is not '" + std::string(kFirstLine.substr(0, kFirstLine.size() - 1)) + "'");
  if (got == kFileSize && text[kFileSize - 1] != '\n')
    throw InputError(name + ": line 2 must be 64 hexadecimal digits and nothing else");
  std::array<std::uint8_t, LinkKey::kSize> bytes{};
  struct WipeBytes {
    std::array<std::uint8_t, LinkKey::kSize>& b;
    ~WipeBytes() { wipe(b.data(), b.size()); }
  } wipe_bytes{bytes};
  const char* hex = text + kFirstLine.size();
  for (std::size_t i = 0; i < LinkKey::kSize; ++i) {
    const int hi = hex_digit(hex[2 * i]), lo = hex_digit(hex[2 * i + 1]);
    if (hi < 0 || lo < 0)
      throw InputError(name + ": line 2 must be 64 hexadecimal digits (the 32-byte key); byte " +
                       std::to_string(kFirstLine.size() + 2 * i + (hi < 0 ? 0 : 1)) + " is not one");
    bytes[i] = std::uint8_t(hi << 4 | lo);
  }
  try {
    return LinkKey(bytes);
  } catch (const ConfigError& e) {
    throw InputError(name + ": " + e.what());
  }
}

void write_key_file(const std::filesystem::path& path, const LinkKey& key) {
  const std::string name = "key file '" + path.string() + "'";
  const FileDescriptor fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600));
  if (fd.get() < 0) {
    if (errno == EEXIST) throw Error(name + ": exists already (a key file is never overwritten)");
    throw Error(name + ": cannot create: " + std::strerror(errno));
  }
  char text[kFileSize];
  std::copy(kFirstLine.begin(), kFirstLine.end(), text);
  constexpr char digits[] = "0123456789abcdef";
  for (std::size_t i = 0; i < LinkKey::kSize; ++i) {
    text[kFirstLine.size() + 2 * i] = digits[key.bytes()[i] >> 4];
    text[kFirstLine.size() + 2 * i + 1] = digits[key.bytes()[i] & 15];
  }
  text[kFileSize - 1] = '\n';
  const bool ok = ::fchmod(fd.get(), 0600) == 0 && ::write(fd.get(), text, kFileSize) == ssize_t(kFileSize) && ::fsync(fd.get()) == 0;
  const int error = errno;
  wipe(text, sizeof text);
  if (!ok) {
    ::unlink(path.c_str());  // no half-written key is left behind
    throw Error(name + ": cannot write: " + std::strerror(error));
  }
}

}  // namespace midhmi
