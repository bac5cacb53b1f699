// One test per rule of the container: each builds the bad bytes by hand and
// checks the message names the file and what is wrong.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "midhmi/core/error.hpp"
#include "midhmi/io/safetensors.hpp"
#include "thrown_message.hpp"

namespace midhmi::io {
namespace {

using Bytes = std::vector<std::uint8_t>;

// An 8-byte little-endian header length (the real one unless given), the header, then `data`.
Bytes file_bytes(std::string_view header, std::size_t data = 0, std::optional<std::uint64_t> length = std::nullopt) {
  const std::uint64_t n = length.value_or(header.size());
  Bytes out;
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  out.insert(out.end(), header.begin(), header.end());
  out.resize(out.size() + data, 0);
  return out;
}

// A well-formed header entry.
std::string entry(std::string_view dtype, std::string_view shape, int begin, int end) {
  return R"({"dtype":")" + std::string(dtype) + R"(","shape":)" + std::string(shape) + R"(,"data_offsets":[)" +
         std::to_string(begin) + "," + std::to_string(end) + "]}";
}

// A header of one well-formed tensor, 'w'.
std::string one_tensor(std::string_view dtype, std::string_view shape, int begin, int end) {
  return R"({"w":)" + entry(dtype, shape, begin, end) + "}";
}

std::string error_of(const Bytes& bytes) {
  return test::thrown_message([&] { SafetensorsFile::parse(bytes, "m.st"); }, "no error");
}

std::string error_of(std::string_view header, std::size_t data = 0) { return error_of(file_bytes(header, data)); }

// Rule 1: the 8-byte length must be there.
TEST(SafetensorsCorrupt, FileShorterThanTheLength) {
  EXPECT_EQ(error_of(Bytes{}), "m.st: file is 0 bytes, too short for the 8-byte header length");
  EXPECT_EQ(error_of(Bytes{2, 0, 0, 0, 0, 0, 0}), "m.st: file is 7 bytes, too short for the 8-byte header length");
}

// Rule 2: N <= 100 MB and 8 + N <= file size.
TEST(SafetensorsCorrupt, HeaderLengthTooLargeOrPastTheFile) {
  EXPECT_EQ(error_of(file_bytes("{}", 0, 100'000'001)),
            "m.st: header length 100000001 exceeds the limit of 100000000 bytes");
  EXPECT_EQ(error_of(file_bytes("{}", 0, ~std::uint64_t{0})),
            "m.st: header length 18446744073709551615 exceeds the limit of 100000000 bytes");
  EXPECT_EQ(error_of(file_bytes("{}", 0, 3)), "m.st: header length 3 runs past the end of the file (8 + 3 > 10 bytes)");
  EXPECT_EQ(error_of(file_bytes("", 0, 1)), "m.st: header length 1 runs past the end of the file (8 + 1 > 8 bytes)");
  // Exactly at the limit is allowed, past the file it is not.
  EXPECT_EQ(error_of(file_bytes("{}", 0, 100'000'000)),
            "m.st: header length 100000000 runs past the end of the file (8 + 100000000 > 10 bytes)");
}

// Rule 3: valid UTF-8 JSON, an object, starting with '{'.
TEST(SafetensorsCorrupt, HeaderNotJson) {
  EXPECT_EQ(error_of(R"({"a":)"),
            "m.st: header is not valid JSON (file offset 13): parse error at line 1, column 6: syntax error while "
            "parsing value - unexpected end of input; expected '[', '{', or a literal");
  EXPECT_EQ(error_of(""),
            "m.st: header is not valid JSON (file offset 8): parse error at line 1, column 1: syntax error while "
            "parsing value - unexpected end of input; expected '[', '{', or a literal");
  EXPECT_EQ(error_of("{} x"),
            "m.st: header is not valid JSON (file offset 11): parse error at line 1, column 4: syntax error while "
            "parsing value - invalid literal; last read: '{} x'; expected end of input");
  // Ill-formed UTF-8 inside a string, at header byte 3.
  const std::string bad_utf8 = error_of("{\"\xff\":1}");
  EXPECT_EQ(bad_utf8.rfind("m.st: header is not valid JSON (file offset 10): parse error at line 1, column 3: "
                           "syntax error while parsing object key - invalid string: ill-formed UTF-8 byte",
                           0),
            0u)
      << bad_utf8;
  // Comments are not JSON.
  EXPECT_EQ(error_of("{/*c*/}").rfind("m.st: header is not valid JSON (file offset 9):", 0), 0u);
  // A NUL byte: JSON has none, and a lenient parser would stop reading there.
  EXPECT_EQ(error_of(std::string_view("{}\0x", 4)), "m.st: header has a NUL byte at file offset 10");
  EXPECT_EQ(error_of(std::string_view("{\"a\0\":1}", 8)), "m.st: header has a NUL byte at file offset 11");
}

TEST(SafetensorsCorrupt, HeaderNotAnObject) {
  EXPECT_EQ(error_of("[1,2]"), "m.st: header is not a JSON object (it is an array)");
  EXPECT_EQ(error_of("\"x\""), "m.st: header is not a JSON object (it is a string)");
  EXPECT_EQ(error_of("12"), "m.st: header is not a JSON object (it is 12)");
  EXPECT_EQ(error_of("null"), "m.st: header is not a JSON object (it is null)");
  EXPECT_EQ(error_of(" {}"), "m.st: header does not start with '{' (file offset 8)");
  EXPECT_EQ(error_of("\xef\xbb\xbf{}"), "m.st: header does not start with '{' (file offset 8)");  // byte order mark
}

TEST(SafetensorsCorrupt, TrailingWhitespaceInTheHeaderIsAllowed) {
  const auto f = SafetensorsFile::parse(file_bytes(R"({"a":)" + entry("U8", "[2]", 0, 2) + "} \n\t\r ", 2), "m.st");
  EXPECT_EQ(f.values<std::uint8_t>("a"), (std::vector<std::uint8_t>{0, 0}));
}

// Rule 4: no duplicate names, fields or metadata keys (JSON parsers keep the last one silently).
TEST(SafetensorsCorrupt, DuplicateNames) {
  EXPECT_EQ(error_of(R"({"w":)" + entry("U8", "[1]", 0, 1) + R"(,"w":)" + entry("U8", "[1]", 1, 2) + "}", 2),
            "m.st: duplicate tensor 'w'");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"dtype":"U8","data_offsets":[0,1]}})", 1),
            "m.st: tensor 'w': duplicate field 'dtype'");
  EXPECT_EQ(error_of(R"({"__metadata__":{"k":"a","j":"b","k":"c"}})"), "m.st: __metadata__: duplicate key 'k'");
  EXPECT_EQ(error_of(R"({"__metadata__":{},"__metadata__":{}})"), "m.st: duplicate '__metadata__'");
  // The same key in different objects is fine.
  EXPECT_EQ(error_of(R"({"__metadata__":{"dtype":"x"},"dtype":)" + entry("U8", "[1]", 0, 1) + "}", 1), "no error");
}

