#pragma once
// Reading and writing safetensors files: an 8-byte little-endian header
// length N, N bytes of JSON describing the tensors, then the raw data.
// The reader checks every rule of the container before it hands out a
// single byte of tensor data, so a TensorView never points outside the
// file whatever the header says. Every error is an InputError naming the
// file and what is wrong ("model.safetensors: tensor 'fc1.weight':
// unknown dtype 'F8' (known: ...)"). docs/model-file.md lists the rules.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace midhmi::io {

/// The element types of the safetensors format that midhmi knows.
enum class Dtype { F64, F32, F16, BF16, I64, I32, I16, I8, U64, U32, U16, U8, BOOL };

/// The name used in files ("F32", "BOOL").
std::string_view to_string(Dtype dtype) noexcept;
/// Bytes per element: 8 for F64, 1 for BOOL.
std::size_t element_size(Dtype dtype) noexcept;
/// The dtype of a name used in files; nullopt for an unknown name (case matters).
std::optional<Dtype> parse_dtype(std::string_view name) noexcept;

/// The C++ types that values<T>() reads and the typed add<T>() writes.
template <class T>
concept TensorElement =
    std::same_as<T, float> || std::same_as<T, double> || std::same_as<T, std::int8_t> ||
    std::same_as<T, std::int16_t> || std::same_as<T, std::int32_t> || std::same_as<T, std::int64_t> ||
    std::same_as<T, std::uint8_t> || std::same_as<T, std::uint16_t> || std::same_as<T, std::uint32_t> ||
    std::same_as<T, std::uint64_t> || std::same_as<T, bool>;

/// One tensor of a file. `bytes` are the raw little-endian elements,
/// row-major, not necessarily aligned for the element type.
struct TensorView {
  std::string name;  ///< unique within a file
  Dtype dtype = Dtype::F32;  ///< element type of bytes
  std::vector<std::int64_t> shape;  ///< dimensions; [] for a scalar
  std::span<const std::uint8_t> bytes;  ///< raw little-endian elements, row-major (not necessarily aligned)

  /// Product of the shape (1 for a scalar, 0 when a dimension is 0).
  /// Always valid for a view from a SafetensorsFile; ConfigError for a
  /// hand-made shape with a negative dimension or too many elements.
  std::int64_t numel() const;
};

/// A parsed, fully validated safetensors file held in memory. Copies share
/// the same immutable byte buffer, so views stay valid while any copy lives.
class SafetensorsFile {
 public:
  /// Reads and validates a file; `path` names it in errors.
  static SafetensorsFile read(const std::filesystem::path& path);
  /// The same from bytes in memory; `source` names them in errors. Never
  /// reads outside `bytes` and throws nothing but InputError (and
  /// std::bad_alloc), whatever the bytes are.
  static SafetensorsFile parse(std::vector<std::uint8_t> bytes, std::string source);

  /// The file name (or `source` given to parse()), for messages.
  const std::string& source() const noexcept { return source_; }
  /// The string map `__metadata__`; empty when the file has none.
  const std::map<std::string, std::string>& metadata() const noexcept { return metadata_; }
  /// The tensors in the order of their data in the file (by data offset).
  const std::vector<TensorView>& tensors() const noexcept { return tensors_; }
  /// The tensor called `name`, or nullptr.
  const TensorView* find(std::string_view name) const noexcept;
  /// The tensor called `name`; InputError naming the file and the tensor when absent.
  const TensorView& at(std::string_view name) const;

  /// A tensor's elements converted to T, only where every value of the
  /// file's dtype is exact in T: float from F32, F16, BF16; double from
  /// those and F64; an integer type from any integer dtype whose range it
  /// holds (int64 from I8..I64 and U8..U32); bool from BOOL (bytes 0 or 1).
  /// InputError naming the file, the tensor and the dtype otherwise.
  template <TensorElement T>
  std::vector<T> values(std::string_view name) const;

 private:
  std::string source_;
  std::shared_ptr<const std::vector<std::uint8_t>> bytes_;  // views point into it
  std::map<std::string, std::string> metadata_;
  std::vector<TensorView> tensors_;
  std::map<std::string, std::size_t, std::less<>> index_;  // name -> position in tensors_
};

/// Builds a safetensors file. The same calls give byte-identical output:
/// `__metadata__` first (keys sorted), then the tensors in the order added,
/// both in the header and in the data buffer; the header is padded with
/// spaces to a multiple of 8 bytes so that the data starts aligned.
class SafetensorsWriter {
 public:
  /// Adds a tensor from raw little-endian bytes (copied). ConfigError on a
  /// duplicate or reserved name, a name that is not UTF-8, a negative
  /// dimension, or when bytes.size() is not the shape's size in bytes.
  void add(std::string name, Dtype dtype, std::vector<std::int64_t> shape, std::span<const std::uint8_t> bytes);
  /// Adds a tensor of values: float as F32, double as F64, std::int64_t as
  /// I64, ..., bool as BOOL.
  template <TensorElement T>
  void add(std::string name, std::vector<std::int64_t> shape, std::span<const T> values);
  /// Sets (or replaces) one `__metadata__` entry; ConfigError when either is not UTF-8.
  void set_metadata(std::string key, std::string value);

  /// The serialised file.
  std::vector<std::uint8_t> bytes() const;
  /// Writes bytes() to `path + ".partial"`, then renames it to `path`, so
  /// that a failed write never leaves a half file under the real name.
  /// midhmi::Error naming the file when it cannot be written.
  void write(const std::filesystem::path& path) const;

 private:
  struct Entry {
    std::string name;
    Dtype dtype;
    std::vector<std::int64_t> shape;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Entry> entries_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace midhmi::io
