// Round trips, the exact bytes of written files, hand-made files, and
// values<T>() conversions. safetensors_corrupt_test.cpp has the rejected files.
#include "midhmi/io/safetensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "midhmi/core/error.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

namespace midhmi::io {
namespace {

using Bytes = std::vector<std::uint8_t>;

// An 8-byte little-endian length, the header text, then the data.
Bytes file_bytes(std::string_view header, const Bytes& data = {}) {
  Bytes out;
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(std::uint64_t(header.size()) >> (8 * i)));
  out.insert(out.end(), header.begin(), header.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

template <class T>
Bytes raw(std::initializer_list<T> values) {
  Bytes out(values.size() * sizeof(T));
  std::memcpy(out.data(), std::data(values), out.size());
  return out;
}

std::string as_string(const Bytes& b) { return std::string(b.begin(), b.end()); }

// An initializer list is contiguous even for bool, unlike std::vector<bool>.
template <class T>
void add_list(SafetensorsWriter& w, const std::string& name, std::initializer_list<T> values) {
  w.add<T>(name, {static_cast<std::int64_t>(values.size())}, std::span<const T>(values.begin(), values.size()));
}

TEST(Dtype, NamesSizesAndParsing) {
  const std::vector<std::pair<Dtype, std::size_t>> all = {
      {Dtype::F64, 8}, {Dtype::F32, 4}, {Dtype::F16, 2}, {Dtype::BF16, 2}, {Dtype::I64, 8},
      {Dtype::I32, 4}, {Dtype::I16, 2}, {Dtype::I8, 1},  {Dtype::U64, 8},  {Dtype::U32, 4},
      {Dtype::U16, 2}, {Dtype::U8, 1},  {Dtype::BOOL, 1}};
  for (const auto& [d, size] : all) {
    EXPECT_EQ(element_size(d), size) << to_string(d);
    EXPECT_EQ(parse_dtype(to_string(d)), d);
  }
  EXPECT_EQ(to_string(Dtype::BF16), "BF16");
  EXPECT_EQ(to_string(Dtype::BOOL), "BOOL");
  EXPECT_EQ(parse_dtype("f32"), std::nullopt);
  EXPECT_EQ(parse_dtype("F8_E4M3"), std::nullopt);
  EXPECT_EQ(parse_dtype(""), std::nullopt);
}

TEST(Safetensors, RoundTripsEveryDtype) {
  SafetensorsWriter w;
  add_list<double>(w, "f64", {1.0 / 3.0, -0.0, std::numeric_limits<double>::max()});
  add_list<float>(w, "f32", {1.5f, -2.25f, std::numeric_limits<float>::denorm_min()});
  add_list<std::int64_t>(w, "i64", {std::numeric_limits<std::int64_t>::min(), -1, 7});
  add_list<std::int32_t>(w, "i32", {std::numeric_limits<std::int32_t>::min(), 0, 123456});
  add_list<std::int16_t>(w, "i16", {-32768, 32767});
  add_list<std::int8_t>(w, "i8", {-128, 5, 127});
  add_list<std::uint64_t>(w, "u64", {std::numeric_limits<std::uint64_t>::max(), 1});
  add_list<std::uint32_t>(w, "u32", {4000000000u, 2});
  add_list<std::uint16_t>(w, "u16", {65535, 3});
  add_list<std::uint8_t>(w, "u8", {255, 0, 9});
  add_list<bool>(w, "bool", {true, false, true});
  w.add("f16", Dtype::F16, {2}, raw<std::uint16_t>({0x3c00, 0xc000}));   // 1, -2
  w.add("bf16", Dtype::BF16, {2}, raw<std::uint16_t>({0x3f80, 0x4049}));  // 1, 3.140625

  const auto f = SafetensorsFile::parse(w.bytes(), "all.st");
  ASSERT_EQ(f.tensors().size(), 13u);
  EXPECT_EQ(f.values<double>("f64"), (std::vector<double>{1.0 / 3.0, -0.0, std::numeric_limits<double>::max()}));
  EXPECT_TRUE(std::signbit(f.values<double>("f64")[1]));
  EXPECT_EQ(f.values<float>("f32"), (std::vector<float>{1.5f, -2.25f, std::numeric_limits<float>::denorm_min()}));
  EXPECT_EQ(f.values<std::int64_t>("i64"), (std::vector<std::int64_t>{std::numeric_limits<std::int64_t>::min(), -1, 7}));
  EXPECT_EQ(f.values<std::int32_t>("i32"), (std::vector<std::int32_t>{std::numeric_limits<std::int32_t>::min(), 0, 123456}));
  EXPECT_EQ(f.values<std::int16_t>("i16"), (std::vector<std::int16_t>{-32768, 32767}));
  EXPECT_EQ(f.values<std::int8_t>("i8"), (std::vector<std::int8_t>{-128, 5, 127}));
  EXPECT_EQ(f.values<std::uint64_t>("u64"), (std::vector<std::uint64_t>{std::numeric_limits<std::uint64_t>::max(), 1}));
  EXPECT_EQ(f.values<std::uint32_t>("u32"), (std::vector<std::uint32_t>{4000000000u, 2}));
  EXPECT_EQ(f.values<std::uint16_t>("u16"), (std::vector<std::uint16_t>{65535, 3}));
  EXPECT_EQ(f.values<std::uint8_t>("u8"), (std::vector<std::uint8_t>{255, 0, 9}));
  EXPECT_EQ(f.values<bool>("bool"), (std::vector<bool>{true, false, true}));
  EXPECT_EQ(f.values<float>("f16"), (std::vector<float>{1.0f, -2.0f}));
  EXPECT_EQ(f.values<float>("bf16"), (std::vector<float>{1.0f, 3.140625f}));

  // Data order is insertion order, each dtype and shape as written.
  const std::vector<std::pair<std::string, Dtype>> order = {
      {"f64", Dtype::F64}, {"f32", Dtype::F32}, {"i64", Dtype::I64}, {"i32", Dtype::I32}, {"i16", Dtype::I16},
      {"i8", Dtype::I8},   {"u64", Dtype::U64}, {"u32", Dtype::U32}, {"u16", Dtype::U16}, {"u8", Dtype::U8},
      {"bool", Dtype::BOOL}, {"f16", Dtype::F16}, {"bf16", Dtype::BF16}};
  for (std::size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(f.tensors()[i].name, order[i].first);
    EXPECT_EQ(f.tensors()[i].dtype, order[i].second);
    EXPECT_EQ(f.tensors()[i].bytes.size(), static_cast<std::size_t>(f.tensors()[i].numel()) * element_size(order[i].second));
  }
  EXPECT_EQ(f.at("u32").shape, (std::vector<std::int64_t>{2}));
  EXPECT_TRUE(f.metadata().empty());
}

TEST(Safetensors, RoundTripsEmptyTensorsScalarsAndShapes) {
  SafetensorsWriter w;
  const std::vector<float> none;
  const std::vector<double> one = {-7.5};
  const std::vector<std::int32_t> grid = {1, 2, 3, 4, 5, 6};
  w.add<float>("empty", {2, 0, 3}, none);
  w.add<double>("scalar", {}, one);
  w.add<std::int32_t>("grid", {2, 3}, grid);
  w.add<float>("empty_too", {0}, none);

  const auto f = SafetensorsFile::parse(w.bytes(), "shapes.st");
  const TensorView& empty = f.at("empty");
  EXPECT_EQ(empty.shape, (std::vector<std::int64_t>{2, 0, 3}));
  EXPECT_EQ(empty.numel(), 0);
  EXPECT_TRUE(empty.bytes.empty());
  EXPECT_TRUE(f.values<float>("empty").empty());
  const TensorView& scalar = f.at("scalar");
  EXPECT_TRUE(scalar.shape.empty());
  EXPECT_EQ(scalar.numel(), 1);
  EXPECT_EQ(f.values<double>("scalar"), one);
  EXPECT_EQ(f.at("grid").shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(f.at("grid").numel(), 6);
  EXPECT_EQ(f.values<std::int32_t>("grid"), grid);
  EXPECT_EQ(f.at("empty_too").numel(), 0);
  // Zero-size tensors sit at the same data offset as a neighbour: order by (begin, end), then name.
  ASSERT_EQ(f.tensors().size(), 4u);
  EXPECT_EQ(f.tensors()[0].name, "empty");
  EXPECT_EQ(f.tensors()[1].name, "scalar");
  EXPECT_EQ(f.tensors()[2].name, "grid");
  EXPECT_EQ(f.tensors()[3].name, "empty_too");
}

TEST(Safetensors, RoundTripsMetadata) {
  SafetensorsWriter w;
  w.set_metadata("midhmi", R"({"format": 1, "networks": {}})");
  w.set_metadata("note", "quotes \" backslash \\ newline \n and UTF-8 \xc3\xa9");
  w.set_metadata("note", "replaced");
  w.set_metadata("empty", "");
  const auto f = SafetensorsFile::parse(w.bytes(), "meta.st");
  EXPECT_EQ(f.metadata(), (std::map<std::string, std::string>{
                              {"empty", ""}, {"midhmi", R"({"format": 1, "networks": {}})"}, {"note", "replaced"}}));
  EXPECT_TRUE(f.tensors().empty());

  SafetensorsWriter u;
  u.set_metadata("k", "quotes \" backslash \\ newline \n tab \t UTF-8 \xc3\xa9 \xe2\x82\xac");
  EXPECT_EQ(SafetensorsFile::parse(u.bytes(), "u.st").metadata().at("k"),
            "quotes \" backslash \\ newline \n tab \t UTF-8 \xc3\xa9 \xe2\x82\xac");
}

TEST(Safetensors, WritesTheExactBytesOfTheFormat) {
  SafetensorsWriter w;
  const std::vector<float> v = {1.0f, -2.0f};
  w.add<float>("a", {2}, v);
  w.set_metadata("format", "pt");
  // Metadata first, then tensors in insertion order, compact JSON, padded with spaces to a multiple of 8.
  const std::string json = R"({"__metadata__":{"format":"pt"},"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]}})";
  ASSERT_EQ(json.size(), 85u);
  const std::string header = json + std::string(3, ' ');
  const Bytes expected = file_bytes(header, {0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0xc0});
  EXPECT_EQ(expected[0], 88);
  EXPECT_EQ(w.bytes(), expected);

