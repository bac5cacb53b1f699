// RecordingWriter: a session written as it arrives.
//
// How a cut-off file stays readable. Appended samples wait in memory until
// their stream has a chunk's worth; then they are written and the file is
// flushed (H5Fflush); labels, rare and precious, are written and flushed
// as they come. So HDF5 touches the file only inside those writes (and
// flush()), never between them. The file is in SWMR mode (single writer,
// multiple readers) from the first write or flush on: HDF5 orders its
// metadata writes so that the file on disk is a consistent HDF5 file at
// every instant, which is what lets a reader open it while it grows, and
// also after the writer died. What a dead writer leaves is therefore every stream up to its last
// flushed chunk, plus, at most, part of the write that was running:
// - datasets of a stream may end at different rows (each is extended on
//   its own; the timestamps last, so a timestamp never precedes its data);
// - rows inside a dataset's extent whose chunk never reached the disk read
//   as the fill value, which is NaN (-1 for gesture indices): values the
//   writer never stores, so a reader can tell them from samples.
// read_recording() keeps the rows that every dataset of a stream holds.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "hdf5_handle.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr std::int32_t kNoGesture = -1;
constexpr std::size_t kMaxChunkBytes = std::size_t(1) << 20;  // HDF5's default chunk cache per dataset
constexpr hsize_t kLabelChunkRows = 64;

// One dataset being appended to, along the row axis.
struct Column {
  std::string name;  // "data"
  std::string path;  // "/emg/data"
  h5::Dataset ds;
  std::size_t width = 1;               // values per row
  bool matrix = false;                 // [N, width] rather than [N]
  hid_t mem_type = H5I_INVALID_HID;    // native type, not owned
  std::size_t elem = 8;                // bytes per value
  std::vector<unsigned char> pending;  // rows not yet written, row-major
  std::size_t row_bytes() const noexcept { return width * elem; }
};

// Where one column's rows of an appended block are in the caller's memory.
struct Source {
  const void* base = nullptr;
  std::size_t stride = 0;  // bytes from one row to the next
};

struct Stream {
  std::string name;
  h5::Group group;
  std::vector<Column> cols;        // the timestamps, when the stream has them, last
  hsize_t chunk_rows = 1;          // rows per HDF5 chunk
  hsize_t write_rows = 1;          // rows that wait in memory before they are written and flushed
  hsize_t written = 0;             // rows in the file
  hsize_t pending = 0;             // rows waiting in the columns' buffers
  std::optional<double> last_t;    // the last timestamp accepted
  int channels = 0;                // emg: declared width of data
  std::vector<std::string> names;  // labels: the declared gesture names
  Column* find(std::string_view col) {
    for (auto& c : cols) {
      if (c.name == col) return &c;
    }
    return nullptr;
  }
};

hsize_t chunk_rows_for(double rate_hz, std::size_t widest_row_bytes) {
  // About one second of samples, capped so that a chunk fits HDF5's chunk cache.
  const double second = std::ceil(rate_hz);
  const hsize_t cap = std::max<hsize_t>(1, kMaxChunkBytes / std::max<std::size_t>(widest_row_bytes, 1));
  return second >= double(cap) ? cap : std::max<hsize_t>(1, hsize_t(second));
}

Source rows_of(const Eigen::Ref<const Rows<double>>& m) {
  return {m.data(), std::size_t(m.outerStride()) * sizeof(double)};
}
Source rows_of(const Eigen::Ref<const Rows<float>>& m) {
  return {m.data(), std::size_t(m.outerStride()) * sizeof(float)};
}
template <class T>
Source rows_of(std::span<const T> v) {
  return {v.data(), sizeof(T)};
}

}  // namespace

struct RecordingWriter::Impl {
  std::filesystem::path path;
  h5::Where where;
  Mode mode = Mode::streaming;
  h5::File file;
  std::map<std::string, Stream, std::less<>> streams;
  bool swmr = false;  // the file is in SWMR mode: nothing can be declared any more
  bool closed = false;
  bool truth_written = false;

  std::string source() const { return where.file; }

