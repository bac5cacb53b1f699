#include "recording_convert.hpp"

#include <pybind11/stl.h>

#include <cstring>

#include "arrays.hpp"
#include "midhmi/io/recording_file.hpp"

namespace midhmi::python {
namespace {

std::vector<double> times(py::handle stream, const char* field, const std::string& name) {
  const std::string arg = name + "." + field;
  Array<double> t = as_array<double>(stream.attr(field), arg);
  check_shape(t, arg, {{-1, "N"}});
  return std::vector<double>(t.data(), t.data() + t.size());
}

// An [N, cols] block (cols -1: any), or empty (0 rows) when the field is None and optional.
template <class T>
io::Rows<T> rows(py::handle stream, const char* field, const std::string& name, long cols, std::size_t n, bool optional) {
  const std::string arg = name + "." + field;
  py::object value = stream.attr(field);
  if (value.is_none()) {
    if (!optional) throw InputError(arg + " is None");
    return io::Rows<T>(0, cols < 0 ? 0 : cols);
  }
  Array<T> a = as_array<T>(value, arg);
  check_shape(a, arg, {{-1, "N"}, {cols, "C"}});
  check_rows(a, arg, py::ssize_t(n), name + ".t");
  return Eigen::Map<const io::Rows<T>>(a.data(), a.shape(0), a.shape(1));
}

std::vector<double> values(py::handle obj, const std::string& arg) {
  Array<double> a = as_array<double>(obj, arg);
  check_shape(a, arg, {{-1, "N"}});
  return std::vector<double>(a.data(), a.data() + a.size());
}

io::ImuStream imu_from(py::handle s, const std::string& name) {
  io::ImuStream out;
  out.t = times(s, "t", name);
  out.acc = rows<double>(s, "acc", name, 3, out.t.size(), true);
  out.gyro = rows<double>(s, "gyro", name, 3, out.t.size(), true);
  out.quat = rows<double>(s, "quat", name, 4, out.t.size(), true);
  out.rate_hz = s.attr("rate_hz").cast<double>();
  out.gravity = parse_gravity_mode(s.attr("gravity").cast<std::string>());
  return out;
}

// An [N, k] block as an array; None for an absent part (0 rows) unless `keep_empty`.
template <class T>
py::object rows_array(const io::Rows<T>& m, bool keep_empty = false) {
  if (m.rows() == 0 && !keep_empty) return py::none();
  py::array_t<T> a({py::ssize_t(m.rows()), py::ssize_t(m.cols())});
  std::memcpy(a.mutable_data(), m.data(), sizeof(T) * std::size_t(m.size()));
  return a;
}

}  // namespace

std::optional<std::string> path_of(py::handle obj) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::hasattr(obj, "__fspath__")) return py::str(obj.attr("__fspath__")()).cast<std::string>();
  return std::nullopt;
}