  // Nothing at all: an empty object padded to 8 bytes and no data.
  EXPECT_EQ(SafetensorsWriter().bytes(), file_bytes("{}      "));
  EXPECT_TRUE(SafetensorsFile::parse(SafetensorsWriter().bytes(), "none.st").tensors().empty());
}

TEST(Safetensors, SameContentGivesByteIdenticalFiles) {
  const auto make = [] {
    SafetensorsWriter w;
    const std::vector<float> a = {1, 2, 3};
    const std::vector<std::int64_t> b = {42};
    w.set_metadata("z", "last");
    w.set_metadata("a", "first");
    w.add<float>("weight", {3}, a);
    w.add<std::int64_t>("num_batches_tracked", {}, b);
    return w;
  };
  const Bytes first = make().bytes();
  EXPECT_EQ(first, make().bytes());
  EXPECT_EQ((first[0] | first[1] << 8) % 8, 0);

  midhmi::test::TempDir dir("safetensors");
  make().write(dir / "m.safetensors");
  EXPECT_EQ(midhmi::test::read_file(dir / "m.safetensors"), as_string(first));
  EXPECT_FALSE(std::filesystem::exists(dir / "m.safetensors.partial"));
  // A second write replaces the file.
  make().write(dir / "m.safetensors");
  EXPECT_EQ(midhmi::test::read_file(dir / "m.safetensors"), as_string(first));

  const auto f = SafetensorsFile::read(dir / "m.safetensors");
  EXPECT_EQ(f.source(), (dir / "m.safetensors").string());
  EXPECT_EQ(f.values<float>("weight"), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(f.values<std::int64_t>("num_batches_tracked"), (std::vector<std::int64_t>{42}));
  EXPECT_EQ(f.metadata().at("a"), "first");
}

TEST(Safetensors, FailedWriteLeavesNoFileUnderTheRealName) {
  midhmi::test::TempDir dir("safetensors");
  SafetensorsWriter w;
  const std::vector<float> v = {1};
  w.add<float>("x", {1}, v);
  // The target is a non-empty directory: the rename fails after the partial file was written.
  std::filesystem::create_directories(dir / "busy" / "inside");
  try {
    w.write(dir / "busy");
    FAIL() << "no error";
  } catch (const InputError&) {
    FAIL() << "a write failure is not an input error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "busy").string() + ": cannot move"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_directory(dir / "busy" / "inside"));
  EXPECT_FALSE(std::filesystem::exists(dir / "busy.partial"));
  // A folder that does not exist: nothing is created.
  EXPECT_THROW(w.write(dir / "missing" / "m.st"), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

TEST(Safetensors, ReadsAHandWrittenFile) {
  // Written by hand: keys out of data order, a metadata map, trailing spaces.
  const std::string header =
      R"({"b":{"dtype":"I16","shape":[2],"data_offsets":[8,12]},)"
      R"("__metadata__":{"format":"pt","midhmi":"{\"format\": 1}"},)"
      R"("a":{"shape":[2,1],"data_offsets":[0,8],"dtype":"F32"},)"
      R"("c":{"dtype":"BOOL","shape":[],"data_offsets":[12,13]}}    )";
  const Bytes data = {0x00, 0x00, 0xc0, 0x3f,  // 1.5f
                      0x00, 0x00, 0x00, 0xc0,  // -2.0f
                      0xff, 0xff, 0x02, 0x01,  // int16 -1, 258
                      0x01};                   // true
  const auto f = SafetensorsFile::parse(file_bytes(header, data), "hand.st");
  EXPECT_EQ(f.source(), "hand.st");
  ASSERT_EQ(f.tensors().size(), 3u);
  EXPECT_EQ(f.tensors()[0].name, "a");  // data order
  EXPECT_EQ(f.tensors()[1].name, "b");
  EXPECT_EQ(f.tensors()[2].name, "c");
  EXPECT_EQ(f.at("a").dtype, Dtype::F32);
  EXPECT_EQ(f.at("a").shape, (std::vector<std::int64_t>{2, 1}));
  EXPECT_EQ(f.values<float>("a"), (std::vector<float>{1.5f, -2.0f}));
  EXPECT_EQ(f.values<double>("a"), (std::vector<double>{1.5, -2.0}));
  EXPECT_EQ(f.values<std::int16_t>("b"), (std::vector<std::int16_t>{-1, 258}));
  EXPECT_EQ(f.values<std::int64_t>("b"), (std::vector<std::int64_t>{-1, 258}));
  EXPECT_EQ(f.values<bool>("c"), (std::vector<bool>{true}));
  EXPECT_EQ(f.at("c").bytes.data(), f.at("a").bytes.data() + 12);
  EXPECT_EQ(f.metadata(), (std::map<std::string, std::string>{{"format", "pt"}, {"midhmi", R"({"format": 1})"}}));
  EXPECT_EQ(f.find("zzz"), nullptr);
  EXPECT_EQ(f.find("b"), &f.at("b"));
}

TEST(Safetensors, ConvertsHalfAndBfloat16Exactly) {
  const Bytes half = raw<std::uint16_t>({0x3c00, 0xc000, 0x7bff, 0x0001, 0x03ff, 0x8000, 0x7c00, 0xfc00, 0x3555});
  const Bytes bf = raw<std::uint16_t>({0x3f80, 0xc049, 0x0001, 0x7f80, 0x7fc0});
  SafetensorsWriter w;
  w.add("h", Dtype::F16, {9}, half);
  w.add("b", Dtype::BF16, {5}, bf);
  w.add("nan", Dtype::F16, {1}, raw<std::uint16_t>({0x7e00}));
  const auto f = SafetensorsFile::parse(w.bytes(), "half.st");
  const auto h = f.values<float>("h");
  EXPECT_EQ(h[0], 1.0f);
  EXPECT_EQ(h[1], -2.0f);
  EXPECT_EQ(h[2], 65504.0f);                  // largest half
  EXPECT_EQ(h[3], std::ldexp(1.0f, -24));     // smallest subnormal
  EXPECT_EQ(h[4], std::ldexp(1023.0f, -24));  // largest subnormal
  EXPECT_EQ(h[5], 0.0f);
  EXPECT_TRUE(std::signbit(h[5]));
  EXPECT_EQ(h[6], std::numeric_limits<float>::infinity());
  EXPECT_EQ(h[7], -std::numeric_limits<float>::infinity());
  EXPECT_EQ(h[8], 0.333251953125f);
  EXPECT_TRUE(std::isnan(f.values<float>("nan")[0]));
  EXPECT_EQ(f.values<double>("h")[2], 65504.0);
  const auto b = f.values<float>("b");
  EXPECT_EQ(b[0], 1.0f);
  EXPECT_EQ(b[1], -3.140625f);
  EXPECT_EQ(b[2], std::bit_cast<float>(std::uint32_t{0x00010000}));
  EXPECT_EQ(b[3], std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(b[4]));
}

TEST(Safetensors, ValuesWidenWithoutLoss) {
  SafetensorsWriter w;
  const std::vector<std::int32_t> i32 = {-5, 2147483647};
  const std::vector<std::uint32_t> u32 = {4294967295u};
  const std::vector<std::uint8_t> u8 = {200};
  const std::vector<std::int8_t> i8 = {-100};
  const std::vector<float> f32 = {0.1f};
  w.add<std::int32_t>("i32", {2}, i32);
  w.add<std::uint32_t>("u32", {1}, u32);
  w.add<std::uint8_t>("u8", {1}, u8);
  w.add<std::int8_t>("i8", {1}, i8);
  w.add<float>("f32", {1}, f32);
  const auto f = SafetensorsFile::parse(w.bytes(), "w.st");
  EXPECT_EQ(f.values<std::int64_t>("i32"), (std::vector<std::int64_t>{-5, 2147483647}));
  EXPECT_EQ(f.values<std::int64_t>("u32"), (std::vector<std::int64_t>{4294967295}));
  EXPECT_EQ(f.values<std::uint64_t>("u32"), (std::vector<std::uint64_t>{4294967295u}));
  EXPECT_EQ(f.values<std::int16_t>("u8"), (std::vector<std::int16_t>{200}));
  EXPECT_EQ(f.values<std::uint16_t>("u8"), (std::vector<std::uint16_t>{200}));
  EXPECT_EQ(f.values<std::int32_t>("i8"), (std::vector<std::int32_t>{-100}));
  EXPECT_EQ(f.values<double>("f32"), (std::vector<double>{double(0.1f)}));
}

std::string values_error(const SafetensorsFile& f, auto read) {
  return test::thrown_message([&] { read(f); }, "no error");
}

TEST(Safetensors, ValuesRefuseLossyOrMeaninglessConversions) {
  SafetensorsWriter w;
  const std::vector<double> f64 = {0.1};
  const std::vector<std::int64_t> i64 = {1};
  const std::vector<std::uint64_t> u64 = {1};
  const std::vector<std::int8_t> i8 = {-1};
  const std::vector<float> f32 = {1};
  w.add<double>("f64", {1}, f64);
  w.add<std::int64_t>("i64", {1}, i64);
  w.add<std::uint64_t>("u64", {1}, u64);
  w.add<std::int8_t>("i8", {1}, i8);
  w.add<float>("f32", {1}, f32);
  w.add("flags", Dtype::BOOL, {3}, Bytes{1, 0, 7});
  const auto f = SafetensorsFile::parse(w.bytes(), "v.st");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<float>("f64"); }),
            "v.st: tensor 'f64': F64 cannot be read as float (float reads F32, F16, BF16)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<double>("i64"); }),
            "v.st: tensor 'i64': I64 cannot be read as double (double reads F64, F32, F16, BF16)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<std::int32_t>("i64"); }),
            "v.st: tensor 'i64': I64 cannot be read as int32 (int32 reads I32, I16, I8, U16, U8)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<std::int64_t>("u64"); }),
            "v.st: tensor 'u64': U64 cannot be read as int64 (int64 reads I64, I32, I16, I8, U32, U16, U8)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<std::uint64_t>("i8"); }),
            "v.st: tensor 'i8': I8 cannot be read as uint64 (uint64 reads U64, U32, U16, U8)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<std::int64_t>("f32"); }),
            "v.st: tensor 'f32': F32 cannot be read as int64 (int64 reads I64, I32, I16, I8, U32, U16, U8)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<bool>("i8"); }),
            "v.st: tensor 'i8': I8 cannot be read as bool (bool reads BOOL)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<std::uint8_t>("flags"); }),
            "v.st: tensor 'flags': BOOL cannot be read as uint8 (uint8 reads U8)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<bool>("flags"); }),
            "v.st: tensor 'flags': BOOL element 2 is 7, not 0 or 1");
  EXPECT_EQ(values_error(f, [](auto& g) { g.template values<float>("absent"); }),
            "v.st: no tensor 'absent' (the file has 6 tensors)");
  EXPECT_EQ(values_error(f, [](auto& g) { g.at("absent"); }), "v.st: no tensor 'absent' (the file has 6 tensors)");
}

