// read_recording(): open, check every dtype and shape against the format,
// load, then validate the values (recording_validate.cpp).
//
// A file whose writer did not close it is still marked "open for writing"
// in its superblock. Such a file is opened as an SWMR reader would open it
// (HDF5 refuses a plain open), and every stream is cut to the rows that all
// of its datasets hold, each cut reported as a warning; see
// recording_writer.cpp for why that prefix is exactly what was flushed.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <type_traits>

#include "hdf5_global_heap.hpp"
#include "hdf5_handle.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi::io {
namespace {

constexpr std::array<const char*, 7> kStreams{"emg", "hand_imu", "forearm_imu", "force", "mocap", "labels", "truth"};

// A stream's group name in a file of `version`: version 1 called the IMUs
// imu_hand and imu_forearm (before every part of midhmi used one name).
std::string group_name(const std::string& stream, std::int64_t version) {
  if (version == 1 && stream == "hand_imu") return "imu_hand";
  if (version == 1 && stream == "forearm_imu") return "imu_forearm";
  return stream;
}

// What the superblock says, read by hand: HDF5 has no call that tells
// whether a file was closed before opening it.
struct Superblock {
  bool found = false;
  bool open_for_write = false;  // opened for writing and not closed since
  bool swmr = false;            // ... by an SWMR writer
  std::uintmax_t end = 0;       // where the file ends by its own account (0: not known)
  int length_size = 8;          // "size of lengths", bytes
};

std::uintmax_t little_endian(const unsigned char* p, int bytes) {
  std::uintmax_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

Superblock probe(const std::filesystem::path& path, std::uintmax_t size) {
  // The signature is at byte 0, or after a user block at 512, 1024, 2048, ...
  static constexpr unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  std::ifstream f(path, std::ios::binary);
  Superblock sb;
  for (std::uintmax_t at = 0; at + 12 <= size; at = at == 0 ? 512 : 2 * at) {
    unsigned char head[44] = {};
    f.clear();
    f.seekg(std::streamoff(at));
    f.read(reinterpret_cast<char*>(head), sizeof head);
    if (f.gcount() < 12 || std::memcmp(head, kSignature, 8) != 0) continue;
    sb.found = true;
    // Superblock version 3 (the SWMR format) keeps "file consistency
    // flags" in byte 11: bit 0 open for writing, bit 2 open for SWMR writing.
    sb.open_for_write = head[8] >= 3 && (head[11] & 0x05) != 0;
    sb.swmr = head[8] >= 3 && (head[11] & 0x04) != 0;
    // Versions 2 and 3 go on with the base address, the extension's address
    // and the end-of-file address, each `offsets` bytes long.
    const int offsets = head[8] >= 2 ? head[9] : head[13];
    sb.length_size = head[8] >= 2 ? head[10] : head[14];
    if (head[8] >= 2 && (offsets == 4 || offsets == 8) && f.gcount() >= 12 + 3 * offsets)
      sb.end = little_endian(head + 12, offsets) + little_endian(head + 12 + 2 * offsets, offsets);
    break;
  }
  return sb;
}

enum class Dtype { f64, f32, integer };

const char* name_of(Dtype d) {
  switch (d) {
    case Dtype::f64:
      return "float64";
    case Dtype::f32:
      return "float32";
    default:
      return "an integer type";
  }
}

// One dataset of a stream, opened and checked against the format.
struct Col {
  std::string name;  // "data", "series/x"
  std::string path;  // "/emg/data"
  h5::Dataset ds;
  std::vector<hsize_t> dims;
  hsize_t rows() const { return dims.empty() ? 0 : dims[0]; }
  hsize_t width() const { return dims.size() == 2 ? dims[1] : 1; }
};

class Reader {
 public:
  Reader(const std::filesystem::path& path, std::vector<std::string>* warnings)
      : where_{path.string(), true}, warnings_(warnings) {}

  Recording read(const std::filesystem::path& path) {
    open(path);
    Recording r;
    read_root(r);
    if (auto g = group("emg")) r.emg = read_emg(g.get());
    for (auto [stream, imu] : {std::pair{"hand_imu", &r.hand_imu}, std::pair{"forearm_imu", &r.forearm_imu}}) {
      const std::string name = group_name(stream, version_);  // messages name the group as the file has it
      if (auto g = group(name)) *imu = read_imu(g.get(), name);
    }
    if (auto g = group("force")) r.force = read_force(g.get());
    if (auto g = group("mocap")) r.mocap = read_mocap(g.get());
    if (auto g = group("labels")) r.labels = read_labels(g.get());
    if (auto g = group("truth")) r.truth = read_truth(g.get());
    for (const auto& name : h5::link_names(file_.get(), "/", where_)) {
      const bool known = std::any_of(kStreams.begin(), kStreams.end(), [&](const char* s) { return group_name(s, version_) == name; });
      if (!known) warn("ignored '/" + name + "' (not a stream of format version " + std::to_string(version_) + ")");
    }
    validate_recording(r, path);
    return r;
  }

 private:
  h5::Where where_;
  std::vector<std::string>* warnings_;
  h5::File file_;
  bool cut_ = false;  // the writer did not close the file
  std::int64_t version_ = kRecordingVersion;  // the file's
  std::uintmax_t size_ = 0;

  const std::string& src() const { return where_.file; }
  [[noreturn]] void bad(const std::string& what) const { throw InputError(src() + ": " + what); }
  void warn(const std::string& what) {
    if (warnings_) warnings_->push_back(src() + ": " + what);
  }

  void open(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) bad("cannot open file (no such file)");
    size_ = std::filesystem::file_size(path, ec);
    if (ec) bad("cannot open file (" + ec.message() + ")");
    const Superblock sb = probe(path, size_);
    if (!sb.found) bad("not an HDF5 file (no HDF5 signature)");
    if (sb.open_for_write && !sb.swmr)
      bad("the file is open for writing elsewhere, or its writer died before its first flush: it is not "
          "readable before it is closed");
    cut_ = sb.swmr;
    // HDF5 makes this check itself, except for a file opened as SWMR reader.
    // The end in the superblock is where the writer's last flush left the
    // file, and a flush extends the file to it, so a shorter file was cut
    // afterwards (an interrupted copy). Checked here, before HDF5 meets the
    // missing metadata: HDF5 1.10 leaks internal state when it fails there.
    if (cut_ && sb.end > size_)
      bad("the file is truncated: it has " + std::to_string(size_) + " bytes, but its writer's last flush reached " +
          std::to_string(sb.end));
    h5::Plist fapl(h5::check(H5Pcreate(H5P_FILE_ACCESS), where_, "cannot open file"));
    unsigned flags = H5F_ACC_RDONLY;
    if (cut_) {
      flags |= H5F_ACC_SWMR_READ;
      // An SWMR reader retries a block whose checksum fails (the writer may
      // be rewriting it) about 100 times with growing pauses: minutes on a
      // damaged file. A file read after the fact gets one try.
      h5::check(H5Pset_metadata_read_attempts(fapl.get(), 1), where_, "cannot open file");
    }
    file_ = h5::File(H5Fopen(where_.file.c_str(), flags, fapl.get()));
    if (!file_)
      h5::fail(where_, cut_ ? "cannot open the file, which its writer did not close"
                            : "cannot open the file: it is truncated or corrupt");
    // Before any string attribute is read (hdf5_global_heap.hpp says why).
    if (auto damaged = h5::damaged_global_heap(path, size_, sb.length_size)) bad("the file is damaged: " + *damaged);
    if (cut_)
      warn(
          "the file was not closed by its writer (cut off, or still being written): each stream is read up to "
          "its last complete row");
  }

  void read_root(Recording& r) {
    const hid_t root = file_.get();
    const auto format = h5::read_string_attr(root, "format", "root attribute 'format'", where_);
    if (!format) bad("missing root attribute 'format' (not a midhmi recording)");
    if (*format != kRecordingFormat)
      bad("root attribute 'format' is '" + *format + "', expected '" + std::string(kRecordingFormat) + "'");
    const auto version = h5::read_integer_attr(root, "version", "root attribute 'version'", where_);
    if (!version) bad("missing root attribute 'version'");
    if (*version < kOldestRecordingVersion || *version > kRecordingVersion)
      bad(std::string("version ").append(std::to_string(*version)) + " is not supported (this reader knows versions " +
          std::to_string(kOldestRecordingVersion) + " to " + std::to_string(kRecordingVersion) + ")");
    version_ = *version;
    const auto text = [&](const char* name) {
      return h5::read_string_attr(root, name, std::string("root attribute '").append(name) + "'", where_).value_or("");
    };
    r.subject = text("subject");
    r.session = text("session");
    r.device = text("device");
    r.notes = text("notes");
  }

  // The stream's group, or none when the file has no such stream.
  h5::Group group(const std::string& name) {
    if (!h5::has_link(file_.get(), name)) return {};
    if (h5::object_kind(file_.get(), name) != H5I_GROUP) bad("'/" + name + "' is not a group");
    return h5::Group(
        h5::check(H5Gopen2(file_.get(), name.c_str(), H5P_DEFAULT), where_, "cannot open group '/" + name + "'"));
  }

  // A dataset of a stream with the format's dtype and rank; `width` 0 for
  // [N], -1 for [N, any], else [N, width]. Absent: nullopt if `optional`.
  // `sub` is the subgroup of the stream's group that `g` is ("series/"), if any.
  std::optional<Col> col(hid_t g, const std::string& stream, const std::string& leaf, Dtype dtype, int width,
                         bool optional = false, const std::string& sub = "") {
    const std::string at = "stream '" + stream + "': ";
    const std::string name = sub + leaf;
    if (!h5::has_link(g, leaf)) {
      if (optional) return std::nullopt;
      bad(at + "missing dataset '" + name + "'");
    }
    if (h5::object_kind(g, leaf) != H5I_DATASET) bad(at + "'" + name + "' is not a dataset");
    Col c;
    c.name = name;
    c.path = "/" + stream + "/" + name;
    c.ds =
        h5::Dataset(h5::check(H5Dopen2(g, leaf.c_str(), H5P_DEFAULT), where_, "cannot open dataset '" + c.path + "'"));
    h5::Type type(h5::check(H5Dget_type(c.ds.get()), where_, "cannot read the dtype of '" + c.path + "'"));
    const h5::TypeInfo info = h5::type_info(type.get());
    const bool ok = dtype == Dtype::f64 ? info.is_float(8) : dtype == Dtype::f32 ? info.is_float(4) : info.is_integer();
    if (!ok) bad(at + "dataset '" + name + "' has dtype " + info.describe() + ", expected " + name_of(dtype));
    h5::Space space(h5::check(H5Dget_space(c.ds.get()), where_, "cannot read the shape of '" + c.path + "'"));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank >= 0) {
      c.dims.resize(std::size_t(rank));
      if (rank > 0) H5Sget_simple_extent_dims(space.get(), c.dims.data(), nullptr);
    }
    const bool shape_ok = width == 0 ? rank == 1 : rank == 2 && (width < 0 || c.dims[1] == hsize_t(width));
    if (!shape_ok) {
      const std::string expected = width == 0  ? "[N]"
                                   : width < 0 ? "[N, C]"
                                               : std::string("[N, ").append(std::to_string(width)) + "]";
      bad(at + "dataset '" + name + "' has shape " + h5::shape_string(c.dims) + ", expected " + expected);
    }
    return c;
  }

