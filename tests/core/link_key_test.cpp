// Key files: the format, and every reason a key file is refused.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include "midhmi/core/error.hpp"
#include "midhmi/core/link_key.hpp"
#include "thrown_message.hpp"
#include "midhmi_test.hpp"

namespace midhmi {
namespace {

const std::string kHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

std::filesystem::path key_file(const test::TempDir& dir, const std::string& name, const std::string& text, mode_t mode = 0600) {
  const auto p = dir / name;
  test::write_file(p, text);
  ::chmod(p.c_str(), mode);
  return p;
}

// The InputError's message, or "" when there was none.
std::string refusal(const std::filesystem::path& p) {
  return test::thrown_message([&] { read_key_file(p); });
}

TEST(LinkKey, ReadsTheFormatAndWritesItBack) {
  test::TempDir dir("key");
  const LinkKey k = read_key_file(key_file(dir, "k", "midhmi-key-v1\n" + kHex + "\n"));
  for (std::size_t i = 0; i < LinkKey::kSize; ++i) ASSERT_EQ(k.bytes()[i], i);
  // Without the last newline, and in capitals, it is the same key.
  std::string upper = kHex;
  for (auto& c : upper) c = char(std::toupper(c));
  const LinkKey u = read_key_file(key_file(dir, "u", "midhmi-key-v1\n" + upper));
  EXPECT_TRUE(std::equal(u.bytes().begin(), u.bytes().end(), k.bytes().begin()));

  const LinkKey g = LinkKey::generate(), h = LinkKey::generate();
  EXPECT_FALSE(std::equal(g.bytes().begin(), g.bytes().end(), h.bytes().begin()));
  write_key_file(dir / "g", g);
  struct stat st {};
  ASSERT_EQ(::stat((dir / "g").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const LinkKey back = read_key_file(dir / "g");
  EXPECT_TRUE(std::equal(back.bytes().begin(), back.bytes().end(), g.bytes().begin()));
  try {
    write_key_file(dir / "g", h);
    ADD_FAILURE() << "a key file was overwritten";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("exists already"), std::string::npos) << e.what();
  }
  const LinkKey kept = read_key_file(dir / "g");
  EXPECT_TRUE(std::equal(kept.bytes().begin(), kept.bytes().end(), g.bytes().begin()));
}

TEST(LinkKey, RefusesKeyFilesOthersMayReadAndSaysHowToFixThem) {
  test::TempDir dir("key-mode");
  const std::string good = "midhmi-key-v1\n" + kHex + "\n";
  for (mode_t mode : {0640, 0604, 0644, 0620, 0601}) {
    const std::string name = "mode" + std::to_string(mode);
    const auto p = key_file(dir, name, good, mode);
    const std::string why = refusal(p);
    EXPECT_NE(why.find("lets the group or others"), std::string::npos) << std::oct << mode << ": " << why;
    EXPECT_NE(why.find("chmod 600 " + p.string()), std::string::npos) << why;
  }
  EXPECT_NE(refusal(key_file(dir, "r", good, 0644)).find("mode 0644 lets the group or others read it"), std::string::npos);
  EXPECT_EQ(refusal(key_file(dir, "ok", good, 0400)), "");  // read-only for the owner is fine
}

TEST(LinkKey, RefusesWhatIsNotAKeyFile) {
  test::TempDir dir("key-format");
  EXPECT_NE(refusal(dir / "missing").find("cannot open"), std::string::npos);
  std::filesystem::create_directory(dir / "d");
  ::chmod((dir / "d").c_str(), 0700);
  EXPECT_NE(refusal(dir / "d").find("not a regular file"), std::string::npos) << refusal(dir / "d");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_NE(refusal(dir / "fifo").find("not a regular file"), std::string::npos);  // and does not wait for a writer
  EXPECT_NE(refusal(key_file(dir, "short", "midhmi-key-v1\n" + kHex.substr(2) + "\n")).find("bytes; a key file has 79"),
            std::string::npos);
  EXPECT_NE(refusal(key_file(dir, "raw", std::string(32, 'k'))).find("32 bytes; a key file has 79"), std::string::npos);
  EXPECT_NE(refusal(key_file(dir, "head", "midhmi-key-v2\n" + kHex + "\n")).find("line 1 is not 'midhmi-key-v1'"),
            std::string::npos);
  std::string bad = kHex;
  bad[7] = 'g';
  EXPECT_NE(refusal(key_file(dir, "hex", "midhmi-key-v1\n" + bad + "\n")).find("byte 21 is not one"), std::string::npos)
      << refusal(dir / "hex");
  EXPECT_NE(refusal(key_file(dir, "tail", "midhmi-key-v1\n" + kHex + " ")).find("nothing else"), std::string::npos);
  EXPECT_NE(refusal(key_file(dir, "zero", "midhmi-key-v1\n" + std::string(64, '0') + "\n")).find("all bytes are zero"),
            std::string::npos);
  EXPECT_THROW(LinkKey(std::vector<std::uint8_t>(31, 1)), ConfigError);
}

}  // namespace
}  // namespace midhmi
