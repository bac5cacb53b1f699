// The Decoder from Python (decoder.hpp): the model file and options in;
// vectorised pushes, merged by time through the same session merge as
// `midhmi decode` and `midhmi serve`; outputs one at a time (poll) or as the
// columns of `midhmi decode`'s CSV (decode, poll_all).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <deque>
#include <mutex>

#include "arrays.hpp"
#include "bindings.hpp"
#include "json_convert.hpp"
#include "midhmi/decoder.hpp"
#include "midhmi/decoder/output_columns.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/models/default_model.hpp"
#include "midhmi/models/model_file.hpp"
#include "midhmi/online/command_sink.hpp"
#include "midhmi/online/recorded_input.hpp"
#include "midhmi/online/recording_player.hpp"
#include "midhmi/online/session.hpp"
#include "options.hpp"
#include "quaternions.hpp"
#include "recording_convert.hpp"

namespace midhmi::python {
namespace {

// A field of DecoderOptions::force, by its own name.
template <class T>
Option<DecoderOptions> force_field(std::string name, T decoder::ForcePolicyParams::*member, std::string doc) {
  const std::string key = name;
  return {std::move(name), [member, key](DecoderOptions& o, py::handle v) { o.force.*member = option_value<T>(v, key); },
          [member](const DecoderOptions& o) { return py::cast(o.force.*member); }, std::move(doc)};
}

const OptionTable<DecoderOptions>& decoder_options() {
  using O = DecoderOptions;
  static const OptionTable<O> table = {
      {"gesture_policy",
       [](O& o, py::handle v) { o.gesture_policy = decoder::parse_gesture_policy(option_value<std::string>(v, "gesture_policy")); },
       [](const O& o) { return py::cast(std::string(decoder::to_string(o.gesture_policy))); },
       "the gesture: 'evidence' (the grasp most likely since the grasp began) or 'debounce' (the paper's) (docs/decoder.md)"},
      field("debounce_windows", &O::debounce_windows, "windows of the same prediction before the gesture changes to or from rest"),
      field("evidence_restart_windows", &O::evidence_restart_windows,
            "evidence: windows leaning to another grasp after which a held grasp is decided anew (0: never)"),
      field("evidence_margin", &O::evidence_margin,
            "evidence: nats by which another grasp's summed log-probability must exceed the held grasp's to take its place (0: none)"),
      field("regrasp_debounce_windows", &O::regrasp_debounce_windows,
            "debounce: windows of the same prediction before the gesture changes from a held grasp straight to another"),
      field("regrasp_onset_windows", &O::regrasp_onset_windows,
            "debounce: windows after a grasp's onset during which a change to another grasp needs only debounce_windows"),
      field("probability_windows", &O::probability_windows, "debounce: the decision is the arg-max of the mean probabilities of this many windows"),
      {"force_policy",
       [](O& o, py::handle v) { o.force.policy = decoder::parse_force_policy(option_value<std::string>(v, "force_policy")); },
       [](const O& o) { return py::cast(std::string(decoder::to_string(o.force.policy))); },
       "the grip command: 'latch' (the paper's), 'settled', 'continuous' or 'smoothed' (docs/decoder.md)"},
      force_field("latch_windows", &decoder::ForcePolicyParams::latch_windows, "latch: estimates averaged before the command is held"),
      force_field("settle_windows", &decoder::ForcePolicyParams::settle_windows, "settled: the last estimates that must agree"),
      force_field("settle_band_n", &decoder::ForcePolicyParams::settle_band_n, "settled: how far apart they may be, N"),
      force_field("settle_max_windows", &decoder::ForcePolicyParams::settle_max_windows, "settled: the longest wait before holding anyway"),
      force_field("smoothing_windows", &decoder::ForcePolicyParams::smoothing_windows, "smoothed: the moving average's time constant, windows"),
      field("hand_pose", &O::hand_pose, "False: an armband alone (gesture and grip, no hand IMU and no pose)"),
      field("watchdog_s", &O::watchdog_s, "a needed stream silent longer than this makes the command hold"),
      field("max_gap_s", &O::max_gap_s, "longer gaps invalidate the samples they cover"),
      field("max_speed_m_s", &O::max_speed_m_s, "the command's per-step translation limit"),
      {"pose_detector",
       [](O& o, py::handle v) {
         if (v.is_none()) o.pose_detector.reset();
         else o.pose_detector = parse_detector_kind(option_value<std::string>(v, "pose_detector"));
       },
       [](const O& o) { return o.pose_detector ? py::cast(std::string(to_string(*o.pose_detector))) : py::object(py::none()); },
       "None (the model's stationarity MLP when it has one, SHOE otherwise), 'shoe', 'ared', 'mav' or 'mlp'"},
      {"pose_estimator",
       [](O& o, py::handle v) { o.pose_estimator = parse_estimator_kind(option_value<std::string>(v, "pose_estimator")); },
       [](const O& o) { return py::cast(std::string(to_string(o.pose_estimator))); }, "'soft-zupt', 'ekf' or 'naive'"},
      field("imu_rate_hz", &O::imu_rate_hz, "nominal hand IMU rate, for the detectors' windows"),
      {"q_offset",
       [](O& o, py::handle v) {
         if (v.is_none()) o.q_offset.reset();
         else o.q_offset = quaternion_arg(v, "option 'q_offset'");
       },
       [](const O& o) { return o.q_offset ? py::object(wxyz(*o.q_offset)) : py::object(py::none()); },
       "this session's world_q_imuworld (w, x, y, z), in place of the model file's; None: the file's"},
      {"hand_gravity",
       [](O& o, py::handle v) { o.hand_gravity = parse_gravity_mode(option_value<std::string>(v, "hand_gravity")); },
       [](const O& o) { return py::cast(std::string(to_string(o.hand_gravity))); },
       "what the hand IMU's acc holds: 'included' (specific force) or 'removed'"},
      {"hand_attitude",
       [](O& o, py::handle v) { o.hand_attitude = parse_attitude_source(option_value<std::string>(v, "hand_attitude")); },
       [](const O& o) { return py::cast(std::string(to_string(o.hand_attitude))); },
       "'quaternion' (the hand IMU's own, when pushed) or 'filter' (the attitude filter)"},
      field("max_abs_emg", &O::max_abs_emg, "sEMG beyond this (the recording's units) is rejected"),
      field("max_acc_m_s2", &O::max_acc_m_s2, "accelerations beyond this are rejected"),
      field("max_gyro_rad_s", &O::max_gyro_rad_s, "angular rates beyond this are rejected"),
      field("max_quat_norm_error", &O::max_quat_norm_error, "| |q| - 1 | above this: not a unit quaternion, rejected"),
      field("output_queue", &O::output_queue, "outputs the C++ Decoder keeps until polled"),
  };
  return table;
}

// One stream's place in a decoder's session: each push loads that block's
// samples (the recording input over them) and records what the Decoder
// said to each.
class BlockSlot final : public online::Input {
 public:
  explicit BlockSlot(online::StreamRole role) : role_(role), name_(std::string("push:") + online::role_name(role)) {}
  void load(std::unique_ptr<online::Input> samples, std::vector<std::uint8_t>* log) {
    samples_ = std::move(samples);
    log_ = log;
  }
  void clear() noexcept {
    samples_.reset();
    log_ = nullptr;
  }
  online::StreamRole role() const noexcept override { return role_; }
  const std::string& name() const noexcept override { return name_; }
  bool empty() const noexcept override { return !samples_ || samples_->empty(); }
  double front_t() const noexcept override { return samples_->front_t(); }
  bool ended() const noexcept override { return empty(); }  // a block never waits for more
  online::Pushed push_front(Decoder& d) noexcept override {
    const online::Pushed p = samples_->push_front(d);
    if (log_) log_->push_back(std::uint8_t(p.admission));  // reserved for every sample: no allocation
    return p;
  }