  double rate(hid_t g, const std::string& stream) {
    const auto v = h5::read_number_attr(g, "rate_hz", "stream '" + stream + "': attribute 'rate_hz'", where_);
    if (!v) bad("stream '" + stream + "': missing attribute 'rate_hz'");
    return *v;
  }

  // The rows to read of a stream's datasets. In a closed file all of them,
  // so that a mismatch is reported by the validator; in a cut-off file the
  // rows that every dataset holds.
  hsize_t common_rows(const std::string& stream, const std::vector<const Col*>& cols) {
    hsize_t n = std::numeric_limits<hsize_t>::max(), most = 0;
    for (const Col* c : cols) {
      n = std::min(n, c->rows());
      most = std::max(most, c->rows());
    }
    if (cols.empty()) return 0;
    if (cut_ && n < most) {
      std::string sizes;
      for (const Col* c : cols) sizes += (sizes.empty() ? "" : ", ") + c->name + ": " + std::to_string(c->rows());
      warn("stream '" + stream + "': datasets end at different rows (" + sizes + "); kept the first " +
           std::to_string(n));
    }
    hsize_t stored = n;
    for (const Col* c : cols) stored = std::min(stored, stored_rows(*c, cut_ ? n : c->rows()));
    if (cut_ && stored < n) {
      warn("stream '" + stream + "': rows " + std::to_string(stored) + ".." + std::to_string(n - 1) +
           " were never written (fill values); kept the first " + std::to_string(stored));
      n = stored;
    }
    return cut_ ? n : most;
  }

