#include "midhmi/train/train_model.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <fstream>

#include "midhmi/core/error.hpp"
#include "midhmi/core/rest_class.hpp"
#include "midhmi/core/natural_order.hpp"
#include "midhmi/core/sha256.hpp"
#include "midhmi/core/version.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/train/electrode_rotation.hpp"
#include "midhmi/train/export.hpp"
#include "midhmi/train/per_recording.hpp"
#include "midhmi/core/random.hpp"
#include "midhmi/signal/dataset_split.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/signal/preprocessing.hpp"

namespace midhmi::train {
namespace {

using nlohmann::json;

std::vector<RecordingInput> inputs(const RecordingSet& s) {
  std::vector<RecordingInput> out;
  for (std::size_t i = 0; i < s.recordings.size(); ++i)
    out.push_back({&s.recordings[i], i < s.sample_files.size() ? s.sample_files[i] : std::filesystem::path()});
  return out;
}

// Appends a part's samples, their readings at the end of the store.
void append_samples(StationaritySamples& out, Eigen::Index first_reading, const StationaritySamples& p) {
  for (const Eigen::Index k : p.newest) out.newest.push_back(first_reading + k);
  out.y.insert(out.y.end(), p.y.begin(), p.y.end());
  if (out.label_source.empty()) out.label_source = p.label_source;
}

StationaritySamples concat(const std::vector<StationaritySamples>& parts) {
  StationaritySamples out;
  Eigen::Index n = 0;
  for (const auto& p : parts) n += p.imu.cols();
  out.imu.resize(6, n);
  Eigen::Index at = 0;
  for (const auto& p : parts) {
    out.imu.middleCols(at, p.imu.cols()) = p.imu;
    append_samples(out, at, p);
    at += p.imu.cols();
  }
  return out;
}

// Parts whose readings go to a scratch file as they come, one after
// another, and stay there: the samples of concat() of the parts, read back
// by SampleInputs (a pread of six readings a sample in training order).
class SpilledParts {
 public:
  explicit SpilledParts(const std::filesystem::path& dir) {
    out_.file = file_ = std::make_shared<ScratchFile>(dir);
    out_.offset = file_->size();  // the parts' readings follow one another from here
  }
  void add(StationaritySamples&& p) {
    const Eigen::Index readings = p.imu.cols();
    file_->append(p.imu.data(), std::size_t(p.imu.size()));
    append_samples(out_, out_.file_readings, p);
    out_.file_readings += readings;
    p = StationaritySamples{};
  }
  StationaritySamples concat() { return std::move(out_); }