  [[noreturn]] void misuse(const std::string& what) const { throw ConfigError(source() + ": " + what); }

  void usable(std::string_view call) const {
    if (closed) misuse(std::string(call) + ": the writer is closed");
  }

  // Declarations must come before the first write or flush: SWMR mode adds no objects.
  void declarable(std::string_view call, std::string_view stream) const {
    usable(call);
    if (swmr)
      misuse(std::string(call) +
             ": declare every stream before the first write or flush (HDF5's SWMR mode adds nothing to a "
             "file being streamed)");
    if (streams.count(stream) || (stream == "truth" && truth_written))
      misuse(std::string(call) + ": stream '" + std::string(stream) + "' was already declared");
  }

  Stream& declared(std::string_view call, std::string_view name) {
    usable(call);
    auto it = streams.find(name);
    if (it == streams.end()) misuse(std::string(call) + ": stream '" + std::string(name) + "' was not declared");
    return it->second;
  }

  Stream& new_stream(const std::string& name, double rate_hz, bool timed) {
    Stream s;
    s.name = name;
    s.group = h5::create_group(file.get(), "/", name, where);
    if (timed) h5::write_attr(s.group.get(), "/" + name, "rate_hz", rate_hz, where);
    return streams.emplace(name, std::move(s)).first->second;
  }

  // A stream sampled at `rate_hz`: chunks of about a second of its widest
  // row, each written (and flushed) once full.
  Stream& new_sampled_stream(const std::string& name, double rate_hz, std::size_t widest_row_bytes) {
    Stream& s = new_stream(name, rate_hz, true);
    s.chunk_rows = chunk_rows_for(rate_hz, widest_row_bytes);
    s.write_rows = s.chunk_rows;
    return s;
  }

  // Declares a sampled stream that `call` adds: it may still be declared, and
  // its rate is valid.
  Stream& declare_sampled(std::string_view call, std::string_view name, double rate_hz, std::size_t widest_row_bytes) {
    declarable(call, name);
    checks::rate(source(), name, rate_hz);
    return new_sampled_stream(std::string(name), rate_hz, widest_row_bytes);
  }

  // Adds an extendible [0] or [0, width] dataset to a stream.
  Column& add_column(Stream& s, const std::string& name, std::size_t width, bool matrix, hid_t file_type,
                     hid_t mem_type, std::size_t elem, const void* fill) {
    Column c;
    c.name = name;
    c.path = "/" + s.name + "/" + name;
    c.width = width;
    c.matrix = matrix;
    c.mem_type = mem_type;
    c.elem = elem;
    h5::DatasetSpec spec;
    spec.file_type = file_type;
    spec.dims = matrix ? std::vector<hsize_t>{0, width} : std::vector<hsize_t>{0};
    spec.chunk_rows = s.chunk_rows;
    spec.fill = fill;
    spec.fill_type = mem_type;
    c.ds = h5::create_dataset(s.group.get(), "/" + s.name, name, spec, where);
    s.cols.push_back(std::move(c));
    return s.cols.back();
  }