  // The rows of a dataset to read, after checking that they lie in the file:
  // all of them in a closed file (more than it stores is damage), in a
  // cut-off one as many as were stored.
  hsize_t stored_rows(const Col& c, hsize_t rows) {
    const hsize_t stored = h5::check_storage_in_file(c.ds.get(), c.path, rows, size_, where_);
    if (!cut_ && rows > stored)
      bad("dataset '" + c.path + "' declares " + std::to_string(rows) + " rows, but the file stores at most " +
          std::to_string(stored) + ": the file is damaged");
    return std::min(rows, stored);
  }

  hsize_t rows_of(const Col& c, hsize_t common) const { return cut_ ? common : c.rows(); }

  std::vector<double> vec(const Col& c, hsize_t common) {
    std::vector<double> v(std::size_t(rows_of(c, common)));
    h5::read_rows(c.ds.get(), c.path, v.size(), H5T_NATIVE_DOUBLE, v.data(), where_);
    return v;
  }

  template <class T>
  Rows<T> mat(const Col& c, hsize_t common) {
    Rows<T> m(Eigen::Index(rows_of(c, common)), Eigen::Index(c.width()));
    const hid_t type = std::is_same_v<T, float> ? H5T_NATIVE_FLOAT : H5T_NATIVE_DOUBLE;
    h5::read_rows(c.ds.get(), c.path, hsize_t(m.rows()), type, m.data(), where_);
    return m;
  }