 private:
  std::shared_ptr<ScratchFile> file_;
  StationaritySamples out_;
};

// The samples [begin, end) of s, with the readings they read (their own and the five before).
StationaritySamples sample_range(const StationaritySamples& s, std::size_t begin, std::size_t end) {
  StationaritySamples out;
  out.label_source = s.label_source;
  if (end <= begin) return out;
  const Eigen::Index first = s.newest[begin] - 5, last = s.newest[end - 1];
  out.imu = s.imu.middleCols(first, last - first + 1);
  for (std::size_t i = begin; i < end; ++i) out.newest.push_back(s.newest[i] - first);
  out.y.assign(s.y.begin() + std::ptrdiff_t(begin), s.y.begin() + std::ptrdiff_t(end));
  return out;
}

// The last `fraction` of a trial's samples (in time) apart from the rest.
std::pair<StationaritySamples, StationaritySamples> split_tail(const StationaritySamples& s, double fraction) {
  const std::size_t n = s.size(), cut = std::size_t(std::lround(double(n) * (1 - fraction)));
  return {sample_range(s, 0, cut), sample_range(s, cut, n)};
}

// The recordings by file name: the model file says what it was trained on
// without the folders of the machine that trained it (and rebuilds bit for
// bit from another folder).
json file_names(const std::vector<std::string>& sources) {
  json out = json::array();
  for (const auto& s : sources) out.push_back(recording_key(s));
  return out;
}

json network_json(const NetworkReport& r, const std::string& metric) {
  return {{"best_epoch", r.best_epoch + 1}, {"validation_" + metric, r.best_val_metric}, {"train_items", r.train_items},
          {"validation_items", r.val_items}};
}

json gesture_metrics(AdfNetTrain<float>& net, const Dataset& d, const std::vector<SessionData>& split) {
  const auto windows = all_windows(split);
  const auto predicted = predict_adf(net, windows, d.samples);
  std::vector<int> truth;
  for (const auto& w : windows) truth.push_back(w.session->windows[w.window].gesture);
  const Eigen::MatrixXi cm = signal::confusion_matrix(truth, predicted, int(d.classes.size()));
  json confusion = json::array();
  for (Eigen::Index i = 0; i < cm.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < cm.cols(); ++j) row.push_back(cm(i, j));
    confusion.push_back(row);
  }
  const Eigen::VectorXd rec = signal::recall(cm);
  json per_class = json::object();
  for (std::size_t c = 0; c < d.classes.size(); ++c) per_class[d.classes[c]] = rec[Eigen::Index(c)];
  return {{"CA", signal::classification_accuracy(truth, predicted)},
          {"windows", windows.size()},
          {"classes", d.classes},
          {"confusion_matrix", confusion},
          {"confusion_matrix_rows", "true class; columns: predicted class"},
          {"recall", per_class},
          {"macro_F1", signal::macro_f1(cm)},
          {"per_recording", per_recording_ca(windows, truth, predicted)}};
}

json force_metrics(McfNetTrain<float>& net, const Dataset& d, const std::vector<SessionData>& split, int gesture,
                   int sequence) {
  const auto seqs = gesture_sequences(split, gesture, sequence);
  std::vector<double> est, tgt;
  predict_mcf(net, seqs, d.samples, est, tgt);
  if (tgt.size() < 2) return {{"windows", tgt.size()}};
  const Eigen::Map<const Eigen::VectorXd> y(tgt.data(), Eigen::Index(tgt.size())), p(est.data(), Eigen::Index(est.size()));
  return {{"R2", signal::r2(y, p)}, {"RMSE_N", signal::rmse(y, p)}, {"windows", tgt.size()}};
}

// The normalisation recorded in the metadata: the method and, with
// percentiles, the quantiles; and the samples of each session's start left out.
json normalisation_json(const TrainConfig& c, int settling, bool parents) {
  json j = {{"emg", c.norm_low_quantile > 0 || c.norm_high_quantile < 1 ? "percentiles" : "min-max"}};
  if (j["emg"] == "percentiles") j["quantiles"] = {c.norm_low_quantile, c.norm_high_quantile};
  if (c.per_recording_range) j["training_per_recording"] = true;
  j["settling_samples"] = settling;
  if (parents) j["from"] = "the parent model";
  return j;
}

// A network of the parent initialises its namesake: every tensor read,
// counters included; InputError naming the parent and the tensor.
template <class Net>
void init_from_parent(Net& net, const std::string& prefix, const ParentModel& parent) {
  read_tensors(parent.file, net.state_dict(prefix));
}

// The ring rotation (in electrodes) under which the parent's ADF-Net, with
// the new recordings' normalisation, classifies their training windows
// best; -1 when the recordings have no common ring layout.
struct Rotation {
  int steps = -1;
  double ca = 0, unturned_ca = 0;
};

Rotation best_rotation(AdfNetTrain<float>& net, const std::vector<SessionData>& sessions, const Dataset& d) {
  Rotation best;
  if (sessions.empty()) return best;
  RingLayout rings;
  try {
    rings = ring_layout(sessions.front().layout, d.channels, sessions.front().source);
    for (const auto& s : sessions)
      if (s.layout != sessions.front().layout) return best;
  } catch (const InputError&) {
    return best;
  }
  const StateDict<float> state = net.state_dict();
  std::vector<Vec<float>> original;
  for (const auto& e : state.entries())
    if (e.tensor) original.push_back(e.tensor->value);
  auto restore = [&] {
    std::size_t i = 0;
    for (const auto& e : state.entries())
      if (e.tensor) e.tensor->value = original[i++];
  };
  const auto windows = all_windows(sessions);
  for (int r = 0; r < rings.columns; ++r) {
    restore();
    permute_emg_channels(state, "adf", d.channels, ring_rotation(rings, r));
    net.set_emg_range(d.range.min.cast<float>(), d.range.max.cast<float>());
    const auto predicted = predict_adf(net, windows, d.samples);
    long right = 0;
    for (std::size_t i = 0; i < windows.size(); ++i) right += predicted[i] == windows[i].session->windows[windows[i].window].gesture;
    const double ca = double(right) / double(std::max<std::size_t>(1, windows.size()));
    if (r == 0) best.unturned_ca = ca;
    if (ca > best.ca || best.steps < 0) best = {r, ca, best.unturned_ca};
  }
  restore();
  return best;
}

}  // namespace

signal::Preprocessing resolve_preprocessing(const TrainConfig& c, double rate_hz) {
  if (c.preprocessing) return signal::Preprocessing::from_json(*c.preprocessing);
  // The paper's 20-450 Hz band needs a rate above 900 Hz; a MYO at 200 Hz
  // gets its sEMG as the device filtered it.
  if (rate_hz >= 1000.0) return signal::Preprocessing::standard(rate_hz, c.mains_hz);
  return {};
}

std::optional<nlohmann::json> preprocessing_setting(const std::string& value, const std::string& what) {
  if (value == "auto") return std::nullopt;
  if (value == "none") return nlohmann::json::object();
  std::ifstream in(value);
  if (!in) throw InputError(what + " " + value + ": cannot open the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(what + " " + value + ": not valid JSON: " + e.what());
  }
}

