// What a valid recording is, checked in memory: read_recording() runs these
// checks on what it loaded, write_recording() before it writes.
#include <charconv>
#include <cmath>

#include "hdf5_handle.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi::io {

namespace checks {
namespace {

template <class T>
void finite_impl(const std::string& source, std::string_view stream, std::string_view dataset, const T* data,
                 std::size_t rows, std::size_t cols, bool matrix, std::size_t first_row) {
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const T v = data[r * cols + c];
      if (std::isfinite(v)) continue;
      const std::string index =
          std::to_string(first_row + r) + (matrix ? std::string(", ").append(std::to_string(c)) : "");
      throw InputError(source + ": stream '" + std::string(stream) + "': " + std::string(dataset) + "[" + index +
                       "] is " + format_number(double(v)));
    }
  }
}

}  // namespace

void finite(const std::string& source, std::string_view stream, std::string_view dataset, const double* data,
            std::size_t rows, std::size_t cols, bool matrix, std::size_t first_row) {
  finite_impl(source, stream, dataset, data, rows, cols, matrix, first_row);
}

void finite(const std::string& source, std::string_view stream, std::string_view dataset, const float* data,
            std::size_t rows, std::size_t cols, bool matrix, std::size_t first_row) {
  finite_impl(source, stream, dataset, data, rows, cols, matrix, first_row);
}

void increasing(const std::string& source, std::string_view stream, std::string_view dataset, const double* t,
                std::size_t n, std::size_t first_row, std::optional<double> previous) {
  finite(source, stream, dataset, t, n, 1, false, first_row);
  const std::string d(dataset);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<double> before = i > 0 ? std::optional<double>(t[i - 1]) : previous;
    if (!before || t[i] > *before) continue;
    const std::size_t row = first_row + i;
    throw InputError(source + ": stream '" + std::string(stream) + "': " + d + "[" + std::to_string(row) +
                     "] = " + format_number(t[i]) + " does not increase (" + d + "[" + std::to_string(row - 1) +
                     "] = " + format_number(*before) + ")");
  }
}

void rate(const std::string& source, std::string_view stream, double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0))
    throw InputError(source + ": stream '" + std::string(stream) + "': rate_hz = " + format_number(rate_hz) +
                     " is not a positive number");
}

}  // namespace checks

namespace {

// The checks of one stream, bound to its name for messages.
struct StreamCheck {
  std::string source;
  std::string stream;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source + ": stream '" + stream + "': " + what);
  }
  void rows(std::string_view dataset, std::size_t rows, std::size_t n, std::string_view of = "t") const {
    if (rows != n)
      fail(std::string("'").append(dataset) + "' has " + std::to_string(rows) + " rows but '" + std::string(of) +
           "' has " + std::to_string(n));
  }
  void columns(std::string_view dataset, std::size_t cols, std::size_t expected) const {
    if (cols != expected)
      fail(std::string("'").append(dataset) + "' has " + std::to_string(cols) + " columns, expected " +
           std::to_string(expected));
  }
  void time(const std::vector<double>& t, std::string_view dataset = "t") const {
    checks::increasing(source, stream, dataset, t.data(), t.size());
  }
  // An N x k block of an N-sample stream: optional ones may have 0 rows.
  void block(std::string_view dataset, const Rows<double>& m, std::size_t n, std::size_t cols, bool optional) const {
    if (optional && m.rows() == 0) return;
    rows(dataset, std::size_t(m.rows()), n);
    if (n > 0) columns(dataset, std::size_t(m.cols()), cols);
    checks::finite(source, stream, dataset, m.data(), std::size_t(m.rows()), std::size_t(m.cols()), true);
  }
};

bool valid_layout(std::string_view s) {
  if (s.empty()) return true;
  const auto x = s.find('x');
  if (x == std::string_view::npos) return false;
  const auto positive = [](std::string_view digits) {
    if (digits.empty() || digits.front() == '0') return false;
    for (char c : digits) {
      if (c < '0' || c > '9') return false;
    }
    return true;
  };
  return positive(s.substr(0, x)) && positive(s.substr(x + 1));
}

// Names become HDF5 link names: no '/', not "." and not empty.
void dataset_name(const StreamCheck& c, std::string_view kind, const std::string& name) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    c.fail(std::string(kind) + " name '" + name + "' cannot be an HDF5 dataset name");
}

void validate(const StreamCheck& c, const EmgStream& s) {
  checks::rate(c.source, c.stream, s.rate_hz);
  if (!valid_layout(s.layout)) c.fail("layout '" + s.layout + "' is not 'rows x columns' such as '4x16'");
  if (!(std::isfinite(s.pitch_mm) && s.pitch_mm >= 0))
    c.fail("pitch_mm = " + format_number(s.pitch_mm) + " is not a number >= 0");
  if (s.data.cols() < 1) c.fail("'data' has 0 columns, expected at least 1");
  c.time(s.t);
  c.rows("data", std::size_t(s.data.rows()), s.size());
  checks::finite(c.source, c.stream, "data", s.data.data(), std::size_t(s.data.rows()), std::size_t(s.data.cols()),
                 true);
}

void validate(const StreamCheck& c, const ImuStream& s) {
  checks::rate(c.source, c.stream, s.rate_hz);
  c.time(s.t);
  c.block("acc", s.acc, s.size(), 3, true);
  c.block("gyro", s.gyro, s.size(), 3, true);
  c.block("quat", s.quat, s.size(), 4, true);
}