  Column& add_f64(Stream& s, const std::string& name, std::size_t width, bool matrix) {
    return add_column(s, name, width, matrix, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double), &kNaN);
  }

  void start_swmr() {
    if (swmr || mode != Mode::streaming) return;
    h5::check(H5Fstart_swmr_write(file.get()), where, "cannot switch the file to SWMR mode");
    swmr = true;
  }

  void flush_file() {
    if (mode == Mode::streaming) h5::check(H5Fflush(file.get(), H5F_SCOPE_LOCAL), where, "cannot flush the file");
  }

  // Writes n rows to the end of every column, from `src` (one per column).
  void write_block(Stream& s, const std::vector<Source>& src, hsize_t n) {
    if (n == 0) return;
    start_swmr();
    const hsize_t rows = s.written + n;
    std::vector<unsigned char> packed;
    for (std::size_t i = 0; i < s.cols.size(); ++i) {
      Column& c = s.cols[i];
      std::vector<hsize_t> dims{rows};
      if (c.matrix) dims.push_back(c.width);
      h5::check(H5Dset_extent(c.ds.get(), dims.data()), where, "cannot extend dataset '" + c.path + "'");
      const void* data = src[i].base;
      if (src[i].stride != c.row_bytes()) {  // rows with gaps between them (a block of a wider matrix)
        packed.resize(std::size_t(n) * c.row_bytes());
        for (hsize_t r = 0; r < n; ++r)
          std::memcpy(packed.data() + r * c.row_bytes(),
                      static_cast<const unsigned char*>(src[i].base) + r * src[i].stride, c.row_bytes());
        data = packed.data();
      }
      h5::write_rows(c.ds.get(), c.path, s.written, n, c.mem_type, data, where);
    }
    s.written = rows;
  }

  void write_pending(Stream& s) {
    if (s.pending == 0) return;
    std::vector<Source> src;
    for (const auto& c : s.cols) src.push_back({c.pending.data(), c.row_bytes()});
    write_block(s, src, s.pending);
    for (auto& c : s.cols) c.pending.clear();
    s.pending = 0;
  }

  // Takes a checked block: kept while the stream has less than a chunk,
  // written and flushed with what was waiting once it has one. A large
  // block goes to the file straight from the caller's memory.
  void take(Stream& s, const std::vector<Source>& src, hsize_t n) {
    if (n == 0) return;
    if (s.pending + n < s.write_rows) {
      for (std::size_t i = 0; i < s.cols.size(); ++i) {
        Column& c = s.cols[i];
        const auto* base = static_cast<const unsigned char*>(src[i].base);
        for (hsize_t r = 0; r < n; ++r)
          c.pending.insert(c.pending.end(), base + r * src[i].stride, base + r * src[i].stride + c.row_bytes());
      }
      s.pending += n;
      return;
    }
    write_pending(s);
    write_block(s, src, n);
    flush_file();
  }

  // The checks every timed block gets: its timestamps continue the stream's.
  void check_time(Stream& s, std::span<const double> t) {
    checks::increasing(source(), s.name, "t", t.data(), t.size(), std::size_t(s.written + s.pending), s.last_t);
  }

  void check_rows(std::string_view call, std::string_view what, std::size_t rows, std::size_t n) const {
    if (rows != n)
      misuse(std::string(call) + ": " + std::to_string(n) + " timestamps but " + std::to_string(rows) + " rows of '" +
             std::string(what) + "'");
  }

  void check_cols(std::string_view call, std::string_view what, std::size_t cols, std::size_t expected) const {
    if (cols != expected)
      misuse(std::string(call) + ": '" + std::string(what) + "' has " + std::to_string(cols) + " columns, expected " +
             std::to_string(expected));
  }

  void close() {
    if (closed) return;
    closed = true;  // whatever happens next, the writer is done
    for (auto& [name, s] : streams) write_pending(s);
    streams.clear();  // every dataset and group closed before the file
    h5::check(file.close(), where, "cannot close the file");
  }
};

RecordingWriter::RecordingWriter(const std::filesystem::path& path, const RecordingInfo& info)
    : RecordingWriter(path, info, Mode::streaming) {}

RecordingWriter::RecordingWriter(const std::filesystem::path& path, const RecordingInfo& info, Mode mode)
    : impl_(std::make_unique<Impl>()) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  w.path = path;
  w.where = h5::Where{path.string(), false};
  w.mode = mode;
  h5::Plist fapl(h5::check(H5Pcreate(H5P_FILE_ACCESS), w.where, "cannot create the file"));
  // SWMR needs the newest file format. A whole file written at once keeps
  // the oldest format that holds it, for the widest choice of readers.
  if (mode == Mode::streaming)
    h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), w.where,
              "cannot create the file");
  w.file = h5::File(h5::check(H5Fcreate(w.where.file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), w.where,
                              "cannot create the file"));
  const hid_t root = w.file.get();
  h5::write_attr(root, "/", "format", kRecordingFormat, w.where);
  h5::write_attr(root, "/", "version", std::int32_t(kRecordingVersion), w.where);
  h5::write_attr(root, "/", "subject", info.subject, w.where);
  h5::write_attr(root, "/", "session", info.session, w.where);
  h5::write_attr(root, "/", "device", info.device, w.where);
  h5::write_attr(root, "/", "notes", info.notes, w.where);
}