  // In a cut-off file, the rows a chunk never reached read as the fill
  // value (NaN; -1 for gestures), which the writer never stores: the stream
  // ends before the first of them. `unwritten` gives it for one dataset.
  template <class F>
  void trim_unwritten(const std::string& stream, hsize_t& n, F&& unwritten) {
    if (!cut_) return;
    const hsize_t keep = unwritten(n);
    if (keep >= n) return;
    warn("stream '" + stream + "': rows " + std::to_string(keep) + ".." + std::to_string(n - 1) +
         " were never written (fill values); kept the first " + std::to_string(keep));
    n = keep;
  }

  template <class T>
  static hsize_t first_nan(const T* data, hsize_t rows, hsize_t width) {
    for (hsize_t r = 0; r < rows; ++r) {
      for (hsize_t c = 0; c < width; ++c) {
        if (std::isnan(data[r * width + c])) return r;
      }
    }
    return rows;
  }

  static void keep_rows(std::vector<double>& v, hsize_t n) { v.resize(std::min<std::size_t>(v.size(), n)); }
  template <class T>
  static void keep_rows(Rows<T>& m, hsize_t n) {
    if (m.rows() > Eigen::Index(n)) m.conservativeResize(Eigen::Index(n), m.cols());
  }

  // The first of `rows` rows with a NaN in column `v` or `m` (a matrix of no
  // rows is an absent column: no bound).
  static hsize_t first_nan_row(const std::vector<double>& v, hsize_t rows) { return first_nan(v.data(), rows, 1); }
  template <class T>
  static hsize_t first_nan_row(const Rows<T>& m, hsize_t rows) {
    return m.rows() > 0 ? first_nan(m.data(), rows, hsize_t(m.cols())) : rows;
  }

