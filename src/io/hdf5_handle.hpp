#pragma once
// Private to the library: ownership of HDF5 identifiers, the one place where
// HDF5 failures become midhmi exceptions, and the few typed helpers that the
// recording reader and writer share. No public header includes this file, so
// HDF5's headers never reach a consumer's build.
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace midhmi::io::h5 {

/// An owned HDF5 identifier, closed by `Close` when destroyed. Move-only, so
/// that every identifier has exactly one owner and is closed exactly once.
template <herr_t (*Close)(hid_t)>
class Id {
 public:
  Id() noexcept = default;
  explicit Id(hid_t id) noexcept : id_(id) {}
  ~Id() { reset(); }
  Id(Id&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Id& operator=(Id&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;

  hid_t get() const noexcept { return id_; }
  explicit operator bool() const noexcept { return id_ >= 0; }
  /// Closes now, ignoring failure (the destructor's path).
  void reset() noexcept {
    if (id_ >= 0) Close(id_);
    id_ = H5I_INVALID_HID;
  }
  /// Closes now and returns HDF5's status: closing a file is where its last
  /// writes happen, so a writer must see that result.
  herr_t close() noexcept {
    const herr_t status = id_ >= 0 ? Close(id_) : 0;
    id_ = H5I_INVALID_HID;
    return status;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Id<H5Fclose>;
using Group = Id<H5Gclose>;
using Dataset = Id<H5Dclose>;
using Space = Id<H5Sclose>;
using Type = Id<H5Tclose>;
using Attr = Id<H5Aclose>;
using Plist = Id<H5Pclose>;
using Object = Id<H5Oclose>;

/// Turns off HDF5's printing of its error stack while alive and restores
/// what was there before. HDF5 prints to stderr by default; midhmi reports
/// through exceptions instead. The setting is per thread in thread-safe
/// builds, so every entry point takes one.
class QuietErrors {
 public:
  QuietErrors() noexcept {
    H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t old_func_ = nullptr;
  void* old_data_ = nullptr;
};

/// Which file an operation is on, and whether a failure is the file's fault
/// (reading: InputError) or the writer's (writing: midhmi::Error).
struct Where {
  std::string file;
  bool reading = true;
};

/// The most specific message on this thread's HDF5 error stack, e.g.
/// "truncated file: eof = 100, sblock->base_addr = 0, stored_eof = 5000";
/// empty when the stack is empty. Call it right after the failing call:
/// the next HDF5 call clears the stack.
std::string last_error();

/// Throws InputError (reading) or Error (writing):
/// "<file>: <what> (HDF5: <last_error()>)".
[[noreturn]] void fail(const Where& where, const std::string& what);

/// `value` when it is a valid identifier or a non-negative status, else fail().
template <class T>
T check(T value, const Where& where, const std::string& what) {
  if (value < 0) fail(where, what);
  return value;
}

// --- Writing -------------------------------------------------------------

/// Scalar attributes on an object: strings as variable-length UTF-8 (what
/// h5py returns as `str` and MATLAB as char).
void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, std::string_view value,
                const Where& where);
void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, double value, const Where& where);
void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, std::int32_t value,
                const Where& where);
/// A 1-D attribute of variable-length UTF-8 strings (h5py: an array of `str`).
void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, const std::vector<std::string>& values,
                const Where& where);

Group create_group(hid_t parent, const std::string& parent_path, const std::string& name, const Where& where);

/// How a new dataset is stored.
struct DatasetSpec {
  hid_t file_type = H5I_INVALID_HID;  ///< a predefined type, e.g. H5T_IEEE_F64LE (not owned)
  std::vector<hsize_t> dims;          ///< current size; dims[0] is the sample (row) axis
  hsize_t chunk_rows = 0;             ///< 0: contiguous, fixed size; else chunked and extendible along rows
  const void* fill = nullptr;         ///< fill value, or null for HDF5's default (zero)
  hid_t fill_type = H5I_INVALID_HID;  ///< the memory type of *fill, e.g. H5T_NATIVE_DOUBLE
};
Dataset create_dataset(hid_t parent, const std::string& path, const std::string& name, const DatasetSpec& spec,
                       const Where& where);

/// Writes `rows` rows starting at row `first` from row-major `data` in
/// memory type `mem_type`; the dataset must already be that large.
void write_rows(hid_t dataset, const std::string& path, hsize_t first, hsize_t rows, hid_t mem_type, const void* data,
                const Where& where);

// --- Reading -------------------------------------------------------------

/// Whether `name` is a link in `parent` (false for a dangling or odd name).
bool has_link(hid_t parent, const std::string& name);
/// The object's kind: H5I_GROUP, H5I_DATASET, ...; H5I_BADID when it cannot be opened.
H5I_type_t object_kind(hid_t parent, const std::string& name);

/// The names of a group's links, in name order.
std::vector<std::string> link_names(hid_t group, const std::string& path, const Where& where);

/// What a dataset or attribute holds, for checks and messages.
struct TypeInfo {
  H5T_class_t cls = H5T_NO_CLASS;
  std::size_t size = 0;
  bool is_signed = false;
  bool is_vlen_string = false;
  /// "float32", "int64", "string", "compound", ... as numpy would say.
  std::string describe() const;
  bool is_float(std::size_t bytes) const noexcept { return cls == H5T_FLOAT && size == bytes; }
  bool is_integer() const noexcept { return cls == H5T_INTEGER && size <= 8; }
};
TypeInfo type_info(hid_t type);

/// "[4000, 64]" for messages.
std::string shape_string(const std::vector<hsize_t>& dims);

/// A scalar attribute, or nullopt when absent. InputError when it has
/// another type or is not scalar; `what` names it in messages ("attribute
/// '/emg/rate_hz'"). Numbers accept any integer or float type.
std::optional<std::string> read_string_attr(hid_t obj, const std::string& name, const std::string& what,
                                            const Where& where);
std::optional<double> read_number_attr(hid_t obj, const std::string& name, const std::string& what, const Where& where);
std::optional<std::int64_t> read_integer_attr(hid_t obj, const std::string& name, const std::string& what,
                                              const Where& where);
std::optional<std::vector<std::string>> read_string_array_attr(hid_t obj, const std::string& name,
                                                               const std::string& what, const Where& where);

/// Reads rows [0, rows) of a dataset into row-major `out` (which holds
/// rows * product(dims[1:]) elements) as `mem_type`.
void read_rows(hid_t dataset, const std::string& path, hsize_t rows, hid_t mem_type, void* out, const Where& where);

/// InputError when any stored chunk (or the contiguous block) holding rows
/// [0, rows) lies past the end of the file. A file whose writer was cut off
/// is opened without HDF5's end-of-file check (SWMR read), and the file
/// driver silently reads zeros past the end: this check turns that into an
/// error instead of wrong data. So is an unfiltered chunk whose stored size
/// is not its shape's (the shape would size the allocation).
///
/// Returns how many rows the file stores at most (stored chunks times their
/// rows): a damaged file may declare far more, and nothing may be allocated
/// for rows that are not there.
hsize_t check_storage_in_file(hid_t dataset, const std::string& path, hsize_t rows, std::uintmax_t file_size,
                              const Where& where);

}  // namespace midhmi::io::h5

// --- Sample checks shared by the reader, the validator and the writer -----
// They live here because the three must word their messages alike.
namespace midhmi::io::checks {

/// InputError for the first value that is not finite:
/// "<source>: stream '<stream>': <dataset>[row, col] is nan" (or
/// "<dataset>[row]" when `matrix` is false), rows counted from `first_row`.
void finite(const std::string& source, std::string_view stream, std::string_view dataset, const double* data,
            std::size_t rows, std::size_t cols, bool matrix, std::size_t first_row = 0);
void finite(const std::string& source, std::string_view stream, std::string_view dataset, const float* data,
            std::size_t rows, std::size_t cols, bool matrix, std::size_t first_row = 0);

/// InputError unless `t` is finite and strictly increasing, continuing
/// from `previous` (the last timestamp before t[0], if any):
/// "<source>: stream '<stream>': t[120] = 0.3 does not increase (t[119] = 0.3)".
void increasing(const std::string& source, std::string_view stream, std::string_view dataset, const double* t,
                std::size_t n, std::size_t first_row = 0, std::optional<double> previous = std::nullopt);

/// InputError unless rate_hz is finite and > 0.
void rate(const std::string& source, std::string_view stream, double rate_hz);

}  // namespace midhmi::io::checks