ParentModel ParentModel::read(const std::filesystem::path& path) {
  ParentModel p;
  p.name = path.filename().string();
  p.file = io::SafetensorsFile::read(path);
  const auto it = p.file.metadata().find("midhmi");
  if (it == p.file.metadata().end()) throw InputError(path.string() + ": no __metadata__ key 'midhmi': not a midhmi model file");
  p.metadata = models::ModelMetadata::parse(it->second, path.string());
  p.sha256 = sha256_hex_of_file(path);
  return p;
}

TrainConfig inherit_from_parent(TrainConfig c, const ParentModel& parent) {
  const json& nets = parent.metadata.networks;
  if (!nets.contains("adf")) throw InputError(parent.name + ": the parent model has no gesture network 'adf' to start from");
  models::AdfConfig a;
  try {
    a = models::AdfConfig::from_json(nets.at("adf"), "adf");
  } catch (const ConfigError& e) {
    throw InputError(parent.name + ": " + e.what());
  }
  c.fusion = a.fusion;
  c.attention = a.attention;
  c.kernel = a.kernel;
  c.fe_blocks = a.fe_blocks;
  c.reduction = a.reduction;
  c.hidden = a.hidden;
  for (const auto& [prefix, entry] : nets.items()) {
    if (prefix.rfind("mcf.", 0) != 0) continue;
    const models::McfConfig m = models::McfConfig::from_json(entry, prefix);
    c.force_fusion = m.fusion;
    c.temporal_kernel = m.temporal_kernel;
    c.lstm_hidden = m.lstm_hidden;
    break;
  }
  c.preprocessing = parent.metadata.preprocessing;
  const models::WindowSpec& w = parent.metadata.window;
  c.timing = {double(w.length) / w.rate_hz, double(w.step) / w.rate_hz};
  c.wrist = parent.metadata.wrist;
  const json& norm = parent.metadata.extra.value("normalisation", json::object());
  if (norm.value("emg", std::string()) == "percentiles" && norm.contains("quantiles")) {
    c.norm_low_quantile = norm.at("quantiles").at(0).get<double>();
    c.norm_high_quantile = norm.at("quantiles").at(1).get<double>();
  } else if (norm.value("emg", std::string()) == "min-max") {
    c.norm_low_quantile = 0;
    c.norm_high_quantile = 1;
  }
  return c;
}

void drop_samples(io::Recording& r) {
  if (r.emg) {
    std::vector<double>().swap(r.emg->t);
    r.emg->data.resize(0, r.emg->data.cols());
  }
  for (auto* imu : {&r.hand_imu, &r.forearm_imu})
    if (*imu) {
      io::ImuStream rates_only;
      rates_only.rate_hz = (*imu)->rate_hz;
      rates_only.gravity = (*imu)->gravity;
      **imu = std::move(rates_only);
    }
  if (r.mocap) *r.mocap = io::MocapStream{};
  if (r.truth) *r.truth = io::TruthStream{};
}

Dataset build_training_dataset(const TrainData& data, const TrainConfig& c, bool with_force) {
  if (data.train.recordings.empty()) throw InputError("no training recordings");
  const io::Recording& first = data.train.recordings.front();
  if (!first.emg) throw InputError(data.train.name_of(0) + ": no sEMG stream ('emg') to train on");
  DatasetOptions dopt;
  dopt.align.preprocessing = resolve_preprocessing(c, first.emg->rate_hz);
  dopt.align.wrist = c.wrist;
  dopt.align.q_offset = c.q_offset;
  dopt.align.need_force = with_force;
  dopt.align.need_wrist = c.fusion != models::AdfFusion::emg_only || (with_force && c.mcf_fusion() == models::McfFusion::dual);
  dopt.timing = c.timing;
  dopt.range.low_quantile = c.norm_low_quantile;
  dopt.range.high_quantile = c.norm_high_quantile;
  dopt.per_recording_range = c.per_recording_range;
  if (!c.scratch_dir.empty()) dopt.scratch = std::make_shared<ScratchFile>(c.scratch_dir);
  std::vector<std::string> sources;
  for (const RecordingSet* set : {&data.train, &data.validation, &data.test})
    for (std::size_t i = 0; i < set->recordings.size(); ++i) sources.push_back(set->name_of(i));
  return build_dataset_of(inputs(data.train), inputs(data.validation), inputs(data.test), sources, dopt,
                       data.validation.recordings.empty() ? c.validation_tail : 0.0);
}