// Rule 5: exactly dtype (string), shape (non-negative integers), data_offsets (two, begin <= end).
TEST(SafetensorsCorrupt, EntryFields) {
  EXPECT_EQ(error_of(R"({"w":[1]})"), "m.st: tensor 'w': entry is not an object (it is an array)");
  EXPECT_EQ(error_of(R"({"w":3})"), "m.st: tensor 'w': entry is not an object (it is 3)");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","data_offsets":[0,1]}})", 1), "m.st: tensor 'w': missing field 'shape'");
  EXPECT_EQ(error_of(R"({"w":{"shape":[1],"data_offsets":[0,1]}})", 1), "m.st: tensor 'w': missing field 'dtype'");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1]}})", 1), "m.st: tensor 'w': missing field 'data_offsets'");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"data_offsets":[0,1],"offset":0}})", 1),
            "m.st: tensor 'w': unknown field 'offset'");
  EXPECT_EQ(error_of(R"({"w":{"dtype":4,"shape":[1],"data_offsets":[0,1]}})", 1),
            "m.st: tensor 'w': field 'dtype' is not a string (it is 4)");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":1,"data_offsets":[0,1]}})", 1),
            "m.st: tensor 'w': field 'shape' is not an array (it is 1)");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":{"a":1},"data_offsets":[0,1]}})", 1),
            "m.st: tensor 'w': field 'shape' is not an array (it is an object)");
}