void rewrite_recording_notes(const std::filesystem::path& path, const std::string& notes) {
  const h5::Where where{path.string(), false};
  h5::File file(h5::check(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), where, "cannot open the file to rewrite its notes"));
  if (H5Aexists(file.get(), "notes") > 0) h5::check(H5Adelete(file.get(), "notes"), where, "cannot rewrite the notes");
  h5::write_attr(file.get(), "/", "notes", notes, where);
}

RecordingWriter::~RecordingWriter() {
  if (!impl_) return;
  try {
    close();
  } catch (...) {
    // A destructor cannot report; close() can.
  }
}

RecordingWriter::RecordingWriter(RecordingWriter&&) noexcept = default;

RecordingWriter& RecordingWriter::operator=(RecordingWriter&& other) noexcept {
  if (this != &other) {
    // The file this writer had is closed as the destructor would close it.
    RecordingWriter old(std::move(*this));
    impl_ = std::move(other.impl_);
  }
  return *this;
}

const std::filesystem::path& RecordingWriter::path() const noexcept { return impl_->path; }

void RecordingWriter::declare_emg(int channels, double rate_hz, std::string layout, double pitch_mm) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  w.declarable("declare_emg", "emg");
  if (channels < 1)
    w.misuse(std::string("declare_emg: channels = ").append(std::to_string(channels)) + ", expected at least 1");
  EmgStream probe;  // the stream's own rules, worded as for a file
  probe.rate_hz = rate_hz;
  probe.layout = layout;
  probe.pitch_mm = pitch_mm;
  probe.data.resize(0, channels);
  Recording r;
  r.emg = std::move(probe);
  validate_recording(r, w.source());

  Stream& s = w.new_sampled_stream("emg", rate_hz, std::size_t(channels) * sizeof(float));
  s.channels = channels;
  h5::write_attr(s.group.get(), "/emg", "layout", layout, w.where);
  h5::write_attr(s.group.get(), "/emg", "pitch_mm", pitch_mm, w.where);
  w.add_column(s, "data", std::size_t(channels), true, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, sizeof(float), &kNaNf);
  w.add_f64(s, "t", 1, false);
}

void RecordingWriter::declare_imu(std::string_view name, double rate_hz, GravityMode gravity, bool acc, bool gyro,
                                  bool quat) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  if (name != "hand_imu" && name != "forearm_imu")
    w.misuse(std::string("declare_imu: unknown IMU stream '").append(name) +
             "' (expected 'hand_imu' or 'forearm_imu')");
  Stream& s = w.declare_sampled("declare_imu", name, rate_hz, 4 * sizeof(double));
  if (acc) {
    Column& c = w.add_f64(s, "acc", 3, true);
    h5::write_attr(c.ds.get(), c.path, "gravity", to_string(gravity), w.where);
  }
  if (gyro) w.add_f64(s, "gyro", 3, true);
  if (quat) w.add_f64(s, "quat", 4, true);
  w.add_f64(s, "t", 1, false);
}

void RecordingWriter::declare_force(double rate_hz) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  Stream& s = w.declare_sampled("declare_force", "force", rate_hz, sizeof(double));
  w.add_f64(s, "value", 1, false);
  w.add_f64(s, "t", 1, false);
}

void RecordingWriter::declare_mocap(double rate_hz) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  Stream& s = w.declare_sampled("declare_mocap", "mocap", rate_hz, 4 * sizeof(double));
  w.add_f64(s, "position", 3, true);
  w.add_f64(s, "quat", 4, true);
  w.add_f64(s, "t", 1, false);
}

void RecordingWriter::declare_labels(std::vector<std::string> names) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  w.declarable("declare_labels", "labels");
  Stream& s = w.new_stream("labels", 0.0, false);
  s.chunk_rows = kLabelChunkRows;
  s.write_rows = 1;  // labels are few and precious: each is written and flushed at once
  h5::write_attr(s.group.get(), "/labels", "names", names, w.where);
  s.names = std::move(names);
  // Unwritten rows read as NaN intervals with gesture -1, never valid labels.
  w.add_column(s, "gesture", 1, false, H5T_STD_I32LE, H5T_NATIVE_INT32, sizeof(std::int32_t), &kNoGesture);
  w.add_f64(s, "t_end", 1, false);
  w.add_f64(s, "t_start", 1, false);
}