SplitIndices split_by_subject(const std::vector<std::string>& subjects, const std::vector<std::string>& sessions) {
  std::map<std::string, std::vector<std::size_t>> by_subject;
  for (std::size_t i = 0; i < subjects.size(); ++i) by_subject[subjects[i]].push_back(i);
  SplitIndices out;
  for (auto& [subject, idx] : by_subject) {
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return natural_less(sessions[a], sessions[b]); });
    if (idx.size() < 3)
      throw InputError("subject '" + subject + "' has " + std::to_string(idx.size()) +
                       " session(s): splitting 3:1:1 by session needs at least 3 (or give --train/--val/--test)");
    std::vector<std::string> names;
    for (const std::size_t i : idx) names.push_back(sessions[i]);
    const signal::SessionSplit s = signal::split_sessions(names);
    for (const std::size_t k : s.train) out.train.push_back(idx[k]);
    for (const std::size_t k : s.validation) out.validation.push_back(idx[k]);
    for (const std::size_t k : s.test) out.test.push_back(idx[k]);
  }
  return out;
}

TrainData split_by_subject(const RecordingSet& all) {
  std::vector<std::string> subjects, sessions;
  for (std::size_t i = 0; i < all.recordings.size(); ++i) {
    subjects.push_back(all.recordings[i].subject);
    sessions.push_back(all.recordings[i].session.empty() ? all.sources[i] : all.recordings[i].session);
  }
  const SplitIndices split = split_by_subject(subjects, sessions);
  const auto take = [&](const std::vector<std::size_t>& idx) {
    RecordingSet s;
    for (std::size_t i : idx) {
      s.recordings.push_back(all.recordings[i]);
      s.sources.push_back(all.sources[i]);
      if (!all.sample_files.empty()) s.sample_files.push_back(i < all.sample_files.size() ? all.sample_files[i] : std::filesystem::path());
    }
    return s;
  };
  return TrainData{take(split.train), take(split.validation), take(split.test)};
}

