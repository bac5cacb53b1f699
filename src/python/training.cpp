// Training from Python: midhmi.train() is `midhmi train` (train_model.hpp)
// with the command line's options as keyword arguments, and TrainingSet
// gives the training windows that build_dataset() makes (the alignment,
// filters, windows and normalisation of `midhmi train` and the Decoder)
// as arrays, for trainers of other engines (midhmi.torch.ddp).
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <set>
#include <thread>

#include "arrays.hpp"
#include "bindings.hpp"
#include "json_convert.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/train/parent_adaptation.hpp"
#include "midhmi/train/session_rows.hpp"
#include "midhmi/train/statistics_adaptation.hpp"
#include "midhmi/train/train_model.hpp"
#include "options.hpp"
#include "quaternions.hpp"
#include "recording_convert.hpp"

namespace midhmi::python {
namespace {

using train::TrainConfig;

void at_least(int v, int least, const std::string& name) {
  if (v < least) throw ConfigError(name + " must be at least " + std::to_string(least));
}

// The options of `midhmi train` (docs/training.md), named as on its command
// line with '_' for '-'; flags are booleans.
const OptionTable<TrainConfig>& train_options() {
  using C = TrainConfig;
  auto integer = [](const char* name, int C::*member, int least, const char* doc) {
    return Option<C>{name,
                     [=](C& c, py::handle v) {
                       c.*member = option_value<int>(v, name);
                       at_least(c.*member, least, name);
                     },
                     [=](const C& c) { return py::cast(c.*member); }, doc};
  };
  auto epochs = [](const char* name, train::OptimiserOptions& (*of)(C&), const train::OptimiserOptions& (*of_c)(const C&),
                   const char* doc) {
    return Option<C>{name,
                     [=](C& c, py::handle v) {
                       of(c).epochs = option_value<int>(v, name);
                       at_least(of(c).epochs, 1, name);
                     },
                     [=](const C& c) { return py::cast(of_c(c).epochs); }, doc};
  };
  auto augment = [](const char* name, double train::AugmentOptions::*member, const char* doc) {
    return Option<C>{name,
                     [=](C& c, py::handle v) {
                       c.adf.augment.*member = v.is_none() ? 0.0 : option_value<double>(v, name);
                       c.adf.augment.validate();
                     },
                     [=](const C& c) { return py::cast(c.adf.augment.*member); }, doc};
  };
  static const OptionTable<C> table = {
      {"fusion",
       [](C& c, py::handle v) {
         const std::string name = option_value<std::string>(v, "fusion");
         for (auto f : {models::AdfFusion::dual, models::AdfFusion::data, models::AdfFusion::feature, models::AdfFusion::emg_only})
           if (models::to_string(f) == name) return void(c.fusion = f);
         throw ConfigError("unknown fusion '" + name + "' (expected dual, data, feature or emg_only)");
       },
       [](const C& c) { return py::cast(models::to_string(c.fusion)); }, "ADF-Net's fusion: dual, data, feature or emg_only"},
      {"no_attention", [](C& c, py::handle v) { c.attention = !option_value<bool>(v, "no_attention"); },
       [](const C& c) { return py::cast(!c.attention); }, "ADF-Net and MCF-Net without channel and temporal attention"},
      {"force_fusion",
       [](C& c, py::handle v) {
         if (v.is_none()) return void(c.force_fusion.reset());
         const std::string name = option_value<std::string>(v, "force_fusion");
         if (name != "dual" && name != "emg_only") throw ConfigError("unknown force_fusion '" + name + "' (expected dual or emg_only)");
         c.force_fusion = name == "dual" ? models::McfFusion::dual : models::McfFusion::emg_only;
       },
       [](const C& c) { return c.force_fusion ? py::cast(models::to_string(*c.force_fusion)) : py::object(py::none()); },
       "MCF-Net's inputs, dual or emg_only (None: dual, emg_only with fusion emg_only)"},
      epochs("epochs", [](C& c) -> train::OptimiserOptions& { return c.adf.optimiser; },
             [](const C& c) -> const train::OptimiserOptions& { return c.adf.optimiser; }, "ADF-Net epochs"),
      epochs("force_epochs", [](C& c) -> train::OptimiserOptions& { return c.mcf.optimiser; },
             [](const C& c) -> const train::OptimiserOptions& { return c.mcf.optimiser; }, "MCF-Net epochs"),
      epochs("zupt_epochs", [](C& c) -> train::OptimiserOptions& { return c.mlp.optimiser; },
             [](const C& c) -> const train::OptimiserOptions& { return c.mlp.optimiser; }, "stationarity MLP epochs"),
      {"batch",
       [](C& c, py::handle v) {
         c.adf.optimiser.batch = option_value<int>(v, "batch");
         at_least(c.adf.optimiser.batch, 1, "batch");
       },
       [](const C& c) { return py::cast(c.adf.optimiser.batch); }, "ADF-Net windows per step"},
      {"lr",
       [](C& c, py::handle v) {
         const double lr = option_value<double>(v, "lr");
         if (!(lr > 0)) throw ConfigError("lr must be positive");
         c.adf.optimiser.lr = c.mcf.optimiser.lr = c.mlp.optimiser.lr = lr;
       },
       [](const C& c) { return py::cast(c.adf.optimiser.lr); }, "Adam's learning rate for every network"},
      {"patience",
       [](C& c, py::handle v) { c.adf.optimiser.patience = c.mcf.optimiser.patience = c.mlp.optimiser.patience = option_value<int>(v, "patience"); },
       [](const C& c) { return py::cast(c.adf.optimiser.patience); }, "early stopping after this many epochs without a better validation score (0: off)"},
      {"dropout", [](C& c, py::handle v) { c.adf.dropout = option_value<double>(v, "dropout"); },
       [](const C& c) { return py::cast(c.adf.dropout); }, "ADF-Net dropout before fc2"},
      {"sequence",
       [](C& c, py::handle v) {
         c.mcf.sequence = option_value<int>(v, "sequence");
         at_least(c.mcf.sequence, 1, "sequence");
       },
       [](const C& c) { return py::cast(c.mcf.sequence); }, "MCF-Net windows per sequence (truncated BPTT length)"},
      {"window",
       [](C& c, py::handle v) {
         c.timing.length_s = option_value<double>(v, "window");
         if (!(c.timing.length_s > 0)) throw ConfigError("window must be positive");
       },
       [](const C& c) { return py::cast(c.timing.length_s); }, "window length, s"},
      {"step",
       [](C& c, py::handle v) {
         c.timing.step_s = option_value<double>(v, "step");
         if (!(c.timing.step_s > 0)) throw ConfigError("step must be positive");
       },
       [](const C& c) { return py::cast(c.timing.step_s); }, "window step, s"},
      integer("hidden", &C::hidden, 1, "ADF-Net fc1 width"),
      {"kernel",
       [](C& c, py::handle v) {
         c.kernel = option_value<int>(v, "kernel");
         if (c.kernel < 1 || c.kernel % 2 == 0) throw ConfigError("kernel must be odd and positive");
       },
       [](const C& c) { return py::cast(c.kernel); }, "convolution kernel of the feature extractors (odd)"},
      integer("fe_blocks", &C::fe_blocks, 1, "residual blocks per feature extractor"),
      integer("lstm_hidden", &C::lstm_hidden, 1, "MCF-Net LSTM width"),
      {"preprocessing",
       [](C& c, py::handle v) {
         if (py::isinstance<py::dict>(v)) return void(c.preprocessing = json_from_python(v));
         c.preprocessing = train::preprocessing_setting(option_value<std::string>(v, "preprocessing"), "preprocessing");
       },
       [](const C& c) { return c.preprocessing ? json_to_python(*c.preprocessing) : py::cast("auto"); },
       "sEMG filters: 'auto' (20-450 Hz band-pass + mains notch at rates >= 1 kHz, none below), 'none', a JSON file or a dict"},
      {"mains", [](C& c, py::handle v) { c.mains_hz = option_value<double>(v, "mains"); },
       [](const C& c) { return py::cast(c.mains_hz); }, "the notch of the automatic preprocessing (50 or 60; 0 for none)"},
      {"wrist", [](C& c, py::handle v) { c.wrist = parse_wrist_form(option_value<std::string>(v, "wrist")); },
       [](const C& c) { return py::cast(std::string(to_string(c.wrist))); }, "the wrist-orientation form recorded in the model: relative or paper"},
      {"q_offset", [](C& c, py::handle v) { c.q_offset = quaternion_arg(v, "q_offset"); },
       [](const C& c) { return py::object(wxyz(c.q_offset)); }, "world_q_imuworld (w, x, y, z) from calibrate(), written to the model"},
      {"validation_tail",
       [](C& c, py::handle v) {
         c.validation_tail = option_value<double>(v, "validation_tail");
         if (!(c.validation_tail >= 0 && c.validation_tail < 1)) throw ConfigError("validation_tail must lie in [0, 1)");
       },
       [](const C& c) { return py::cast(c.validation_tail); },
       "without validation recordings: the held-out tail of every labelled segment (0: none, selection on the training windows)"},
      {"no_force", [](C& c, py::handle v) { c.train_force = !option_value<bool>(v, "no_force"); },
       [](const C& c) { return py::cast(!c.train_force); }, "skip the MCF-Nets"},
      {"no_stationarity", [](C& c, py::handle v) { c.train_stationarity = !option_value<bool>(v, "no_stationarity"); },
       [](const C& c) { return py::cast(!c.train_stationarity); }, "skip the stationarity MLP"},
      augment("augment_gain", &train::AugmentOptions::gain_sd, "augmentation: each channel's gain exp(N(0, SD)) per window (0: off)"),
      augment("augment_noise_snr", &train::AugmentOptions::noise_snr_db,
              "augmentation: white noise at this SNR (dB) per channel and window (0 or None: off)"),
      augment("augment_shift", &train::AugmentOptions::shift_s, "augmentation: windows shifted by up to +-this many seconds (0: off)"),
      augment("augment_electrode_shift", &train::AugmentOptions::electrode_shift,
              "augmentation: the armband turned by up to +-this many electrodes around the arm (0: off)"),
      augment("augment_gain_field", &train::AugmentOptions::gain_field_sd,
              "augmentation: a gain that varies smoothly around the arm, of this sd (0: off)"),
      {"norm_percentiles",
       [](C& c, py::handle v) {
         const auto p = option_value<std::pair<double, double>>(v, "norm_percentiles");
         if (!(p.first >= 0 && p.first < p.second && p.second <= 100))
           throw ConfigError("norm_percentiles: need 0 <= LO < HI <= 100 (percent), got (" + std::to_string(p.first) + ", " +
                             std::to_string(p.second) + ")");
         c.norm_low_quantile = p.first / 100.0;
         c.norm_high_quantile = p.second / 100.0;
       },
       [](const C& c) { return py::cast(std::make_pair(100.0 * c.norm_low_quantile, 100.0 * c.norm_high_quantile)); },
       "(LO, HI) in percent: norm.emg_min / emg_max at these percentiles of each channel's training sEMG ((0, 100): min and max)"},
      {"normalise_per_recording", [](C& c, py::handle v) { c.per_recording_range = option_value<bool>(v, "normalise_per_recording"); },
       [](const C& c) { return py::cast(c.per_recording_range); },
       "map each training recording's own range onto the split's (training on many people)"},
      {"no_baselines", [](C& c, py::handle v) { c.baselines = !option_value<bool>(v, "no_baselines"); },
       [](const C& c) { return py::cast(!c.baselines); }, "skip LDA and the random forest on the same windows (in the metrics)"},
      {"baseline_windows",
       [](C& c, py::handle v) {
         const long n = option_value<long>(v, "baseline_windows");
         if (n < 0) throw ConfigError("baseline_windows must be 0 (all) or a count of windows");
         c.baseline.max_train_windows = std::size_t(n);
       },
       [](const C& c) { return py::cast(c.baseline.max_train_windows); },
       "fit the baselines on at most this many training windows, spread evenly (0: all)"},
      {"seed", [](C& c, py::handle v) { c.seed = option_value<std::uint64_t>(v, "seed"); }, [](const C& c) { return py::cast(c.seed); },
       "seed of initialisation and shuffling"},
      integer("threads", &C::threads, 1, "worker threads (the same seed and thread count give the same file bit for bit)"),
      {"scratch",
       [](C& c, py::handle v) {
         if (v.is_none()) return void(c.scratch_dir.clear());
         const std::string dir = option_value<std::string>(v, "scratch");
         if (!std::filesystem::is_directory(dir)) throw ConfigError("scratch: " + dir + " is not a directory");
         c.scratch_dir = dir;
       },
       [](const C& c) { return c.scratch_dir.empty() ? py::object(py::none()) : py::cast(c.scratch_dir.string()); },
       "a directory: the recordings given as paths leave their samples in their files and the aligned sessions go to "
       "a scratch file there, read back a window at a time (the same model, byte for byte; None: in memory)"},
  };
  return table;
}

TrainConfig default_config() {
  TrainConfig c;
  c.threads = int(std::max(1u, std::thread::hardware_concurrency()));  // as the command line
  return c;
}

// Recordings given as paths (read here, named by their path) or
// midhmi.Recording objects. With `leave_samples`, a recording read from a
// path keeps only what is small; its file is read again when needed.
// The bytes of the recordings given as paths (those given as objects are in memory already).
std::uintmax_t file_bytes(py::handle items) {
  std::uintmax_t bytes = 0;
  if (items.is_none() || py::isinstance<py::str>(items) || path_of(items)) return bytes;
  for (py::handle item : items)
    if (auto path = path_of(item)) {
      std::error_code ec;
      const auto n = std::filesystem::file_size(*path, ec);
      if (!ec) bytes += n;
    }
  return bytes;
}

train::RecordingSet recording_set(py::handle items, const std::string& what, bool leave_samples = false) {
  train::RecordingSet s;
  if (items.is_none()) return s;
  if (py::isinstance<py::str>(items) || path_of(items) || py::hasattr(items, "emg"))
    throw ConfigError(what + ": expected a list of recordings (paths or midhmi.Recording)");
  std::size_t i = 0;
  for (py::handle item : items) {
    if (auto path = path_of(item)) {
      {
        py::gil_scoped_release unlocked;
        s.recordings.push_back(io::read_recording(*path));
      }
      s.sources.push_back(*path);
      if (leave_samples) {
        train::drop_samples(s.recordings.back());
        s.sample_files.resize(s.recordings.size());
        s.sample_files.back() = *path;
      }
    } else {
      const std::string name = what + "[" + std::to_string(i) + "]";
      s.recordings.push_back(recording_from_python(item, name));
      if (leave_samples) s.sample_files.resize(s.recordings.size());  // in memory: no file
      const io::Recording& r = s.recordings.back();
      s.sources.push_back(r.subject.empty() && r.session.empty() ? name : r.subject + "_" + r.session);
    }
    ++i;
  }
  return s;
}

// train, validation and test as `midhmi train` takes them: either `data`
// (split 3:1:1 by session within each subject) or explicit lists.
train::TrainData train_data(py::handle train, py::handle validation, py::handle test, py::handle data, const std::string& who,
                            bool leave_samples = false) {
  train::TrainData d;
  if (data.is_none() == train.is_none()) throw ConfigError(who + ": give exactly one of data= or train=");
  if (!data.is_none()) {
    if (!validation.is_none() || !test.is_none()) throw ConfigError(who + ": validation= and test= go with train=, not data=");
    const train::RecordingSet all = recording_set(data, "data", leave_samples);
    d = train::split_by_subject(all);
  } else {
    d.train = recording_set(train, "train", leave_samples);
    d.validation = recording_set(validation, "validation", leave_samples);
    d.test = recording_set(test, "test", leave_samples);
  }
  return d;
}

py::dict epoch_dict(const train::EpochReport& r) {
  py::dict d;
  d["network"] = r.network, d["epoch"] = r.epoch, d["epochs"] = r.epochs, d["loss"] = r.loss;
  d["metric"] = r.metric, d["train_metric"] = r.train_metric, d["val_metric"] = r.val_metric;
  d["items_per_s"] = r.items_per_s, d["eta_s"] = r.eta_s, d["best"] = r.best;
  return d;
}

// train()'s keyword arguments: the option table's, then init= and its
// companions, which apply after every other option, against what the parent
// fixes (train::adapt_from_parent, as `midhmi train --init`).
void configure_training(TrainConfig& c, const py::kwargs& kw, const std::string& who) {
  py::kwargs rest;
  std::optional<std::string> init;
  train::AdaptationRequest r;
  std::vector<std::string> companions;
  for (auto [key, value] : kw) {
    const std::string name = py::str(key);
    if (name == "init") {
      if (!value.is_none()) init = std::string(py::str(value));
      continue;
    }
    if (name == "adapt") r.tensors = train::adaptation_tensors(option_value<std::string>(value, name));
    else if (name == "feature_lr_scale") r.feature_lr_scale = option_value<double>(value, name);
    else if (name == "keep_normalisation") r.keep_normalisation = option_value<bool>(value, name);
    else if (name == "no_align_electrodes") r.align_electrodes = !option_value<bool>(value, name);
    else {
      rest[key] = value;
      continue;
    }
    companions.push_back(name);
  }
  apply_options(c, train_options(), rest, who);
  if (!init) {
    if (!companions.empty()) throw ConfigError(who + ": " + companions.front() + " adapts a parent model: give init=");
    return;
  }
  std::set<std::string> asked;
  for (auto [key, value] : rest) {
    std::string name = py::str(key);
    std::replace(name.begin(), name.end(), '_', '-');
    asked.insert(name);
  }
  const auto python_name = [](const std::string& option) {
    std::string s = option;
    std::replace(s.begin(), s.end(), '-', '_');
    return s;
  };
  train::adapt_from_parent(c, train::ParentModel::read(*init), r, asked, python_name, "init " + *init);
}

// ---------------------------------------------------------------- TrainingSet

std::vector<const io::Recording*> pointers(const train::RecordingSet& s) {
  std::vector<const io::Recording*> out;
  for (const auto& r : s.recordings) out.push_back(&r);
  return out;
}

bool all_have_force(const train::TrainData& d) {
  for (const auto* set : {&d.train, &d.validation, &d.test})
    for (const auto& r : set->recordings)
      if (!r.force) return false;
  return true;
}

struct PyTrainingSet {
  train::TrainData data;
  TrainConfig config;
  signal::Preprocessing preprocessing;
  bool with_force = false;
  train::Dataset dataset;