void RecordingWriter::write_labels(const LabelStream& labels) {
  Impl& w = *impl_;
  auto it = w.streams.find("labels");
  if (it == w.streams.end()) {
    declare_labels(labels.names);
  } else if (it->second.names != labels.names) {
    w.misuse("write_labels: the labels were declared with other names");
  }
  append_labels(labels.t_start, labels.t_end, labels.gesture);
}

void RecordingWriter::write_truth(const TruthStream& truth) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  w.declarable("write_truth", "truth");
  Recording r;
  r.truth = truth;
  validate_recording(r, w.source());
  h5::Group g = h5::create_group(w.file.get(), "/", "truth", w.where);
  const auto put = [&](hid_t parent, const std::string& parent_path, const std::string& name, std::vector<hsize_t> dims,
                       const double* data) {
    h5::DatasetSpec spec;
    spec.file_type = H5T_IEEE_F64LE;
    spec.dims = std::move(dims);
    h5::Dataset ds = h5::create_dataset(parent, parent_path, name, spec, w.where);
    h5::write_rows(ds.get(), parent_path + "/" + name, 0, spec.dims[0], H5T_NATIVE_DOUBLE, data, w.where);
  };
  put(g.get(), "/truth", "t", {truth.t.size()}, truth.t.data());
  h5::Group series = h5::create_group(g.get(), "/truth", "series", w.where);
  for (const auto& [name, m] : truth.series)
    put(series.get(), "/truth/series", name, {hsize_t(m.rows()), hsize_t(m.cols())}, m.data());
  h5::Group constants = h5::create_group(g.get(), "/truth", "constants", w.where);
  for (const auto& [name, v] : truth.constants) put(constants.get(), "/truth/constants", name, {v.size()}, v.data());
  w.truth_written = true;
}

void RecordingWriter::append_emg(std::span<const double> t, const Eigen::Ref<const Rows<float>>& data) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  Stream& s = w.declared("append_emg", "emg");
  w.check_rows("append_emg", "data", std::size_t(data.rows()), t.size());
  if (data.rows() > 0) w.check_cols("append_emg", "data", std::size_t(data.cols()), std::size_t(s.channels));
  w.check_time(s, t);
  for (Eigen::Index r = 0; r < data.rows(); ++r)
    checks::finite(w.source(), "emg", "data", data.row(r).data(), 1, std::size_t(data.cols()), true,
                   std::size_t(s.written + s.pending) + std::size_t(r));
  w.take(s, {rows_of(data), rows_of(t)}, t.size());
  s.last_t = t.empty() ? s.last_t : std::optional<double>(t.back());
}

void RecordingWriter::append_imu(std::string_view name, std::span<const double> t,
                                 const Eigen::Ref<const Rows<double>>& acc, const Eigen::Ref<const Rows<double>>& gyro,
                                 const Eigen::Ref<const Rows<double>>& quat) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  Stream& s = w.declared("append_imu", name);
  std::vector<Source> src;
  const auto part = [&](const char* part_name, const Eigen::Ref<const Rows<double>>& m, std::size_t cols) {
    const bool declared = s.find(part_name) != nullptr;
    if (!declared) {
      if (m.rows() != 0)
        w.misuse(std::string("append_imu: stream '").append(name) + "' was declared without '" + part_name + "'");
      return;
    }
    w.check_rows("append_imu", part_name, std::size_t(m.rows()), t.size());
    if (m.rows() > 0) w.check_cols("append_imu", part_name, std::size_t(m.cols()), cols);
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      checks::finite(w.source(), name, part_name, m.row(r).data(), 1, cols, true,
                     std::size_t(s.written + s.pending) + std::size_t(r));
    src.push_back(rows_of(m));
  };
  part("acc", acc, 3);
  part("gyro", gyro, 3);
  part("quat", quat, 4);
  w.check_time(s, t);
  src.push_back(rows_of(t));
  w.take(s, src, t.size());
  s.last_t = t.empty() ? s.last_t : std::optional<double>(t.back());
}