 private:
  online::StreamRole role_;
  std::string name_;
  std::unique_ptr<online::Input> samples_;
  std::vector<std::uint8_t>* log_ = nullptr;
};

// What the package adds around a Decoder: a session whose merge the pushes
// go through (kept from push to push, as a live one), and the outputs it
// polled, until the caller takes them. One call at a time: the GIL is
// released inside calls.
struct PyDecoder {
  explicit PyDecoder(Decoder d)
      : decoder(std::move(d)),
        columns(decoder::output_columns(decoder.class_names())),
        sink([this](const DecoderOutput& o, const online::CommandContext&) { pending.push_back(o); }) {
    new_session();
  }
  // A new session for the same decoder (after reset()).
  void new_session() {
    session.reset();
    session = std::make_unique<online::Session>(decoder);
    for (auto role : {online::StreamRole::emg, online::StreamRole::hand_imu, online::StreamRole::forearm_imu}) {
      auto slot = std::make_unique<BlockSlot>(role);
      slots[int(role)] = slot.get();
      session->add_input(std::move(slot));
    }
    session->add_sink(sink);
  }

  Decoder decoder;
  std::vector<std::string> columns;
  std::deque<DecoderOutput> pending;
  online::CallbackSink sink;
  std::unique_ptr<online::Session> session;  // after the decoder: destroyed before it
  BlockSlot* slots[3] = {};
  std::mutex mutex;
};

PyDecoder* make_decoder(const std::filesystem::path& model, const py::kwargs& kwargs) {
  DecoderOptions o;
  apply_options(o, decoder_options(), kwargs, "Decoder");
  py::gil_scoped_release unlocked;
  return new PyDecoder(Decoder::from_file(model, o));
}

// The rows of outputs as the columns of `midhmi decode`, by name.
py::dict columns_of(const std::vector<std::string>& columns, const std::vector<double>& rows) {
  const std::size_t k = columns.size(), n = rows.size() / k;
  py::dict out;
  for (std::size_t c = 0; c < k; ++c) {
    py::array_t<double> a{py::ssize_t(n)};
    double* p = a.mutable_data();
    for (std::size_t i = 0; i < n; ++i) p[i] = rows[i * k + c];
    out[py::str(columns[c])] = a;
  }
  return out;
}

void append_row(const PyDecoder& self, const DecoderOutput& o, std::vector<double>& rows) {
  const std::size_t at = rows.size();
  rows.resize(at + self.columns.size());
  decoder::output_row(o, std::span<double>(rows.data() + at, self.columns.size()));
}

// One block of samples of any of the streams, pushed in time order through
// the session merge (on equal times: sEMG, hand, forearm), the Decoder
// polled after every push. Returns the admission of every sample.
py::dict push_block(PyDecoder& self, const io::Recording& block) {
  std::vector<std::uint8_t> logs[3];
  {
    py::gil_scoped_release unlocked;
    std::lock_guard lock(self.mutex);
    // The slots refer to this block's samples: emptied however the call ends.
    struct Unload {
      PyDecoder& d;
      ~Unload() {
        for (BlockSlot* slot : d.slots) slot->clear();
      }
    } unload{self};
    for (auto& in : online::recorded_inputs(block, self.decoder, "push")) {
      const int role = int(in->role());
      logs[role].reserve(role == int(online::StreamRole::emg)    ? block.emg->size()
                         : role == int(online::StreamRole::hand_imu) ? block.hand_imu->size()
                                                                 : block.forearm_imu->size());
      self.slots[role]->load(std::move(in), &logs[role]);
    }
    self.session->play(/*flush=*/false);
  }
  py::dict out;
  if (block.emg->size() > 0) out["emg"] = vector_array(logs[0]);
  if (block.hand_imu) out["hand_imu"] = vector_array(logs[1]);
  if (block.forearm_imu) out["forearm_imu"] = vector_array(logs[2]);
  return out;
}

// A block with the model's sEMG layout, empty unless filled.
io::Recording empty_block(const PyDecoder& self) {
  io::Recording r;
  r.emg.emplace();
  r.emg->rate_hz = self.decoder.emg_rate_hz();
  r.emg->data.resize(0, self.decoder.emg_channels());
  return r;
}

// Arguments of one stream as a recording stream, checked as a recording's are.
io::EmgStream emg_stream(const PyDecoder& self, py::handle t_obj, py::handle x_obj, const std::string& who) {
  const Array<double> t = time_array(t_obj, who + ": t");
  const Array<float> x = as_array<float>(x_obj, who + ": x");
  check_shape(x, who + ": x", {{-1, "N"}, {self.decoder.emg_channels(), "C"}});
  check_rows(x, who + ": x", t.size(), "t");
  require_finite(x, who + ": x");
  io::EmgStream s;
  s.t.assign(t.data(), t.data() + t.size());
  s.data = Eigen::Map<const io::Rows<float>>(x.data(), x.shape(0), x.shape(1));
  s.rate_hz = self.decoder.emg_rate_hz();
  return s;
}

io::Rows<double> imu_rows(py::handle obj, const std::string& name, long cols, py::ssize_t n) {
  const Array<double> a = as_array<double>(obj, name);
  check_shape(a, name, {{-1, "N"}, {cols, cols == 3 ? "3" : "4"}});
  check_rows(a, name, n, "t");
  require_finite(a, name);
  return Eigen::Map<const io::Rows<double>>(a.data(), a.shape(0), a.shape(1));
}

io::ImuStream hand_stream(py::handle t_obj, py::handle acc, py::handle gyro, py::handle quat, const std::string& who) {
  const Array<double> t = time_array(t_obj, who + ": t");
  io::ImuStream s;
  s.t.assign(t.data(), t.data() + t.size());
  s.acc = imu_rows(acc, who + ": acc", 3, t.size());
  s.gyro = imu_rows(gyro, who + ": gyro", 3, t.size());
  if (!quat.is_none()) s.quat = imu_rows(quat, who + ": quat", 4, t.size());
  return s;
}

io::ImuStream forearm_stream(py::handle t_obj, py::handle quat, const std::string& who) {
  const Array<double> t = time_array(t_obj, who + ": t");
  io::ImuStream s;
  s.t.assign(t.data(), t.data() + t.size());
  s.quat = imu_rows(quat, who + ": quat", 4, t.size());
  return s;
}

py::dict stats_dict(const DecoderStats& s) {
  py::dict d;
  d["emg_samples"] = s.emg_samples, d["hand_imu_samples"] = s.hand_imu_samples, d["forearm_imu_samples"] = s.forearm_imu_samples;
  d["rejected_emg"] = s.rejected_emg, d["rejected_hand"] = s.rejected_hand, d["rejected_forearm"] = s.rejected_forearm;
  d["windows"] = s.windows, d["invalid_windows"] = s.invalid_windows, d["holds"] = s.holds;
  d["dropped_outputs"] = s.dropped_outputs, d["gaps"] = s.gaps;
  return d;
}

std::vector<std::string> flag_names(std::uint32_t flags) {
  std::vector<std::string> names;
  for_each_flag(flags, [&](std::string_view n) { names.emplace_back(n); });
  return names;
}

constexpr const char* kDecoderDoc = R"(The Decoder (docs/decoder.md): a model file and options in, one output per window step.