io::Recording recording_from_python(py::handle r, const std::string& name) {
  if (r.is_none()) throw InputError(name + " is None");
  if (!py::hasattr(r, "emg") || !py::hasattr(r, "labels"))
    throw InputError(name + ": expected a midhmi.Recording, got " + std::string(py::str(py::type::of(r).attr("__name__"))));
  io::Recording out;
  out.subject = py::str(r.attr("subject"));
  out.session = py::str(r.attr("session"));
  out.device = py::str(r.attr("device"));
  out.notes = py::str(r.attr("notes"));
  if (py::object s = r.attr("emg"); !s.is_none()) {
    const std::string n = name + ".emg";
    io::EmgStream e;
    e.t = times(s, "t", n);
    e.data = rows<float>(s, "data", n, -1, e.t.size(), false);
    e.rate_hz = s.attr("rate_hz").cast<double>();
    e.layout = py::str(s.attr("layout"));
    e.pitch_mm = s.attr("pitch_mm").cast<double>();
    out.emg = std::move(e);
  }
  if (py::object s = r.attr("hand_imu"); !s.is_none()) out.hand_imu = imu_from(s, name + ".hand_imu");
  if (py::object s = r.attr("forearm_imu"); !s.is_none()) out.forearm_imu = imu_from(s, name + ".forearm_imu");
  if (py::object s = r.attr("force"); !s.is_none()) {
    io::ForceStream f;
    f.t = times(s, "t", name + ".force");
    f.value = values(s.attr("value"), name + ".force.value");
    if (f.value.size() != f.t.size())
      throw InputError(name + ".force.value has " + std::to_string(f.value.size()) + " rows, " + name + ".force.t has " +
                       std::to_string(f.t.size()));
    f.rate_hz = s.attr("rate_hz").cast<double>();
    out.force = std::move(f);
  }
  if (py::object s = r.attr("mocap"); !s.is_none()) {
    const std::string n = name + ".mocap";
    io::MocapStream m;
    m.t = times(s, "t", n);
    m.position = rows<double>(s, "position", n, 3, m.t.size(), false);
    m.quat = rows<double>(s, "quat", n, 4, m.t.size(), false);
    m.rate_hz = s.attr("rate_hz").cast<double>();
    out.mocap = std::move(m);
  }
  if (py::object s = r.attr("labels"); !s.is_none()) {
    const std::string n = name + ".labels";
    io::LabelStream l;
    l.t_start = values(s.attr("t_start"), n + ".t_start");
    l.t_end = values(s.attr("t_end"), n + ".t_end");
    l.gesture = int_vector(s.attr("gesture"), n + ".gesture");
    for (py::handle x : s.attr("names")) l.names.push_back(py::str(x));
    out.labels = std::move(l);
  }
  if (py::object s = r.attr("truth"); !s.is_none()) {
    const std::string n = name + ".truth";
    io::TruthStream tr;
    tr.t = times(s, "t", n);
    for (auto [key, value] : s.attr("series").cast<py::dict>()) {
      const std::string arg = n + ".series['" + py::str(key).cast<std::string>() + "']";
      Array<double> a = as_array<double>(value, arg);
      check_shape(a, arg, {{-1, "N"}, {-1, "k"}});
      tr.series[py::str(key)] = Eigen::Map<const io::Rows<double>>(a.data(), a.shape(0), a.shape(1));
    }
    for (auto [key, value] : s.attr("constants").cast<py::dict>())
      tr.constants[py::str(key)] = values(value, n + ".constants['" + py::str(key).cast<std::string>() + "']");
    out.truth = std::move(tr);
  }
  io::validate_recording(out, name);
  return out;
}

py::object recording_to_python(const io::Recording& r) {
  py::module_ m = py::module_::import("midhmi.recording");
  py::dict kw;
  kw["subject"] = r.subject;
  kw["session"] = r.session;
  kw["device"] = r.device;
  kw["notes"] = r.notes;
  if (r.emg)
    kw["emg"] = m.attr("EmgStream")(vector_array(r.emg->t), rows_array(r.emg->data), r.emg->rate_hz, r.emg->layout, r.emg->pitch_mm);
  auto imu = [&](const io::ImuStream& s) {
    return m.attr("ImuStream")(vector_array(s.t), rows_array(s.acc), rows_array(s.gyro), rows_array(s.quat), s.rate_hz,
                               std::string(to_string(s.gravity)));
  };
  if (r.hand_imu) kw["hand_imu"] = imu(*r.hand_imu);
  if (r.forearm_imu) kw["forearm_imu"] = imu(*r.forearm_imu);
  if (r.force) kw["force"] = m.attr("ForceStream")(vector_array(r.force->t), vector_array(r.force->value), r.force->rate_hz);
  if (r.mocap)
    kw["mocap"] = m.attr("MocapStream")(vector_array(r.mocap->t), rows_array(r.mocap->position), rows_array(r.mocap->quat),
                                        r.mocap->rate_hz);
  if (r.labels)
    kw["labels"] = m.attr("LabelStream")(vector_array(r.labels->t_start), vector_array(r.labels->t_end),
                                         vector_array(r.labels->gesture), r.labels->names);
  if (r.truth) {
    py::dict series, constants;
    for (const auto& [k, v] : r.truth->series) series[py::str(k)] = rows_array(v, true);
    for (const auto& [k, v] : r.truth->constants) constants[py::str(k)] = vector_array(v);
    kw["truth"] = m.attr("TruthStream")(vector_array(r.truth->t), series, constants);
  }
  return m.attr("Recording")(**kw);
}

}  // namespace midhmi::python
