#pragma once
// The pre-shared key of an authenticated link (docs/protocols.md,
// "Authenticated links"): 32 random bytes, the key of HMAC-SHA-256, read
// from a key file that only its owner may access. A key never comes from
// the command line, where every user of the machine can read it
// (/proc/PID/cmdline) and shells keep it in their history.
//
// Key file, text, exactly two lines:
//   midhmi-key-v1
//   <64 hexadecimal digits: the 32 key bytes>
// each ending in '\n' (the last one may be missing). `midhmi keygen` writes
// one; so does, by hand:
//   (umask 077; printf 'midhmi-key-v1\n%s\n' "$(head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n')" > FILE)
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>

namespace midhmi {

/// The 32-byte pre-shared key of an authenticated link; its bytes are wiped when it is destroyed.
class LinkKey {
 public:
  static constexpr std::size_t kSize = 32;  ///< bytes, HMAC-SHA-256's key length

  /// ConfigError unless `bytes` holds exactly kSize bytes, or when they are all zero.
  explicit LinkKey(std::span<const std::uint8_t> bytes);
  /// 32 bytes from the kernel's random number generator (getrandom).
  static LinkKey generate();
  ~LinkKey();  // wipes the bytes
  /// Copies are independent, each wiped on destruction.
  LinkKey(const LinkKey&) = default;
  /// Copies are independent, each wiped on destruction.
  LinkKey& operator=(const LinkKey&) = default;

  std::span<const std::uint8_t, kSize> bytes() const noexcept { return bytes_; }  ///< the key itself, for the HMAC
  /// Subkey `id` of this key for one use, named by an 8-character
  /// `context` (libsodium's crypto_kdf_derive_from_key): subkeys of other
  /// ids or contexts say nothing of each other or of this key. Error when
  /// libsodium fails to start.
  LinkKey derive(std::uint64_t id, const char (&context)[9]) const;

 private:
  LinkKey() = default;
  std::array<std::uint8_t, kSize> bytes_{};
};

/// Reads a key file. InputError naming the file and the reason when it is
/// not a regular file, is not owned by this process's user, may be read,
/// written or executed by the group or others (the message says which
/// mode and how to fix it), has the wrong size, or is not the format above.
LinkKey read_key_file(const std::filesystem::path& path);

/// Creates a key file with mode 0600; Error naming the file when it exists
/// already (a key is never overwritten) or cannot be written.
void write_key_file(const std::filesystem::path& path, const LinkKey& key);

}  // namespace midhmi