    d = midhmi.Decoder("model.safetensors", pose_estimator="ekf")
    out = d.decode("session.h5")            # the columns of `midhmi decode`, as arrays
    d.push(emg=midhmi.EmgStream(t, x, rate_hz=d.emg_rate_hz), hand_imu=..., forearm_imu=...)
    o = d.poll()                              # a DecoderOutput, or None

Options (keyword arguments, the C++ DecoderOptions' fields):
)";

}  // namespace

void bind_decoder(py::module_& m) {
  py::class_<DecoderOutput>(m, "DecoderOutput", "One output of the Decoder (a window step or a hold).")
      .def_readonly("t", &DecoderOutput::t, "session time of the window's last sEMG sample (or of the hold), s")
      .def_readonly("window", &DecoderOutput::window, "window index since the start (-1 for a hold without a window)")
      .def_readonly("valid", &DecoderOutput::valid)
      .def_readonly("flags", &DecoderOutput::flags, "why not valid: bits, see flag_names")
      .def_property_readonly("flag_names", [](const DecoderOutput& o) { return flag_names(o.flags); })
      .def_property_readonly("probabilities", [](const DecoderOutput& o) { return eigen_array(o.probabilities); },
                             "ADF-Net's softmax, one per class (float32)")
      .def_readonly("predicted", &DecoderOutput::predicted, "arg-max of this window (an index into class_names)")
      .def_readonly("gesture", &DecoderOutput::gesture, "the decided gesture (an index into class_names)")
      .def_readonly("gesture_valid", &DecoderOutput::gesture_valid, "the gesture and grip come from this window (False: held over a gap)")
      .def_readonly("force_estimate", &DecoderOutput::force_estimate, "MCF-Net's estimate this window, N")
      .def_readonly("grip_force", &DecoderOutput::grip_force, "the force command after the policy, N")
      .def_readonly("pose_valid", &DecoderOutput::pose_valid)
      .def_readonly("has_pose", &DecoderOutput::has_pose, "the session has a hand pose (DecoderOptions.hand_pose)")
      .def_property_readonly("hand_position", [](const DecoderOutput& o) { return eigen_array(o.hand_position); }, "p_hat(t), world, m")
      .def_property_readonly("hand_orientation", [](const DecoderOutput& o) { return wxyz(o.hand_orientation); }, "W_q_H(t), w x y z")
      .def_property_readonly("delta_p", [](const DecoderOutput& o) { return eigen_array(o.delta_p); }, "hand translation since the last output, m")
      .def_property_readonly("robot_position", [](const DecoderOutput& o) { return eigen_array(o.robot_position); }, "p_Rc(t+1), m")
      .def_property_readonly("robot_orientation", [](const DecoderOutput& o) { return wxyz(o.robot_orientation); }, "W_q_Rc(t+1), w x y z")
      .def("__repr__", [](const DecoderOutput& o) {
        return "DecoderOutput(t=" + py::repr(py::float_(o.t)).cast<std::string>() + ", window=" + std::to_string(o.window) +
               ", gesture=" + std::to_string(o.gesture) + ", grip_force=" + py::repr(py::float_(o.grip_force)).cast<std::string>() +
               ", " + describe_flags(o.flags) + ")";
      });

  std::vector<std::string> admissions;
  for (auto a : {Admission::accepted, Admission::wrong_channel_count, Admission::not_finite, Admission::out_of_range,
                 Admission::not_unit_quaternion, Admission::out_of_order})
    admissions.emplace_back(to_string(a));
  m.attr("ADMISSIONS") = py::tuple(py::cast(admissions));
  m.attr("DECODER_OPTIONS") = option_values(DecoderOptions{}, decoder_options());

  py::class_<PyDecoder>(m, "Decoder", (kDecoderDoc + option_docs(decoder_options())).c_str())
      .def(py::init(&make_decoder), py::arg("model"))
      .def_static(
          "from_file", [](const std::filesystem::path& model, const py::kwargs& kw) { return make_decoder(model, kw); },
          py::arg("model"), "The same as Decoder(model, **options).")
      .def(
          "push",
          [](PyDecoder& self, py::handle emg, py::handle hand_imu, py::handle forearm_imu) {
            io::Recording r = empty_block(self);
            py::object recording = py::module_::import("midhmi.recording").attr("Recording")();
            recording.attr("emg") = emg;
            recording.attr("hand_imu") = hand_imu;
            recording.attr("forearm_imu") = forearm_imu;
            io::Recording given = recording_from_python(recording, "push");
            if (given.emg) r.emg = std::move(given.emg);
            r.hand_imu = std::move(given.hand_imu);
            r.forearm_imu = std::move(given.forearm_imu);
            return push_block(self, r);
          },
          py::arg("emg") = py::none(), py::arg("hand_imu") = py::none(), py::arg("forearm_imu") = py::none(),
          "Pushes blocks of samples of the streams given (midhmi.EmgStream at the model's rate, midhmi.ImuStream) in time\n"
          "order across the streams, through the session merge of `midhmi decode` (on equal times sEMG, then hand, then\n"
          "forearm), polling the Decoder after each push; the outputs wait for poll()/poll_all(). The arrays are checked as a\n"
          "recording's (InputError). Returns the admission of every sample per stream: uint8 codes, names in ADMISSIONS.")
      .def(
          "push_emg",
          [](PyDecoder& self, py::handle t, py::handle x) {
            io::Recording r = empty_block(self);
            r.emg = emg_stream(self, t, x, "Decoder.push_emg");
            py::dict a = push_block(self, r);
            return a.contains("emg") ? py::object(a["emg"]) : py::object(py::array_t<std::uint8_t>(0));
          },
          py::arg("t"), py::arg("x"),
          "sEMG samples: t float64 [N] (s, increasing), x float32 [N, channels] (raw units). Returns each sample's admission.")
      .def(
          "push_hand_imu",
          [](PyDecoder& self, py::handle t, py::handle acc, py::handle gyro, py::handle quat) {
            io::Recording r = empty_block(self);
            r.hand_imu = hand_stream(t, acc, gyro, quat, "Decoder.push_hand_imu");
            return py::object(push_block(self, r)["hand_imu"]);
          },
          py::arg("t"), py::arg("acc"), py::arg("gyro"), py::arg("quat") = py::none(),
          "Hand IMU samples: t [N], acc [N, 3] (m/s^2, body frame, as hand_gravity says), gyro [N, 3] (rad/s),\n"
          "quat [N, 4] (imuworld_q_hand, w x y z) or None; float64. Returns each sample's admission.")
      .def(
          "push_forearm_imu",
          [](PyDecoder& self, py::handle t, py::handle quat) {
            io::Recording r = empty_block(self);
            r.forearm_imu = forearm_stream(t, quat, "Decoder.push_forearm_imu");
            return py::object(push_block(self, r)["forearm_imu"]);
          },
          py::arg("t"), py::arg("quat"),
          "Forearm IMU orientations: t [N], quat [N, 4] (imuworld_q_forearm, w x y z), float64. Returns each admission.")
      .def(
          "poll",
          [](PyDecoder& self, std::optional<double> now) -> py::object {
            std::lock_guard lock(self.mutex);
            if (!self.pending.empty()) {
              DecoderOutput o = std::move(self.pending.front());
              self.pending.pop_front();
              return py::cast(std::move(o));
            }
            DecoderOutput o;
            if (self.decoder.poll(o, now)) return py::cast(std::move(o));
            return py::none();
          },
          py::arg("now") = py::none(),
          "The next output (a DecoderOutput), or None when no window step or hold is due. `now`: the session time for\n"
          "the watchdog (default: the newest sample's).")
      .def(
          "poll_all",
          [](PyDecoder& self, std::optional<double> now) {
            std::vector<double> rows;
            {
              py::gil_scoped_release unlocked;
              std::lock_guard lock(self.mutex);
              for (const auto& o : self.pending) append_row(self, o, rows);
              self.pending.clear();
              DecoderOutput o;
              while (self.decoder.poll(o, now)) append_row(self, o, rows);
            }
            return columns_of(self.columns, rows);
          },
          py::arg("now") = py::none(), "Every output due now, as the columns of `midhmi decode` (a dict of float64 arrays).")
      .def(
          "flush",
          [](PyDecoder& self) {
            py::gil_scoped_release unlocked;
            std::lock_guard lock(self.mutex);
            self.decoder.flush();
            DecoderOutput o;
            while (self.decoder.poll(o)) self.pending.push_back(o);
          },
          "The streams have ended: every sEMG sample still waiting for the IMUs is decided; the windows that complete\n"
          "become outputs (for poll()/poll_all()).")
      .def(
          "decode",
          [](PyDecoder& self, py::handle recording) {
            std::string source = "recording";
            io::Recording r;
            if (auto path = path_of(recording)) {
              source = *path;
              py::gil_scoped_release unlocked;
              r = io::read_recording(*path);
            } else {
              r = recording_from_python(recording, source);
            }
            std::vector<double> rows;
            {
              py::gil_scoped_release unlocked;
              std::lock_guard lock(self.mutex);
              self.decoder.reset();
              self.pending.clear();
              self.new_session();
              online::play_recording(self.decoder, r, [&](const DecoderOutput& o) { append_row(self, o, rows); }, source);
            }
            return columns_of(self.columns, rows);
          },
          py::arg("recording"),
          "Decodes a whole session (a midhmi.Recording, or a recording file's path) as `midhmi decode` does: reset(), then\n"
          "every sample in time order through the session merge, then flush(). Returns the CSV's columns (output_columns)\n"
          "as a dict of float64 arrays, one value per output: the same numbers, bit for bit.")
      .def(
          "reset",
          [](PyDecoder& self) {
            std::lock_guard lock(self.mutex);
            self.decoder.reset();
            self.pending.clear();
            self.new_session();
          },
          "A new session with the same model and options (statistics zeroed; no file is read).")
      .def(
          "set_robot_pose",
          [](PyDecoder& self, py::handle position, py::handle orientation) {
            const Array<double> p = as_array<double>(position, "Decoder.set_robot_pose: position");
            check_shape(p, "Decoder.set_robot_pose: position", {{3, "3"}});
            require_finite(p, "Decoder.set_robot_pose: position");
            const Quatd q = quaternion_arg(orientation, "Decoder.set_robot_pose: orientation");
            std::lock_guard lock(self.mutex);
            self.decoder.set_robot_pose(Eigen::Vector3d(p.data()[0], p.data()[1], p.data()[2]), q);
          },
          py::arg("position"), py::arg("orientation"),
          "The robot's measured pose (m; w x y z): the next command is p_R(t) + delta_p.")
      .def_property_readonly("stats", [](PyDecoder& self) { return stats_dict(self.decoder.stats()); })
      .def_property_readonly("metadata",
                             [](PyDecoder& self) { return json_to_python(nlohmann::json::parse(self.decoder.metadata().to_json_string())); },
                             "The model file's metadata (networks, preprocessing, window, calibration, wrist, ...), a dict.")
      .def_property_readonly("class_names", [](PyDecoder& self) { return self.decoder.class_names(); })
      .def_property_readonly("columns", [](PyDecoder& self) { return self.columns; }, "output_columns(class_names)")
      .def_property_readonly("emg_channels", [](PyDecoder& self) { return self.decoder.emg_channels(); })
      .def_property_readonly("emg_rate_hz", [](PyDecoder& self) { return self.decoder.emg_rate_hz(); })
      .def_property_readonly("window_length", [](PyDecoder& self) { return self.decoder.window_length(); }, "sEMG samples per window")
      .def_property_readonly("window_step", [](PyDecoder& self) { return self.decoder.window_step(); }, "sEMG samples between windows")
      .def_property_readonly("window_step_s", [](PyDecoder& self) { return self.decoder.window_step_s(); });

  m.def(
      "output_columns", [](const std::vector<std::string>& classes) { return decoder::output_columns(classes); }, py::arg("classes"),
      "The columns of `midhmi decode`'s CSV for a model's classes: t, window, valid, flags, predicted, gesture, p_<class>...,\n"
      "force_estimate, grip_force, pose_valid, hand_px..hand_pz, hand_qw..hand_qz, delta_px..delta_pz, robot_px..robot_pz,\n"
      "robot_qw..robot_qz.");
  m.def(
      "default_model_for", [](int channels) { return models::default_model_for(channels); }, py::arg("emg_channels"),
      "The shipped default model file for recordings of that many sEMG channels (as `midhmi decode` without --model).");
  m.def("describe_flags", &describe_flags, py::arg("flags"), "The flags' names, comma-separated (\"gap,no_pose\"); \"ok\" for none.");
}

}  // namespace midhmi::python