TEST(SafetensorsCorrupt, ShapeNotNonNegativeIntegers) {
  EXPECT_EQ(error_of(one_tensor("U8", "[2,-3]", 0, 1), 1),
            "m.st: tensor 'w': shape[1] is not a non-negative integer (it is -3)");
  EXPECT_EQ(error_of(one_tensor("U8", "[1.5]", 0, 1), 1),
            "m.st: tensor 'w': shape[0] is not a non-negative integer (it is 1.5)");
  EXPECT_EQ(error_of(one_tensor("U8", "[1.0]", 0, 1), 1),
            "m.st: tensor 'w': shape[0] is not a non-negative integer (it is 1.0)");
  EXPECT_EQ(error_of(one_tensor("U8", R"(["1"])", 0, 1), 1),
            "m.st: tensor 'w': shape[0] is not a non-negative integer (it is a string)");
  EXPECT_EQ(error_of(one_tensor("U8", "[true]", 0, 1), 1),
            "m.st: tensor 'w': shape[0] is not a non-negative integer (it is a boolean)");
  EXPECT_EQ(error_of(one_tensor("U8", "[9223372036854775808]", 0, 1), 1),
            "m.st: tensor 'w': shape[0] is too large (9223372036854775808)");
  // Past 2^64 a JSON number is no longer an integer.
  EXPECT_EQ(error_of(one_tensor("U8", "[18446744073709551616]", 0, 1), 1),
            "m.st: tensor 'w': shape[0] is not a non-negative integer (it is 1.8446744073709552e+19)");
  EXPECT_EQ(error_of(one_tensor("U8", "[[1]]", 0, 1), 1),
            "m.st: tensor 'w': nested deeper than the format allows");
}

TEST(SafetensorsCorrupt, DataOffsetsNotTwoOrderedIntegers) {
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"data_offsets":[0,1,2]}})", 1),
            "m.st: tensor 'w': field 'data_offsets' must be an array of 2 integers (it is an array of 3)");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"data_offsets":[1]}})", 1),
            "m.st: tensor 'w': field 'data_offsets' must be an array of 2 integers (it is an array of 1)");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"data_offsets":"0,1"}})", 1),
            "m.st: tensor 'w': field 'data_offsets' must be an array of 2 integers (it is a string)");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"data_offsets":[-1,0]}})", 1),
            "m.st: tensor 'w': data_offsets[0] is not a non-negative integer (it is -1)");
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"data_offsets":[0,null]}})", 1),
            "m.st: tensor 'w': data_offsets[1] is not a non-negative integer (it is null)");
  EXPECT_EQ(error_of(one_tensor("U8", "[0]", 1, 0), 1),
            "m.st: tensor 'w': data_offsets [1, 0]: begin is after end");
}

TEST(SafetensorsCorrupt, MetadataNotAStringMap) {
  EXPECT_EQ(error_of(R"({"__metadata__":["a"]})"), "m.st: __metadata__ is not an object (it is an array)");
  EXPECT_EQ(error_of(R"({"__metadata__":"a"})"), "m.st: __metadata__ is not an object (it is a string)");
  EXPECT_EQ(error_of(R"({"__metadata__":{"format":1}})"),
            "m.st: __metadata__: value of 'format' is not a string (it is 1)");
  EXPECT_EQ(error_of(R"({"__metadata__":{"midhmi":{"format":1}}})"),
            "m.st: __metadata__: value of 'midhmi' is not a string (it is an object)");
  EXPECT_EQ(error_of(R"({"__metadata__":{"x":null}})"), "m.st: __metadata__: value of 'x' is not a string (it is null)");
  EXPECT_EQ(error_of(R"({"__metadata__":{"x":[[1]]}})"), "m.st: __metadata__: nested deeper than the format allows");
}

// Rule 6: a known dtype.
TEST(SafetensorsCorrupt, UnknownDtype) {
  const std::string known = " (known: F64, F32, F16, BF16, I64, I32, I16, I8, U64, U32, U16, U8, BOOL)";
  EXPECT_EQ(error_of(one_tensor("F8_E4M3", "[1]", 0, 1), 1),
            "m.st: tensor 'w': unknown dtype 'F8_E4M3'" + known);
  EXPECT_EQ(error_of(one_tensor("f32", "[1]", 0, 4), 4), "m.st: tensor 'w': unknown dtype 'f32'" + known);
}

// Rule 7: the shape's size, computed without overflow, is the span's size.
TEST(SafetensorsCorrupt, ShapeSizeOverflowsOrDisagreesWithTheSpan) {
  EXPECT_EQ(error_of(one_tensor("U8", "[4294967296,4294967296]", 0, 0)),
            "m.st: tensor 'w': shape [4294967296, 4294967296] of U8 overflows 64 bits");
  // The element count fits in 64 bits, the byte count does not.
  EXPECT_EQ(error_of(one_tensor("F32", "[4611686018427387904]", 0, 0)),
            "m.st: tensor 'w': shape [4611686018427387904] of F32 overflows 64 bits");
  // As in the reference implementation, the product is taken left to right.
  EXPECT_EQ(error_of(one_tensor("U8", "[4294967296,4294967296,0]", 0, 0)),
            "m.st: tensor 'w': shape [4294967296, 4294967296, 0] of U8 overflows 64 bits");
  EXPECT_EQ(error_of(one_tensor("F32", "[2,3]", 0, 20), 20),
            "m.st: tensor 'w': shape [2, 3] of F32 is 24 bytes but data_offsets [0, 20] span 20");
  EXPECT_EQ(error_of(one_tensor("F64", "[]", 0, 4), 4),
            "m.st: tensor 'w': shape [] of F64 is 8 bytes but data_offsets [0, 4] span 4");
  EXPECT_EQ(error_of(one_tensor("I16", "[0]", 0, 2), 2),
            "m.st: tensor 'w': shape [0] of I16 is 0 bytes but data_offsets [0, 2] span 2");
}