void validate(const StreamCheck& c, const ForceStream& s) {
  checks::rate(c.source, c.stream, s.rate_hz);
  c.time(s.t);
  c.rows("value", s.value.size(), s.size());
  checks::finite(c.source, c.stream, "value", s.value.data(), s.value.size(), 1, false);
}

void validate(const StreamCheck& c, const MocapStream& s) {
  checks::rate(c.source, c.stream, s.rate_hz);
  c.time(s.t);
  c.block("position", s.position, s.size(), 3, false);
  c.block("quat", s.quat, s.size(), 4, false);
}

void validate(const StreamCheck& c, const LabelStream& s) {
  const std::size_t m = s.t_start.size();
  c.rows("t_end", s.t_end.size(), m, "t_start");
  c.rows("gesture", s.gesture.size(), m, "t_start");
  checks::finite(c.source, c.stream, "t_start", s.t_start.data(), m, 1, false);
  checks::finite(c.source, c.stream, "t_end", s.t_end.data(), m, 1, false);
  for (std::size_t i = 0; i < m; ++i) {
    const std::string row = std::string("[").append(std::to_string(i)) + "]";
    if (s.gesture[i] < 0 || std::size_t(s.gesture[i]) >= s.names.size())
      c.fail("gesture" + row + " = " + std::to_string(s.gesture[i]) + " is out of range of 'names' (" +
             std::to_string(s.names.size()) + " names)");
    if (s.t_start[i] > s.t_end[i])
      c.fail("t_start" + row + " = " + format_number(s.t_start[i]) + " > t_end" + row + " = " +
             format_number(s.t_end[i]));
  }
}

void validate(const StreamCheck& c, const TruthStream& s) {
  c.time(s.t);
  for (const auto& [name, m] : s.series) {
    dataset_name(c, "series", name);
    const std::string dataset = "series/" + name;
    c.rows(dataset, std::size_t(m.rows()), s.size());
    checks::finite(c.source, c.stream, dataset, m.data(), std::size_t(m.rows()), std::size_t(m.cols()), true);
  }
  for (const auto& [name, v] : s.constants) {
    dataset_name(c, "constant", name);
    checks::finite(c.source, c.stream, "constants/" + name, v.data(), v.size(), 1, false);
  }
}

[[noreturn]] void missing(const Recording& r, std::string_view name, const std::filesystem::path& source) {
  std::string have;
  for (const auto& s : streams_in(r)) have += (have.empty() ? "" : ", ") + s;
  throw InputError(source.string() + ": no stream '" + std::string(name) + "' (" +
                   (have.empty() ? std::string("the file has no streams") : "the file has " + have) + ")");
}

// Stream `name` of `r`, which `s` is; InputError naming the file's streams when it is absent.
template <class Stream>
const Stream& present(const std::optional<Stream>& s, const Recording& r, std::string_view name,
                      const std::filesystem::path& source) {
  if (!s) missing(r, name, source);
  return *s;
}

}  // namespace

void validate_recording(const Recording& r, const std::filesystem::path& source) {
  const std::string src = source.string();
  if (r.emg) validate(StreamCheck{src, "emg"}, *r.emg);
  if (r.hand_imu) validate(StreamCheck{src, "hand_imu"}, *r.hand_imu);
  if (r.forearm_imu) validate(StreamCheck{src, "forearm_imu"}, *r.forearm_imu);
  if (r.force) validate(StreamCheck{src, "force"}, *r.force);
  if (r.mocap) validate(StreamCheck{src, "mocap"}, *r.mocap);
  if (r.labels) validate(StreamCheck{src, "labels"}, *r.labels);
  if (r.truth) validate(StreamCheck{src, "truth"}, *r.truth);
}

std::vector<std::string> streams_in(const Recording& r) {
  std::vector<std::string> names;
  if (r.emg) names.emplace_back("emg");
  if (r.hand_imu) names.emplace_back("hand_imu");
  if (r.forearm_imu) names.emplace_back("forearm_imu");
  if (r.force) names.emplace_back("force");
  if (r.mocap) names.emplace_back("mocap");
  if (r.labels) names.emplace_back("labels");
  if (r.truth) names.emplace_back("truth");
  return names;
}

const EmgStream& require_emg(const Recording& r, const std::filesystem::path& source) {
  return present(r.emg, r, "emg", source);
}

const ImuStream& require_imu(const Recording& r, std::string_view name, const std::filesystem::path& source) {
  if (name != "hand_imu" && name != "forearm_imu")
    throw ConfigError(std::string("unknown IMU stream '").append(name) + "' (expected 'hand_imu' or 'forearm_imu')");
  return present(name == "hand_imu" ? r.hand_imu : r.forearm_imu, r, name, source);
}

const ForceStream& require_force(const Recording& r, const std::filesystem::path& source) {
  return present(r.force, r, "force", source);
}

const MocapStream& require_mocap(const Recording& r, const std::filesystem::path& source) {
  return present(r.mocap, r, "mocap", source);
}

const LabelStream& require_labels(const Recording& r, const std::filesystem::path& source) {
  return present(r.labels, r, "labels", source);
}

const TruthStream& require_truth(const Recording& r, const std::filesystem::path& source) {
  return present(r.truth, r, "truth", source);
}

}  // namespace midhmi::io