  const std::vector<train::SessionData>& split(const std::string& name) const {
    if (name == "train") return dataset.train;
    if (name == "validation") return dataset.validation;
    if (name == "test") return dataset.test;
    throw ConfigError("TrainingSet: unknown split '" + name + "' (expected train, validation or test)");
  }
};

PyTrainingSet* make_training_set(py::handle train, py::handle validation, py::handle test, py::handle data, const py::kwargs& kw) {
  auto s = std::make_unique<PyTrainingSet>();
  s->config = default_config();
  apply_options(s->config, train_options(), kw, "TrainingSet");
  s->data = train_data(train, validation, test, data, "TrainingSet");
  if (s->data.train.recordings.empty()) throw InputError("TrainingSet: no training recordings");
  const io::Recording& first = s->data.train.recordings.front();
  if (!first.emg) throw InputError(s->data.train.sources.front() + ": no sEMG stream ('emg') to train on");
  const TrainConfig& c = s->config;
  py::gil_scoped_release unlocked;
  // The dataset options of train_model(), for the same windows.
  s->preprocessing = train::resolve_preprocessing(c, first.emg->rate_hz);
  s->with_force = c.train_force && all_have_force(s->data);
  train::DatasetOptions o;
  o.align.preprocessing = s->preprocessing;
  o.align.wrist = c.wrist;
  o.align.q_offset = c.q_offset;
  o.align.need_force = s->with_force;
  o.align.need_wrist = c.fusion != models::AdfFusion::emg_only || (s->with_force && c.mcf_fusion() == models::McfFusion::dual);
  o.timing = c.timing;
  std::vector<std::string> sources;
  for (const auto* set : {&s->data.train, &s->data.validation, &s->data.test}) sources.insert(sources.end(), set->sources.begin(), set->sources.end());
  s->dataset = train::build_dataset(pointers(s->data.train), pointers(s->data.validation), pointers(s->data.test), sources, o,
                                    s->data.validation.recordings.empty() ? c.validation_tail : 0.0);
  // The aligned sessions are copies: the recordings are not needed any more.
  for (auto* set : {&s->data.train, &s->data.validation, &s->data.test}) set->recordings.clear();
  return s.release();
}

// The windows of a split in all_windows() order, as arrays.
py::dict windows_of(const PyTrainingSet& s, const std::string& split) {
  const auto refs = train::all_windows(s.split(split));
  const py::ssize_t n = py::ssize_t(refs.size()), c = s.dataset.channels, t = s.dataset.samples.length;
  py::array_t<float> emg({n, c, t}), quat({n, py::ssize_t(4), t});
  py::array_t<std::int64_t> gesture(n), session(n), first(n);
  py::array_t<double> force(n), t_end(n);
  float *E = emg.mutable_data(), *Q = quat.mutable_data();
  std::int64_t *G = gesture.mutable_data(), *S = session.mutable_data(), *F0 = first.mutable_data();
  double *F = force.mutable_data(), *T = t_end.mutable_data();
  {
    py::gil_scoped_release unlocked;
    const auto& sessions = s.split(split);
    nn::Mat<float> e, q;
    constexpr std::size_t kChunk = 256;  // windows per copy, to bound the scratch matrices
    for (std::size_t b = 0; b < refs.size(); b += kChunk) {
      const std::size_t end = std::min(refs.size(), b + kChunk);
      const auto layout = nn::train::BatchLayout::make(int(end - b), int(t), 0);
      train::fill_batch(refs, b, end, layout, e, q);
      for (std::size_t i = b; i < end; ++i) {
        const int w = int(i - b);
        for (py::ssize_t ch = 0; ch < c; ++ch)
          for (py::ssize_t k = 0; k < t; ++k) E[(py::ssize_t(i) * c + ch) * t + k] = e(ch, layout.first(w) + k);
        for (py::ssize_t ch = 0; ch < 4; ++ch)
          for (py::ssize_t k = 0; k < t; ++k) Q[(py::ssize_t(i) * 4 + ch) * t + k] = q(ch, layout.first(w) + k);
        const signal::Window& win = refs[i].session->windows[refs[i].window];
        G[i] = win.gesture;
        F[i] = win.force;
        T[i] = win.t_end;
        F0[i] = std::int64_t(win.first);
        S[i] = refs[i].session - sessions.data();
      }
    }
  }
  py::dict out;
  out["emg"] = emg, out["quat"] = quat, out["gesture"] = gesture, out["force"] = force;
  out["session"] = session, out["first"] = first, out["t_end"] = t_end;
  return out;
}

// gesture_sequences() as rows of indices into windows_of(split).
py::array_t<std::int64_t> sequences_of(const PyTrainingSet& s, const std::string& split, int gesture, int length) {
  if (gesture < 0 || gesture >= int(s.dataset.classes.size()))
    throw ConfigError("TrainingSet.sequences: gesture " + std::to_string(gesture) + " outside 0.." + std::to_string(s.dataset.classes.size() - 1));
  at_least(length, 1, "TrainingSet.sequences: length");
  const auto& sessions = s.split(split);
  std::vector<std::size_t> offset;  // index of each session's first window in all_windows() order
  std::size_t total = 0;
  for (const auto& ses : sessions) {
    offset.push_back(total);
    total += ses.windows.size();
  }
  const auto seqs = train::gesture_sequences(sessions, gesture, length);
  py::array_t<std::int64_t> out({py::ssize_t(seqs.size()), py::ssize_t(length)});
  std::int64_t* p = out.mutable_data();
  for (const auto& seq : seqs)
    for (const auto& w : seq) *p++ = std::int64_t(offset[std::size_t(w.session - sessions.data())] + w.window);
  return out;
}

py::dict set_metadata(const PyTrainingSet& s) {
  py::dict d;
  d["preprocessing"] = json_to_python(s.preprocessing.empty() ? nlohmann::json::object() : s.preprocessing.to_json());
  py::dict window;
  window["rate_hz"] = s.dataset.rate_hz;
  window["length"] = s.dataset.samples.length;
  window["step"] = s.dataset.samples.step;
  d["window"] = window;
  py::dict calibration;
  calibration["q_offset"] = std::vector<double>{s.config.q_offset.w(), s.config.q_offset.x(), s.config.q_offset.y(), s.config.q_offset.z()};
  d["calibration"] = calibration;
  d["wrist"] = std::string(to_string(s.config.wrist));
  return d;
}

}  // namespace

void bind_training(py::module_& m) {
  m.attr("TRAIN_OPTIONS") = option_values(default_config(), train_options());

  py::class_<train::TrainedModel>(m, "TrainedModel", "What train() made: the networks, the file's metadata, the metrics.")
      .def_property_readonly("metadata",
                             [](const train::TrainedModel& t) { return json_to_python(nlohmann::json::parse(t.metadata.to_json_string())); })
      .def_property_readonly("metrics", [](const train::TrainedModel& t) { return json_to_python(t.metrics); })
      .def_readonly("notices", &train::TrainedModel::notices)
      .def_property_readonly("networks",
                             [](const train::TrainedModel& t) {
                               std::vector<std::string> p;
                               for (const auto& [prefix, config] : t.metadata.networks.items()) p.push_back(prefix);
                               return p;
                             })
      .def(
          "write",
          [](train::TrainedModel& t, const std::filesystem::path& path) {
            py::gil_scoped_release unlocked;
            t.write(path);
          },
          py::arg("path"), "Writes the model file (safetensors, docs/model-file.md).")
      .def(
          "to_bytes",
          [](train::TrainedModel& t) {
            const auto b = t.bytes();
            return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
          },
          "The model file's bytes.");

  const std::string doc =
      "Trains ADF-Net, one MCF-Net per grasp gesture and the stationarity MLP (docs/training.md), as `midhmi train`:\n"
      "    model = midhmi.train(train=[\"s1.h5\", \"s2.h5\", \"s3.h5\"], validation=[\"s4.h5\"], test=[\"s5.h5\"], epochs=20)\n"
      "    model.write(\"model.safetensors\"); model.metrics[\"gesture\"][\"CA\"]\n"
      "Recordings are paths or midhmi.Recording objects: train= (with validation= and test=, optional), or data= (split\n"
      "3:1:1 by session within each subject). progress(report) is called after every epoch with a dict (network, epoch,\n"
      "epochs, loss, metric, train_metric, val_metric, items_per_s, eta_s, best); notice(text) for what was skipped and why.\n"
      "Ctrl-C stops at the end of the epoch (KeyboardInterrupt). init=\"parent.safetensors\" adapts a trained model, as\n"
      "`midhmi train --init` (with adapt=\"all\"|\"head\"|\"slow\", feature_lr_scale, keep_normalisation, no_align_electrodes;\n"
      "an option that disagrees with what the parent fixes is refused). The options are `midhmi train`'s (TRAIN_OPTIONS has\n"
      "the defaults):\n" +
      option_docs(train_options(), default_config());
  m.def(
      "train",
      [](py::handle train, py::handle validation, py::handle test, py::handle data, std::optional<std::function<void(py::dict)>> progress,
         std::optional<std::function<void(std::string)>> notice, const py::kwargs& kw) {
        TrainConfig c = default_config();
        configure_training(c, kw, "train");
        if (!kw.contains("scratch")) {
          // As `midhmi train`: more data than memory comfortably holds goes through a scratch file.
          const std::uintmax_t bytes = file_bytes(train) + file_bytes(validation) + file_bytes(test) + file_bytes(data);
          if (const auto dir = train::automatic_scratch_dir(bytes)) {
            c.scratch_dir = *dir;
            if (notice)
              (*notice)(std::to_string(bytes / 1000000) + " MB of recordings: training through a scratch file in " +
                        c.scratch_dir.string() + " (the same model; scratch= to choose the place)");
          }
        }
        const train::TrainData d = train_data(train, validation, test, data, "train", !c.scratch_dir.empty());
        // The callbacks run on this thread, with the GIL taken back; a Python
        // exception in one (or Ctrl-C) ends the training with it.
        const train::Progress on_epoch = [&](const train::EpochReport& r) {
          py::gil_scoped_acquire locked;
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
          if (progress) (*progress)(epoch_dict(r));
        };
        const train::Notice on_notice = [&](const std::string& text) {
          if (!notice) return;
          py::gil_scoped_acquire locked;
          (*notice)(text);
        };
        py::gil_scoped_release unlocked;
        return train::train_model(d, c, on_epoch, on_notice);
      },
      py::kw_only(), py::arg("train") = py::none(), py::arg("validation") = py::none(), py::arg("test") = py::none(),
      py::arg("data") = py::none(), py::arg("progress") = py::none(), py::arg("notice") = py::none(), doc.c_str());

  m.def(
      "adapt_statistics",
      [](const std::filesystem::path& model, py::handle recordings, std::uint64_t seed, int threads, double max_rest_share) {
        const train::RecordingSet set = recording_set(recordings, "recordings");
        if (threads < 1) throw ConfigError("adapt_statistics: threads must be at least 1");
        py::gil_scoped_release unlocked;
        const train::ParentModel parent = train::ParentModel::read(model);
        train::StatisticsAdaptationOptions o;
        o.seed = seed;
        o.threads = threads;
        o.max_rest_share = max_rest_share;
        const auto bytes = train::adapt_statistics(parent, set, o).file.bytes();
        py::gil_scoped_acquire locked;
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      },
      py::arg("model"), py::arg("recordings"), py::kw_only(), py::arg("seed") = 1, py::arg("threads") = 1,
      py::arg("max_rest_share") = train::StatisticsAdaptationOptions{}.max_rest_share,
      "A trained model adapted to a new user without labels, as `midhmi adapt` (docs/training.md): ADF-Net's BatchNorm\n"
      "statistics re-estimated on the user's recordings (paths or midhmi.Recording; labels are not read), every weight\n"
      "kept. Returns the model file's bytes:\n"
      "    open(\"me.safetensors\", \"wb\").write(midhmi.adapt_statistics(\"default.safetensors\", [\"warmup.h5\"]))");

  py::class_<PyTrainingSet>(m, "TrainingSet",
                            "The windows `midhmi train` trains on (train::build_dataset: the Decoder's alignment, the model's\n"
                            "filters, the windows, the normalisation range of the training split), as arrays, for other trainers:\n"
                            "    s = midhmi.TrainingSet(train=[...], validation=[...], window=0.075, step=0.0375)\n"
                            "    w = s.windows(\"train\")   # emg float32 [n, C, T] (filtered, not normalised), quat [n, 4, T],\n"
                            "                             # gesture int64 [n], force [n] (N), session, first, t_end\n"
                            "Recordings and options as train() takes them (the data options matter here).")
      .def(py::init(&make_training_set), py::kw_only(), py::arg("train") = py::none(), py::arg("validation") = py::none(),
           py::arg("test") = py::none(), py::arg("data") = py::none())
      .def("windows", &windows_of, py::arg("split") = "train", "The windows of 'train', 'validation' or 'test', as arrays.")
      .def("sequences", &sequences_of, py::arg("split"), py::arg("gesture"), py::arg("length"),
           "MCF-Net's training sequences: runs of `length` consecutive windows of one gesture, int64 [S, length] indices\n"
           "into windows(split).")
      .def_property_readonly("classes", [](const PyTrainingSet& s) { return s.dataset.classes; })
      .def_property_readonly("channels", [](const PyTrainingSet& s) { return s.dataset.channels; })
      .def_property_readonly("rate_hz", [](const PyTrainingSet& s) { return s.dataset.rate_hz; })
      .def_property_readonly("window_length", [](const PyTrainingSet& s) { return s.dataset.samples.length; })
      .def_property_readonly("window_step", [](const PyTrainingSet& s) { return s.dataset.samples.step; })
      .def_property_readonly("emg_min", [](const PyTrainingSet& s) { return eigen_array(s.dataset.range.min.cast<float>().eval()); },
                             "the networks' norm.emg_min (float32), from the training split")
      .def_property_readonly("emg_max", [](const PyTrainingSet& s) { return eigen_array(s.dataset.range.max.cast<float>().eval()); })
      .def_property_readonly("with_force", [](const PyTrainingSet& s) { return s.with_force; },
                             "every recording has a force stream (and no_force was not given): MCF-Nets can train")
      .def_property_readonly("needs_wrist", [](const PyTrainingSet& s) {
        return s.config.fusion != models::AdfFusion::emg_only || (s.with_force && s.config.mcf_fusion() == models::McfFusion::dual);
      })
      .def_property_readonly("options", [](const PyTrainingSet& s) { return option_values(s.config, train_options()); })
      .def_property_readonly("sources",
                             [](const PyTrainingSet& s) {
                               py::dict d;
                               d["train"] = s.data.train.sources, d["validation"] = s.data.validation.sources, d["test"] = s.data.test.sources;
                               return d;
                             })
      .def("metadata", &set_metadata,
           "The model-file metadata that goes with these windows: preprocessing, window, calibration, wrist (what\n"
           "train_model writes), for midhmi.torch.save_model.");
}

}  // namespace midhmi::python