TEST(Safetensors, CopiesShareTheBuffer) {
  SafetensorsWriter w;
  const std::vector<float> v = {4, 5};
  w.add<float>("x", {2}, v);
  std::optional<SafetensorsFile> original = SafetensorsFile::parse(w.bytes(), "c.st");
  const SafetensorsFile copy = *original;
  original.reset();
  EXPECT_EQ(copy.values<float>("x"), v);
  EXPECT_EQ(copy.at("x").bytes.size(), 8u);
}

std::string writer_error(auto call) {
  try {
    SafetensorsWriter w;
    const std::vector<float> one = {1};
    w.add<float>("taken", {1}, one);
    call(w);
  } catch (const InputError& e) {
    return std::string("input error: ") + e.what();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SafetensorsWriter, RejectsBadTensors) {
  const Bytes four(4, 0);
  EXPECT_EQ(writer_error([&](auto& w) { w.add("taken", Dtype::F32, {1}, four); }),
            "safetensors writer: tensor 'taken': added twice");
  EXPECT_EQ(writer_error([&](auto& w) { w.add("__metadata__", Dtype::F32, {1}, four); }),
            "safetensors writer: tensor '__metadata__': the name is reserved for the metadata");
  EXPECT_EQ(writer_error([&](auto& w) { w.add("n", Dtype::F32, {2, -1}, four); }),
            "safetensors writer: tensor 'n': shape [2, -1] has a negative dimension");
  EXPECT_EQ(writer_error([&](auto& w) { w.add("s", Dtype::F32, {2}, four); }),
            "safetensors writer: tensor 's': shape [2] of F32 is 8 bytes, got 4");
  EXPECT_EQ(writer_error([&](auto& w) { w.add("s", Dtype::F64, {}, four); }),
            "safetensors writer: tensor 's': shape [] of F64 is 8 bytes, got 4");
  EXPECT_EQ(writer_error([&](auto& w) { w.add("o", Dtype::F32, {4294967296, 4294967296, 0}, Bytes{}); }),
            "safetensors writer: tensor 'o': shape [4294967296, 4294967296, 0] overflows 64 bits");
  EXPECT_EQ(writer_error([&](auto& w) { w.add("bad\xff", Dtype::F32, {1}, four); }),
            "safetensors writer: tensor name 'bad\xff' is not valid UTF-8");
  EXPECT_EQ(writer_error([&](auto& w) { w.set_metadata("k", "\xc3"); }),
            "safetensors writer: metadata value of 'k' is not valid UTF-8");
  EXPECT_EQ(writer_error([&](auto& w) { w.set_metadata("\x80", "v"); }),
            "safetensors writer: metadata key '\x80' is not valid UTF-8");
  // A failed add leaves the writer as it was.
  SafetensorsWriter w;
  EXPECT_THROW(w.add("s", Dtype::F32, {2}, four), ConfigError);
  EXPECT_EQ(w.bytes(), SafetensorsWriter().bytes());
}

TEST(Safetensors, ReadNamesTheFile) {
  midhmi::test::TempDir dir("safetensors");
  try {
    SafetensorsFile::read(dir / "absent.st");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "absent.st").string() + ": cannot open file");
  }
  try {
    SafetensorsFile::read(dir.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() + ": not a regular file");
  }
  midhmi::test::write_file(dir / "short.st", "abc");
  try {
    SafetensorsFile::read(dir / "short.st");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "short.st").string() + ": file is 3 bytes, too short for the 8-byte header length");
  }
}

