#pragma once
// SHA-256 (FIPS 180-4), for provenance: a model file names the file it was
// adapted from by its digest. Computed by libsodium, the library's one
// crypto library (private to libmidhmi_runtime).
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace midhmi {

/// The 32-byte digest of `bytes`.
std::array<std::uint8_t, 32> sha256(std::span<const std::uint8_t> bytes);

/// The digest as 64 lower-case hexadecimal digits.
std::string sha256_hex(std::span<const std::uint8_t> bytes);

/// The digest of a file's bytes; InputError naming the file when it cannot be read.
std::string sha256_hex_of_file(const std::filesystem::path& path);

}  // namespace midhmi