  // A stream of float columns: it ends before the first row that a NaN in any
  // column shows unwritten (trim_unwritten), and every column is cut there.
  template <class... Columns>
  void trim_unwritten_rows(const std::string& stream, hsize_t& n, Columns&... columns) {
    trim_unwritten(stream, n, [&](hsize_t rows) { return std::min({first_nan_row(columns, rows)...}); });
    (keep_rows(columns, n), ...);
  }

  EmgStream read_emg(hid_t g) {
    EmgStream s;
    s.rate_hz = rate(g, "emg");
    s.layout = h5::read_string_attr(g, "layout", "stream 'emg': attribute 'layout'", where_).value_or("");
    s.pitch_mm = h5::read_number_attr(g, "pitch_mm", "stream 'emg': attribute 'pitch_mm'", where_).value_or(0.0);
    const Col t = *col(g, "emg", "t", Dtype::f64, 0);
    const Col data = *col(g, "emg", "data", Dtype::f32, -1);
    hsize_t n = common_rows("emg", {&data, &t});
    s.t = vec(t, n);
    s.data = mat<float>(data, n);
    trim_unwritten_rows("emg", n, s.t, s.data);
    return s;
  }

  ImuStream read_imu(hid_t g, const std::string& name) {
    ImuStream s;
    s.rate_hz = rate(g, name);
    const Col t = *col(g, name, "t", Dtype::f64, 0);
    auto acc = col(g, name, "acc", Dtype::f64, 3, true);
    auto gyro = col(g, name, "gyro", Dtype::f64, 3, true);
    auto quat = col(g, name, "quat", Dtype::f64, 4, true);
    if (acc) {
      const std::string what = "stream '" + name + "': dataset 'acc': attribute 'gravity'";
      const auto gravity = h5::read_string_attr(acc->ds.get(), "gravity", what, where_);
      if (!gravity) bad("stream '" + name + "': dataset 'acc': missing attribute 'gravity' ('included' or 'removed')");
      if (*gravity != "included" && *gravity != "removed")
        bad(what + " is '" + *gravity + "', expected 'included' or 'removed'");
      s.gravity = parse_gravity_mode(*gravity);
    }
    std::vector<const Col*> cols;
    for (const auto* c : {&acc, &gyro, &quat}) {
      if (*c) cols.push_back(&**c);
    }
    cols.push_back(&t);
    hsize_t n = common_rows(name, cols);
    s.t = vec(t, n);
    if (acc) s.acc = mat<double>(*acc, n);
    if (gyro) s.gyro = mat<double>(*gyro, n);
    if (quat) s.quat = mat<double>(*quat, n);
    trim_unwritten_rows(name, n, s.t, s.acc, s.gyro, s.quat);
    return s;
  }

  ForceStream read_force(hid_t g) {
    ForceStream s;
    s.rate_hz = rate(g, "force");
    const Col t = *col(g, "force", "t", Dtype::f64, 0);
    const Col value = *col(g, "force", "value", Dtype::f64, 0);
    hsize_t n = common_rows("force", {&value, &t});
    s.t = vec(t, n);
    s.value = vec(value, n);
    trim_unwritten_rows("force", n, s.t, s.value);
    return s;
  }