void RecordingWriter::append_force(std::span<const double> t, std::span<const double> value) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  Stream& s = w.declared("append_force", "force");
  w.check_rows("append_force", "value", value.size(), t.size());
  w.check_time(s, t);
  checks::finite(w.source(), "force", "value", value.data(), value.size(), 1, false,
                 std::size_t(s.written + s.pending));
  w.take(s, {rows_of(value), rows_of(t)}, t.size());
  s.last_t = t.empty() ? s.last_t : std::optional<double>(t.back());
}

void RecordingWriter::append_mocap(std::span<const double> t, const Eigen::Ref<const Rows<double>>& position,
                                   const Eigen::Ref<const Rows<double>>& quat) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  Stream& s = w.declared("append_mocap", "mocap");
  w.check_rows("append_mocap", "position", std::size_t(position.rows()), t.size());
  w.check_rows("append_mocap", "quat", std::size_t(quat.rows()), t.size());
  if (!t.empty()) {
    w.check_cols("append_mocap", "position", std::size_t(position.cols()), 3);
    w.check_cols("append_mocap", "quat", std::size_t(quat.cols()), 4);
  }
  w.check_time(s, t);
  const std::size_t first = std::size_t(s.written + s.pending);
  for (Eigen::Index r = 0; r < position.rows(); ++r) {
    checks::finite(w.source(), "mocap", "position", position.row(r).data(), 1, 3, true, first + std::size_t(r));
    checks::finite(w.source(), "mocap", "quat", quat.row(r).data(), 1, 4, true, first + std::size_t(r));
  }
  w.take(s, {rows_of(position), rows_of(quat), rows_of(t)}, t.size());
  s.last_t = t.empty() ? s.last_t : std::optional<double>(t.back());
}

void RecordingWriter::append_labels(std::span<const double> t_start, std::span<const double> t_end,
                                    std::span<const int> gesture) {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  Stream& s = w.declared("append_labels", "labels");
  const std::size_t m = t_start.size();
  if (t_end.size() != m || gesture.size() != m)
    w.misuse(std::string("append_labels: ").append(std::to_string(m)) + " t_start, " + std::to_string(t_end.size()) +
             " t_end and " + std::to_string(gesture.size()) + " gesture values");
  const std::size_t first = std::size_t(s.written + s.pending);
  checks::finite(w.source(), "labels", "t_start", t_start.data(), m, 1, false, first);
  checks::finite(w.source(), "labels", "t_end", t_end.data(), m, 1, false, first);
  // The same rules, in the same words, as validate_recording().
  for (std::size_t i = 0; i < m; ++i) {
    const std::string row = std::string("[").append(std::to_string(first + i)) + "]";
    if (gesture[i] < 0 || std::size_t(gesture[i]) >= s.names.size())
      throw InputError(w.source() + ": stream 'labels': gesture" + row + " = " + std::to_string(gesture[i]) +
                       " is out of range of 'names' (" + std::to_string(s.names.size()) + " names)");
    if (t_start[i] > t_end[i])
      throw InputError(w.source() + ": stream 'labels': t_start" + row + " = " + format_number(t_start[i]) +
                       " > t_end" + row + " = " + format_number(t_end[i]));
  }
  static_assert(sizeof(int) == sizeof(std::int32_t), "gesture indices are written as int32");
  w.take(s, {rows_of(gesture), rows_of(t_end), rows_of(t_start)}, m);
}

void RecordingWriter::flush() {
  const h5::QuietErrors quiet;
  Impl& w = *impl_;
  w.usable("flush");
  // From the first flush on, a cut-off file is readable, even with no samples yet.
  w.start_swmr();
  for (auto& [name, s] : w.streams) w.write_pending(s);
  w.flush_file();
}

void RecordingWriter::close() {
  const h5::QuietErrors quiet;
  impl_->close();
}

}  // namespace midhmi::io