// Rule 8: the spans tile the data buffer exactly.
TEST(SafetensorsCorrupt, SpanPastTheEndOfTheData) {
  EXPECT_EQ(error_of(one_tensor("F32", "[2]", 0, 8), 4),
            "m.st: tensor 'w': data_offsets [0, 8] run past the end of the data buffer (4 bytes)");
  EXPECT_EQ(error_of(R"({"a":)" + entry("U8", "[4]", 0, 4) + R"(,"b":)" + entry("U8", "[4]", 4, 8) + "}", 6),
            "m.st: tensor 'b': data_offsets [4, 8] run past the end of the data buffer (6 bytes)");
  // Offsets near 2^64 must not wrap.
  EXPECT_EQ(error_of(R"({"w":{"dtype":"U8","shape":[1],"data_offsets":[18446744073709551615,18446744073709551615]}})"),
            "m.st: tensor 'w': data_offsets [18446744073709551615, 18446744073709551615] run past the end of the data "
            "buffer (0 bytes)");
}

TEST(SafetensorsCorrupt, FirstSpanNotAtZero) {
  EXPECT_EQ(error_of(one_tensor("U8", "[4]", 4, 8), 8),
            "m.st: tensor 'w': the first tensor must start at data offset 0, it starts at 4");
}

TEST(SafetensorsCorrupt, GapBetweenSpans) {
  EXPECT_EQ(error_of(R"({"a":)" + entry("U8", "[4]", 0, 4) + R"(,"b":)" + entry("U8", "[2]", 6, 8) + "}", 8),
            "m.st: tensor 'b': gap of 2 bytes before it (it starts at data offset 6, tensor 'a' ends at 4)");
}

TEST(SafetensorsCorrupt, OverlappingSpans) {
  EXPECT_EQ(error_of(R"({"a":)" + entry("U8", "[4]", 0, 4) + R"(,"b":)" + entry("U8", "[4]", 2, 6) + "}", 6),
            "m.st: tensor 'b' overlaps tensor 'a' (it starts at data offset 2, 'a' ends at 4)");
  // Two names for the same bytes.
  EXPECT_EQ(error_of(R"({"a":)" + entry("U8", "[4]", 0, 4) + R"(,"b":)" + entry("U8", "[4]", 0, 4) + "}", 4),
            "m.st: tensor 'b' overlaps tensor 'a' (it starts at data offset 0, 'a' ends at 4)");
  // An empty tensor inside another's bytes.
  EXPECT_EQ(error_of(R"({"a":)" + entry("U8", "[4]", 0, 4) + R"(,"z":)" + entry("U8", "[0]", 2, 2) + "}", 4),
            "m.st: tensor 'z' overlaps tensor 'a' (it starts at data offset 2, 'a' ends at 4)");
  // Empty tensors at a boundary are fine.
  EXPECT_EQ(error_of(R"({"a":)" + entry("U8", "[4]", 0, 4) + R"(,"y":)" + entry("U8", "[0]", 0, 0) + R"(,"z":)" +
                     entry("U8", "[0]", 4, 4) + "}",
                     4),
            "no error");
}

TEST(SafetensorsCorrupt, TrailingBytesAfterTheLastSpan) {
  const std::string header = R"({"a":)" + entry("U8", "[4]", 0, 4) + "}";
  EXPECT_EQ(error_of(header, 7), "m.st: 3 trailing bytes at file offset " + std::to_string(8 + header.size() + 4) +
                                     ", after the last tensor 'a'");
}

TEST(SafetensorsCorrupt, NoTensorsButData) {
  EXPECT_EQ(error_of("{}", 5), "m.st: no tensors, but the data buffer is not empty (5 trailing bytes at file offset 10)");
  EXPECT_EQ(error_of(R"({"__metadata__":{"k":"v"}}  )", 1),
            "m.st: no tensors, but the data buffer is not empty (1 trailing bytes at file offset 36)");
  EXPECT_EQ(error_of("{}"), "no error");
}

}  // namespace
}  // namespace midhmi::io
