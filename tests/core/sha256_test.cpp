// SHA-256 (libsodium behind core/sha256.hpp) against the FIPS 180-4 / NIST
// example vectors, at the padding's block boundaries too, and of a file
// read in chunks (more than one 64 KiB chunk).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/core/sha256.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

std::string hex_of(const std::string& s) {
  return sha256_hex(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
}

TEST(Sha256, NistExampleVectors) {
  EXPECT_EQ(hex_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(hex_of(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, LengthsAroundTheBlockBoundary) {
  // 55 bytes fit the length in one block, 56 need a second; 64 is one whole block.
  EXPECT_EQ(hex_of(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(hex_of(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(hex_of(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(Sha256, OfAFileAndAMissingFile) {
  test::TempDir dir("sha256");
  test::write_file(dir.path() / "abc", "abc");
  EXPECT_EQ(sha256_hex_of_file(dir.path() / "abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  test::write_file(dir.path() / "a", std::string(1000000, 'a'));
  EXPECT_EQ(sha256_hex_of_file(dir.path() / "a"), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_THROW(sha256_hex_of_file(dir.path() / "none"), InputError);
}

}  // namespace
}  // namespace midhmi