// Every prefix of a valid file, and random damage to it, is rejected with an
// InputError or read; nothing else may happen (the sanitizer build checks
// that no byte outside the buffer is touched).
TEST(Safetensors, DamagedFilesOnlyEverThrowInputError) {
  SafetensorsWriter w;
  const std::vector<float> a = {1, 2, 3, 4};
  const std::vector<std::int64_t> b = {9};
  w.set_metadata("k", "v");
  w.add<float>("a", {2, 2}, a);
  w.add<std::int64_t>("b", {}, b);
  const Bytes good = w.bytes();
  const std::size_t header_len = good[0] | std::size_t(good[1]) << 8;
  for (std::size_t len = 0; len < good.size(); ++len) {
    EXPECT_THROW(SafetensorsFile::parse(Bytes(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(len)), "p.st"),
                 InputError)
        << "prefix of " << len << " bytes";
  }
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pos(0, good.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::string alphabet = "{}[],:\"0123456789-. eE_abdfhlnoprstuFIUB";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  int read_back = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes bad = good;
    const int edits = 1 + trial % 3;
    for (int k = 0; k < edits; ++k) {
      // Mostly JSON-ish characters inside the header, sometimes any byte anywhere.
      if (trial % 4 == 0) bad[pos(rng)] = static_cast<std::uint8_t>(byte(rng));
      else bad[8 + pos(rng) % header_len] = static_cast<std::uint8_t>(alphabet[pick(rng)]);
    }
    try {
      const auto f = SafetensorsFile::parse(bad, "d.st");
      for (const auto& t : f.tensors()) {
        ASSERT_GE(t.bytes.data(), f.tensors().front().bytes.data());
        ASSERT_EQ(t.bytes.size(), static_cast<std::size_t>(t.numel()) * element_size(t.dtype));
      }
      ++read_back;
    } catch (const InputError&) {
    }
  }
  EXPECT_GT(read_back, 0);  // some edits only touch data bytes or padding
}

}  // namespace
}  // namespace midhmi::io