namespace {

// One training as it goes from stage to stage: the configuration (the
// parent's choices in it), the windows, the split the metrics are on, the
// seeds (drawn in a fixed order, so a seed gives the same bytes), and what
// it records: the model, the provenance, the seconds per network.
struct Run {
  Run(const TrainData& data_, const TrainConfig& c_, const Progress& progress_, const Notice& notice_, TrainedModel& out_)
      : data(data_), c(c_), parent(c_.init ? &c_.init->parent : nullptr), progress(progress_), notice(notice_), out(out_),
        pool(std::max(1, c_.threads)), seeds(c_.seed) {}
  void note(const std::string& s) {
    out.notices.push_back(s);
    if (notice) notice(s);
  }
  const TrainData& data;
  const TrainConfig& c;
  const ParentModel* parent;
  const Progress& progress;
  const Notice& notice;
  TrainedModel& out;
  Dataset d;
  std::vector<SessionData> no_windows;
  const std::vector<SessionData>* scored = &no_windows;
  ThreadPool pool;
  Rng seeds;
  json provenance, seconds = json::object();
};

// Force networks need a force stream in every recording.
bool force_in_every_recording(Run& run) {
  if (!run.c.train_force) return false;
  for (const RecordingSet* set : {&run.data.train, &run.data.validation, &run.data.test})
    for (std::size_t i = 0; i < set->recordings.size(); ++i)
      if (!set->recordings[i].force) {
        run.note("no force networks: " + set->name_of(i) + " has no force stream");
        return false;
      }
  return true;
}

// Many people wear an armband each their own way: with a reference model,
// every training recording's channels are first turned to the ring
// rotation under which the reference recognises it best. The turned copy
// of the data, and what was done for the provenance.
TrainData turned_to_reference(const TrainData& data, const TrainConfig& c, bool with_force, json& alignment) {
  const Dataset probe = build_training_dataset(data, c, with_force);
  AdfNetTrain<float> reference(models::AdfConfig::from_json(c.align_to->metadata.networks.at("adf"), "adf"), 1);
  if (reference.config().emg_channels != probe.channels)
    throw InputError(c.align_to->name + ": the reference reads " + std::to_string(reference.config().emg_channels) +
                     " sEMG channels, the recordings have " + std::to_string(probe.channels));
  read_tensors(c.align_to->file, reference.state_dict());
  TrainData turned = data;
  // Turning needs the samples: recordings whose sEMG was left on disk are read whole here.
  for (std::size_t i = 0; i < turned.train.sample_files.size(); ++i)
    if (!turned.train.sample_files[i].empty()) turned.train.recordings[i] = io::read_recording(turned.train.sample_files[i]);
  turned.train.sample_files.clear();
  json steps = json::array();
  for (std::size_t i = 0; i < probe.train.size(); ++i) {
    const Rotation r = best_rotation(reference, {probe.train[i]}, probe);
    steps.push_back(std::max(0, r.steps));
    if (r.steps <= 0) continue;
    io::EmgStream& e = *turned.train.recordings[i].emg;
    const io::Rows<float> u = e.data;
    const auto perm = ring_rotation(ring_layout(e.layout, e.channels(), ""), r.steps);
    for (std::size_t k = 0; k < perm.size(); ++k) e.data.col(perm[k]) = u.col(Eigen::Index(k));
  }
  alignment = {{"file", c.align_to->name}, {"sha256", c.align_to->sha256}, {"electrode_rotations", steps}};
  return turned;
}

// The parent's sEMG range replaces the one fitted on the recordings.
void keep_parent_normalisation(Dataset& d, const ParentModel& parent) {
  const auto lo = parent.file.values<double>("adf.norm.emg_min"), hi = parent.file.values<double>("adf.norm.emg_max");
  if (Eigen::Index(lo.size()) != d.range.min.size() || Eigen::Index(hi.size()) != d.range.max.size())
    throw InputError(parent.name + ": its normalisation has " + std::to_string(lo.size()) + " channels, the recordings " +
                     std::to_string(d.range.min.size()));
  d.range.min = Eigen::Map<const Eigen::VectorXd>(lo.data(), Eigen::Index(lo.size()));
  d.range.max = Eigen::Map<const Eigen::VectorXd>(hi.data(), Eigen::Index(hi.size()));
}

// What the model file says of its training: version, seed, splits, window,
// the parent and augmentation; the networks' reports are added as they train.
json provenance_of(const Run& run, bool tail_validation, const json& alignment) {
  const TrainConfig& c = run.c;
  json provenance = {{"midhmi", library_version()},
                     {"seed", c.seed},
                     {"threads", c.threads},
                     {"splits", {{"train", file_names(run.data.train.sources)},
                                 {"validation", file_names(run.data.validation.sources)},
                                 {"test", file_names(run.data.test.sources)}}},
                     {"validation", tail_validation ? "tails of the training segments" : "recordings"},
                     {"window_s", {c.timing.length_s, c.timing.step_s}},
                     {"networks", json::object()}};
  if (c.align_to) provenance["aligned_to"] = alignment;
  if (run.parent)
    provenance["parent"] = {{"file", run.parent->name},
                            {"sha256", run.parent->sha256},
                            {"normalisation", c.init->keep_normalisation ? "the parent's" : "fitted on the training recordings"},
                            {"feature_lr_scale", c.adf.feature_lr_scale}};
  if (c.adf.augment.active()) {
    const AugmentOptions& a = c.adf.augment;
    provenance["augment"] = {{"gain_sd", a.gain_sd}, {"noise_snr_db", a.noise_snr_db}, {"shift_s", a.shift_s},
                             {"electrode_shift", a.electrode_shift}};
    // Only when on: a model trained without it keeps its file byte for byte.
    if (a.gain_field_sd > 0) provenance["augment"]["gain_field_sd"] = a.gain_field_sd;
  }
  return provenance;
}

models::AdfConfig adf_config_of(const Run& run) {
  const TrainConfig& c = run.c;
  models::AdfConfig cfg;
  cfg.emg_channels = run.d.channels;
  cfg.classes = run.d.classes;
  cfg.kernel = c.kernel;
  cfg.fe_blocks = c.fe_blocks;
  cfg.attention = c.attention;
  cfg.reduction = c.reduction;
  cfg.hidden = c.hidden;
  cfg.fusion = c.fusion;
  if (run.parent) {
    const models::AdfConfig from_file = models::AdfConfig::from_json(run.parent->metadata.networks.at("adf"), "adf");
    if (from_file.emg_channels != run.d.channels)
      throw InputError(run.parent->name + ": its gesture network reads " + std::to_string(from_file.emg_channels) +
                       " sEMG channels, the recordings have " + std::to_string(run.d.channels));
    if (from_file.classes != run.d.classes)
      throw InputError(run.parent->name + ": its gesture classes differ from the recordings' label names");
    cfg.reduction = from_file.reduction;
  }
  cfg.validate();
  return cfg;
}

// ADF-Net (and, adapting a parent whose electrodes sit turned on the new
// arm, the turned parent too, kept when it validates better). The ring
// rotation kept, in electrodes (0: none; -1: none tried).
int train_gesture_network(Run& run) {
  const TrainConfig& c = run.c;
  const Dataset& d = run.d;
  const models::AdfConfig adf_cfg = adf_config_of(run);
  const std::uint64_t adf_seed = run.seeds.next(), adf_train_seed = run.seeds.next();
  auto adf_from = [&](int steps) {
    auto net = std::make_unique<AdfNetTrain<float>>(adf_cfg, adf_seed, c.adf.dropout);
    if (run.parent) init_from_parent(*net, "adf", *run.parent);
    if (steps > 0) permute_emg_channels(net->state_dict(), "adf", d.channels, ring_rotation(ring_layout(d.train.front().layout, d.channels, ""), steps));
    return net;
  };
  TrainedModel& out = run.out;
  out.adf = adf_from(0);
  Rotation rotation;
  // With the parent's normalisation kept, its range belongs to its own channel
  // order: the electrodes stay as they are.
  if (run.parent && c.init->align_electrodes && !c.init->keep_normalisation) rotation = best_rotation(*out.adf, d.train, d);
  NetworkReport adf_rep = train_adf(*out.adf, d, c.adf, run.pool, adf_train_seed, run.progress);
  if (rotation.steps > 0) {
    // The parent turned as the new windows suggest, adapted the same way:
    // kept when it validates better than the parent as it was.
    auto turned = adf_from(rotation.steps);
    const NetworkReport turned_rep = train_adf(*turned, d, c.adf, run.pool, adf_train_seed, run.progress);
    const bool better = turned_rep.best_val_metric > adf_rep.best_val_metric;
    run.note("the parent's electrodes turned by " + std::to_string(rotation.steps) + " around the arm: validation CA " +
             std::to_string(turned_rep.best_val_metric) + " against " + std::to_string(adf_rep.best_val_metric) + " unturned" +
             (better ? " (kept)" : " (not kept)"));
    if (better) {
      out.adf = std::move(turned);
      adf_rep.best_epoch = turned_rep.best_epoch;
      adf_rep.best_val_metric = turned_rep.best_val_metric;
      adf_rep.seconds += turned_rep.seconds;
    } else {
      adf_rep.seconds += turned_rep.seconds;
      rotation.steps = 0;
    }
  }
  if (run.parent && rotation.steps >= 0) run.provenance["parent"]["electrode_rotation"] = rotation.steps;
  run.provenance["networks"]["adf"] = network_json(adf_rep, "CA");
  run.seconds["adf"] = adf_rep.seconds;  // in the metrics only: the file stays the same bit for bit
  out.metadata.networks["adf"] = adf_cfg.to_json();
  if (!run.scored->empty()) out.metrics["gesture"] = gesture_metrics(*out.adf, d, *run.scored);
  if (!run.scored->empty() && c.baselines) {
    const auto t0 = std::chrono::steady_clock::now();
    out.metrics["baselines"] = classical_baselines(d, *run.scored, c.baseline);
    run.seconds["baselines"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return rotation.steps;
}

// A fresh network holding a trained one's state (weights, buffers,
// counters) and nothing else: the activations, gradients and batch buffers
// of its training are freed (for the 64-channel MCF-Nets, about 90 MB each,
// kept seven times over until the file is written).
template <class Net>
std::unique_ptr<Net> state_only(Net& trained, const std::string& prefix, std::unique_ptr<Net> fresh) {
  const StateDict<float> from = trained.state_dict(prefix);
  const StateDict<float> to = fresh->state_dict(prefix);
  for (std::size_t i = 0; i < from.entries().size(); ++i) {
    const auto& a = from.entries()[i];
    const auto& b = to.entries()[i];
    if (a.counter) b.counter->value = a.counter->value;
    else b.tensor->value = a.tensor->value;
  }
  fresh->set_training(false);
  return fresh;
}

// One MCF-Net per grasp gesture; a parent's namesake, turned as its ADF-Net was, starts it.
void train_force_networks(Run& run, int rotation_steps) {
  const TrainConfig& c = run.c;
  const Dataset& d = run.d;
  const ParentModel* parent = run.parent;
  run.out.metrics["force"] = json::object();
  for (std::size_t g = 0; g < d.classes.size(); ++g) {
    const std::string& name = d.classes[g];
    const std::uint64_t net_seed = run.seeds.next(), train_seed = run.seeds.next();  // drawn for every class: stable seeds
    if (is_rest_class(name)) continue;  // rest gets no force network
    models::McfConfig cfg;
    cfg.gesture = name;
    cfg.emg_channels = d.channels;
    cfg.kernel = c.kernel;
    cfg.fe_blocks = c.fe_blocks;
    cfg.attention = c.attention;
    cfg.temporal_kernel = c.temporal_kernel;
    cfg.lstm_hidden = c.lstm_hidden;
    cfg.fusion = c.mcf_fusion();
    cfg.validate("mcf." + name);
    const bool from_parent = parent && parent->metadata.networks.contains("mcf." + name);
    if (from_parent) {
      cfg = models::McfConfig::from_json(parent->metadata.networks.at("mcf." + name), "mcf." + name);
      if (cfg.emg_channels != d.channels)
        throw InputError(parent->name + ": its force network 'mcf." + name + "' reads " + std::to_string(cfg.emg_channels) +
                         " sEMG channels, the recordings have " + std::to_string(d.channels));
    }
    auto net = std::make_unique<McfNetTrain<float>>(cfg, net_seed);
    if (from_parent) init_from_parent(*net, "mcf." + name, *parent);
    if (from_parent && rotation_steps > 0)
      permute_emg_channels(net->state_dict("mcf." + name), "mcf." + name, d.channels,
                           ring_rotation(ring_layout(d.train.front().layout, d.channels, ""), rotation_steps));
    McfTrainOptions mo = c.mcf;
    if (!from_parent) mo.feature_lr_scale = 1.0;  // a network trained afresh learns everything
    const NetworkReport rep = train_mcf(*net, d, int(g), mo, run.pool, train_seed, run.progress);
    run.provenance["networks"]["mcf." + name] = network_json(rep, "R2");
    run.seconds["mcf." + name] = rep.seconds;
    run.out.metadata.networks["mcf." + name] = cfg.to_json();
    if (!run.scored->empty()) run.out.metrics["force"][name] = force_metrics(*net, d, *run.scored, int(g), c.mcf.sequence);
    run.out.mcf.emplace(name, state_only(*net, "mcf." + name, std::make_unique<McfNetTrain<float>>(cfg, net_seed)));
  }
}

// The stationarity MLP, when every training recording has a hand IMU with
// motion capture or hand_stationary ground truth. Its seeds are drawn
// whether it trains or not.
void train_stationarity_network(Run& run) {
  const std::uint64_t zupt_seed = run.seeds.next(), zupt_train_seed = run.seeds.next();
  if (!run.c.train_stationarity) return;
  const TrainData& data = run.data;
  const MlpTrainOptions& o = run.c.mlp;
  // A recording whose samples were left in its file is read again, one at a time.
  const auto samples_of = [&](const RecordingSet& set, std::size_t i) {
    if (i < set.sample_files.size() && !set.sample_files[i].empty()) return stationarity_samples(io::read_recording(set.sample_files[i]), o);
    return stationarity_samples(set.recordings[i], o);
  };
  std::vector<StationaritySamples> train_parts, val_parts, test_parts;
  // With a scratch directory the training parts wait there until they are concatenated.
  std::optional<SpilledParts> spilled;
  if (!run.c.scratch_dir.empty()) spilled.emplace(run.c.scratch_dir);
  const auto keep_train = [&](StationaritySamples&& p) {
    if (spilled) spilled->add(std::move(p));
    else train_parts.push_back(std::move(p));
  };
  for (std::size_t i = 0; i < data.train.recordings.size(); ++i) {
    auto s = samples_of(data.train, i);
    if (!s) {
      run.note("no stationarity MLP: " + data.train.name_of(i) +
               " has neither a hand IMU with motion capture nor hand_stationary ground truth");
      return;
    }
    if (data.validation.recordings.empty()) {
      auto [head, tail] = split_tail(*s, run.c.validation_tail > 0 ? run.c.validation_tail : 0.2);
      keep_train(std::move(head));
      val_parts.push_back(std::move(tail));
    } else {
      keep_train(std::move(*s));
    }
  }
  for (std::size_t i = 0; i < data.validation.recordings.size(); ++i)
    if (auto s = samples_of(data.validation, i)) val_parts.push_back(std::move(*s));
  for (std::size_t i = 0; i < data.test.recordings.size(); ++i)
    if (auto s = samples_of(data.test, i)) test_parts.push_back(std::move(*s));
  const StationaritySamples train = spilled ? spilled->concat() : concat(train_parts), val = concat(val_parts);
  std::vector<StationaritySamples>().swap(train_parts);
  TrainedModel& out = run.out;
  out.zupt = std::make_unique<StationarityMlpTrain<float>>(zupt_seed);
  if (run.parent && run.parent->metadata.networks.contains("zupt")) init_from_parent(*out.zupt, "zupt", *run.parent);
  const NetworkReport rep = train_mlp(*out.zupt, train, val.y.empty() ? nullptr : &val, o, run.pool, zupt_train_seed, run.progress);
  run.provenance["networks"]["zupt"] = network_json(rep, "CA");
  run.seconds["zupt"] = rep.seconds;
  run.provenance["networks"]["zupt"]["labels"] = train.label_source;
  out.metadata.networks["zupt"] = {{"type", "stationarity_mlp"}};
  const StationaritySamples test = concat(test_parts.empty() ? val_parts : test_parts);
  if (!test.y.empty()) out.metrics["stationarity"] = {{"accuracy", mlp_accuracy(*out.zupt, test)}, {"samples", test.y.size()}};
}

}  // namespace

TrainedModel train_model(const TrainData& data, const TrainConfig& config, const Progress& progress, const Notice& notice) {
  if (data.train.recordings.empty()) throw InputError("no training recordings");
  // With a parent, its architecture, preprocessing and window are the ones trained.
  const TrainConfig c = config.init ? inherit_from_parent(config, config.init->parent) : config;
  TrainedModel out;
  Run run(data, c, progress, notice, out);
  const ParentModel* parent = run.parent;
  const io::Recording& first = data.train.recordings.front();
  if (!first.emg) throw InputError(data.train.name_of(0) + ": no sEMG stream ('emg') to train on");
  const double rate = first.emg->rate_hz;
  const signal::Preprocessing pre = resolve_preprocessing(c, rate);
  if (parent && std::abs(parent->metadata.window.rate_hz - rate) > 1e-6 * rate)
    throw InputError(data.train.name_of(0) + ": sEMG at " + std::to_string(rate) + " Hz, the parent model " + parent->name +
                     " was trained at " + std::to_string(parent->metadata.window.rate_hz) + " Hz");

  // The windows.
  const bool with_force = force_in_every_recording(run);
  json alignment;
  run.d = c.align_to ? build_training_dataset(turned_to_reference(data, c, with_force, alignment), c, with_force)
                     : build_training_dataset(data, c, with_force);
  if (parent && c.init->keep_normalisation) keep_parent_normalisation(run.d, *parent);
  const bool tail_validation = data.validation.recordings.empty() && c.validation_tail > 0;
  if (tail_validation)
    run.note("validation: the last " + std::to_string(int(std::lround(100 * c.validation_tail))) +
             " % of every labelled segment of the training sessions");
  run.scored = run.d.test.empty() ? &run.d.validation : &run.d.test;
  const std::string scored_name = run.d.test.empty() ? (tail_validation ? "validation (tails)" : "validation") : "test";
  if (run.d.test.empty()) run.note("no test recordings: the metrics are on the validation split");

  // The networks, in the order their seeds are drawn.
  run.provenance = provenance_of(run, tail_validation, alignment);
  out.metrics = {{"split", scored_name}};
  const int rotation_steps = train_gesture_network(run);
  if (with_force) train_force_networks(run, rotation_steps);
  train_stationarity_network(run);

  // The metadata.
  out.metadata.preprocessing = pre.empty() ? json::object() : pre.to_json();
  const signal::WindowSamples ws = run.d.samples;
  out.metadata.window = {run.d.rate_hz, ws.length, ws.step};
  out.metadata.q_offset = c.q_offset;
  out.metadata.wrist = c.wrist;
  out.metadata.extra["training"] = run.provenance;
  out.metadata.extra["normalisation"] = normalisation_json(c, pre.settling_samples(), parent && c.init->keep_normalisation);
  out.metrics["training"] = run.provenance["networks"];
  out.metrics["training_seconds"] = run.seconds;
  return out;
}

TrainedModel train_stationarity_model(const std::vector<io::ImuCsv>& train, const std::vector<io::ImuCsv>& validation,
                                      const TrainConfig& c, const Progress& progress) {
  if (train.empty()) throw InputError("no training trials");
  std::vector<StationaritySamples> train_parts, val_parts;
  for (const auto& t : train) {
    auto s = stationarity_samples(t);
    if (validation.empty()) {
      auto [head, tail] = split_tail(s, c.validation_tail > 0 ? c.validation_tail : 0.2);
      train_parts.push_back(std::move(head));
      val_parts.push_back(std::move(tail));
    } else {
      train_parts.push_back(std::move(s));
    }
  }
  for (const auto& t : validation) val_parts.push_back(stationarity_samples(t));
  const StationaritySamples tr = concat(train_parts), val = concat(val_parts);
  ThreadPool pool(std::max(1, c.threads));
  Rng seeds(c.seed);
  TrainedModel out;
  out.zupt = std::make_unique<StationarityMlpTrain<float>>(seeds.next());
  const NetworkReport rep = train_mlp(*out.zupt, tr, &val, c.mlp, pool, seeds.next(), progress);
  json sources = json::array();
  for (const auto& t : train) sources.push_back(recording_key(t.source));
  json net = network_json(rep, "CA");
  net["labels"] = tr.label_source;
  out.metadata.networks["zupt"] = {{"type", "stationarity_mlp"}};
  out.metadata.extra["training"] = {{"midhmi", library_version()}, {"seed", c.seed}, {"threads", c.threads},
                                    {"splits", {{"train", sources}}}, {"networks", {{"zupt", net}}}};
  out.metrics = {{"split", "validation"}, {"stationarity", {{"accuracy", rep.best_val_metric}, {"samples", val.y.size()}}},
                 {"training", {{"zupt", net}}}, {"training_seconds", {{"zupt", rep.seconds}}}};
  return out;
}

namespace {

io::SafetensorsWriter writer_of(TrainedModel& m) {
  io::SafetensorsWriter w;
  if (m.adf) add_tensors(w, m.adf->state_dict());
  for (auto& [gesture, net] : m.mcf) add_tensors(w, net->state_dict("mcf." + gesture));
  if (m.zupt) add_tensors(w, m.zupt->state_dict());
  w.set_metadata("midhmi", m.metadata.to_json_string());
  return w;
}

}  // namespace

std::vector<std::uint8_t> TrainedModel::bytes() { return writer_of(*this).bytes(); }

void TrainedModel::write(const std::filesystem::path& path) { writer_of(*this).write(path); }

}  // namespace midhmi::train