  MocapStream read_mocap(hid_t g) {
    MocapStream s;
    s.rate_hz = rate(g, "mocap");
    const Col t = *col(g, "mocap", "t", Dtype::f64, 0);
    const Col position = *col(g, "mocap", "position", Dtype::f64, 3);
    const Col quat = *col(g, "mocap", "quat", Dtype::f64, 4);
    hsize_t n = common_rows("mocap", {&position, &quat, &t});
    s.t = vec(t, n);
    s.position = mat<double>(position, n);
    s.quat = mat<double>(quat, n);
    trim_unwritten_rows("mocap", n, s.t, s.position, s.quat);
    return s;
  }

  LabelStream read_labels(hid_t g) {
    LabelStream s;
    const auto names = h5::read_string_array_attr(g, "names", "stream 'labels': attribute 'names'", where_);
    if (!names) bad("stream 'labels': missing attribute 'names'");
    s.names = *names;
    const Col t_start = *col(g, "labels", "t_start", Dtype::f64, 0);
    const Col t_end = *col(g, "labels", "t_end", Dtype::f64, 0);
    const Col gesture = *col(g, "labels", "gesture", Dtype::integer, 0);
    hsize_t n = common_rows("labels", {&gesture, &t_end, &t_start});
    s.t_start = vec(t_start, n);
    s.t_end = vec(t_end, n);
    std::vector<std::int64_t> raw(std::size_t(rows_of(gesture, n)));
    h5::read_rows(gesture.ds.get(), gesture.path, raw.size(), H5T_NATIVE_INT64, raw.data(), where_);
    trim_unwritten("labels", n, [&](hsize_t rows) {
      hsize_t keep = std::min(first_nan(s.t_start.data(), rows, 1), first_nan(s.t_end.data(), rows, 1));
      for (hsize_t i = 0; i < keep; ++i) {
        if (raw[i] < 0) return i;
      }
      return keep;
    });
    keep_rows(s.t_start, n);
    keep_rows(s.t_end, n);
    raw.resize(std::min<std::size_t>(raw.size(), n));
    for (std::size_t i = 0; i < raw.size(); ++i) {
      // Out of int's range is out of the names' range: the validator's message, with the file's value.
      if (raw[i] < std::numeric_limits<int>::min() || raw[i] > std::numeric_limits<int>::max())
        bad(std::string("stream 'labels': gesture[").append(std::to_string(i)) + "] = " + std::to_string(raw[i]) +
            " is out of range of 'names' (" + std::to_string(s.names.size()) + " names)");
      s.gesture.push_back(int(raw[i]));
    }
    return s;
  }

  // The datasets of truth/series or truth/constants (absent: none).
  std::vector<Col> members(hid_t truth, const std::string& sub, int width) {
    std::vector<Col> out;
    if (!h5::has_link(truth, sub)) return out;
    if (h5::object_kind(truth, sub) != H5I_GROUP) bad("'/truth/" + sub + "' is not a group");
    h5::Group g(h5::check(H5Gopen2(truth, sub.c_str(), H5P_DEFAULT), where_, "cannot open group '/truth/" + sub + "'"));
    for (const auto& name : h5::link_names(g.get(), "/truth/" + sub, where_))
      out.push_back(*col(g.get(), "truth", name, Dtype::f64, width, false, sub + "/"));
    return out;
  }

  TruthStream read_truth(hid_t g) {
    TruthStream s;
    const Col t = *col(g, "truth", "t", Dtype::f64, 0);
    stored_rows(t, t.rows());
    s.t = vec(t, t.rows());
    for (const Col& c : members(g, "series", -1)) {
      stored_rows(c, c.rows());
      s.series.emplace(c.name.substr(7), mat<double>(c, c.rows()));
    }
    for (const Col& c : members(g, "constants", 0)) {
      stored_rows(c, c.rows());
      s.constants.emplace(c.name.substr(10), vec(c, c.rows()));
    }
    return s;
  }
};

}  // namespace

Recording read_recording(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  const h5::QuietErrors quiet;
  return Reader(path, warnings).read(path);
}

}  // namespace midhmi::io
