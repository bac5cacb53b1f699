#include "midhmi/train/statistics_adaptation.hpp"

#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/core/random.hpp"
#include "midhmi/core/rest_class.hpp"
#include "midhmi/core/statistics.hpp"
#include "midhmi/core/thread_pool.hpp"
#include "midhmi/models/network_config.hpp"
#include "midhmi/signal/aligned_session.hpp"
#include "midhmi/signal/windows.hpp"
#include "midhmi/train/adfnet.hpp"
#include "midhmi/train/dataset.hpp"
#include "midhmi/train/export.hpp"
#include "midhmi/train/per_recording.hpp"
#include "midhmi/train/trainer.hpp"

namespace midhmi::train {
namespace {

// The recordings in a message about all of them: the first, and "..." for more.
std::string names_of(const RecordingSet& set) { return set.name_of(0) + (set.recordings.size() > 1 ? ", ..." : ""); }

// Below this ratio of the windows' sEMG RMS (90th over 10th percentile) a
// recording holds no muscle activity to speak of: rest alone measured 1.1,
// sessions with grasps 5.2 to 14 (the Myo Armband Dataset) and 9 to 22
// (simulated). Adapted on rest alone, the network centres on rest and
// reads it as grasps.
constexpr double kMinActivityRatio = 1.5;

}  // namespace

StatisticsAdaptation adapt_statistics(const ParentModel& parent, const RecordingSet& recordings,
                                      const StatisticsAdaptationOptions& o) {
  if (!parent.metadata.networks.contains("adf"))
    throw InputError(parent.name + ": the model has no gesture network 'adf' to adapt");
  if (recordings.recordings.empty()) throw InputError("no recordings to adapt on");
  if (!(o.max_rest_share > 0 && o.max_rest_share < 1))
    throw ConfigError("the adaptation's max_rest_share is " + format_number(o.max_rest_share) + ": a share above 0 and below 1");
  if (o.batch < 2) throw ConfigError("the adaptation's batch is " + std::to_string(o.batch) + " windows: BatchNorm needs two or more");
  models::AdfConfig cfg;
  try {
    cfg = models::AdfConfig::from_json(parent.metadata.networks.at("adf"), "adf");
  } catch (const ConfigError& e) {
    throw InputError(parent.name + ": " + e.what());
  }
  const models::WindowSpec& spec = parent.metadata.window;
  signal::AlignOptions align;
  align.preprocessing = signal::Preprocessing::from_json(parent.metadata.preprocessing);
  align.wrist = parent.metadata.wrist;
  align.q_offset = parent.metadata.q_offset;
  align.need_wrist = cfg.fusion != models::AdfFusion::emg_only;
  const std::size_t settling = std::size_t(std::max(0, align.preprocessing.settling_samples()));
  const signal::WindowSamples samples{spec.length, spec.step};
  signal::WindowOptions wo;
  wo.samples = samples;
  wo.exclude_unlabelled = false;  // the user's recordings need no labels
  wo.exclude_straddling = false;

  // One SessionData per recording: what fill_batch() reads the windows from.
  std::vector<SessionData> sessions;
  sessions.reserve(recordings.recordings.size());
  StatisticsAdaptation out;
  long used_samples = 0;
  for (std::size_t i = 0; i < recordings.recordings.size(); ++i) {
    const io::Recording& r = recordings.recordings[i];
    const std::string source = recordings.name_of(i);
    if (!r.emg) throw InputError(source + ": no sEMG stream ('emg') to adapt on");
    if (std::abs(r.emg->rate_hz - spec.rate_hz) > 1e-6 * spec.rate_hz)
      throw InputError(source + ": sEMG at " + format_number(r.emg->rate_hz) + " Hz, the model " + parent.name + " reads " +
                       format_number(spec.rate_hz) + " Hz");
    if (r.emg->channels() != cfg.emg_channels)
      throw InputError(source + ": " + std::to_string(r.emg->channels()) + " sEMG channels, the model " + parent.name + " reads " +
                       std::to_string(cfg.emg_channels));
    SessionData s;
    s.source = source;
    s.layout = r.emg->layout;
    s.aligned = std::make_shared<const signal::AlignedSession>(signal::align_session(r, align, source));
    for (const signal::Window& w : signal::make_windows(*s.aligned, wo))
      if (w.first >= settling) s.windows.push_back(w);  // the filters' start-up transient is no one's sEMG
    if (!s.windows.empty())
      used_samples += long(s.windows.back().first + std::size_t(spec.length) - s.windows.front().first);
    sessions.push_back(std::move(s));
  }
  std::vector<WindowRef> windows = all_windows(sessions);
  const std::size_t batch = std::size_t(o.batch);
  if (windows.size() < 2 * batch)
    throw InputError("the recordings hold " + std::to_string(windows.size()) + " complete windows without gaps (" +
                     names_of(recordings) + "); adapting needs at least " +
                     std::to_string(2 * batch) + ", about " + std::to_string(int(std::ceil(2.0 * double(batch) * spec.step / spec.rate_hz))) +
                     " s of sEMG");
  {
    std::vector<double> rms;
    rms.reserve(windows.size());
    io::Rows<float> rows;
    for (const WindowRef& w : windows) {
      session_rows(*w.session, w.session->windows[w.window].first, std::size_t(spec.length), rows);
      const auto block = rows.leftCols(cfg.emg_channels);
      rms.push_back(std::sqrt(block.cast<double>().array().square().mean()));
    }
    out.activity_ratio = percentile(rms, 0.9) / std::max(percentile(rms, 0.1), 1e-30);
    if (out.activity_ratio < kMinActivityRatio)
      throw InputError(names_of(recordings) +
                       ": the sEMG barely varies (the 90th percentile of the windows' RMS is " + format_number(std::round(out.activity_ratio * 100) / 100) +
                       " times the 10th): no grasp to adapt on; record the user making the grasps, with rest between them");
  }

  AdfNetTrain<float> net(cfg, o.seed);
  read_tensors(parent.file, net.state_dict());
  ThreadPool pool(std::max(1, o.threads));
  net.set_thread_pool(pool);
  // Shuffled, so that each batch mixes the user's grasps and rest as the
  // training batches mixed the training people's; full batches only.
  Rng rng(o.seed);
  shuffle(windows, rng);
  // The statistics are those of the windows' mix: a recording mostly at
  // rest would make rest the "normal" the network centres on, and a grasp
  // would then read as an outlier. Adapted on every window first, the
  // network tells rest from activity (the parent as it was may not: a user
  // much stronger than its people reads as something else); windows it
  // reads as rest beyond max_rest_share are left out (the last ones of the
  // shuffled order), and the statistics are estimated again without them.
  recompute_adf_statistics(net, windows, windows.size() / batch, batch, samples);
  const std::vector<int> read_as = predict_adf(net, windows, samples);
  std::vector<WindowRef> rest, active;
  for (std::size_t i = 0; i < windows.size(); ++i)
    (is_rest_class(cfg.classes[std::size_t(read_as[i])]) ? rest : active).push_back(windows[i]);
  out.rest_share = double(rest.size()) / double(windows.size());
  const auto rest_kept = std::size_t(std::floor(o.max_rest_share / (1.0 - o.max_rest_share) * double(active.size())));
  if (rest.size() > rest_kept) {
    out.rest_left_out = long(rest.size() - rest_kept);
    rest.resize(rest_kept);
    windows = std::move(active);
    windows.insert(windows.end(), rest.begin(), rest.end());
    shuffle(windows, rng);
    if (windows.size() < 2 * batch)
      throw InputError(names_of(recordings) + ": the model reads " +
                       std::to_string(int(std::lround(100 * out.rest_share))) + " % of the windows as rest, leaving " +
                       std::to_string(windows.size()) + " windows of grasps and rest; adapting needs at least " +
                       std::to_string(2 * batch) + ": record the grasps");
    recompute_adf_statistics(net, windows, windows.size() / batch, batch, samples);
  }
  net.for_each_batchnorm([&](auto&) { ++out.batchnorms; });
  out.windows = long(windows.size() / batch * batch);
  out.seconds = double(used_samples) / spec.rate_hz;

  // ADF-Net from the adapted network; every other tensor as the parent has it.
  add_tensors(out.file, net.state_dict());
  for (const io::TensorView& t : parent.file.tensors())
    if (t.name.rfind("adf.", 0) != 0) out.file.add(t.name, t.dtype, t.shape, t.bytes);
  models::ModelMetadata meta = parent.metadata;
  nlohmann::json names = nlohmann::json::array();
  for (std::size_t i = 0; i < recordings.recordings.size(); ++i) names.push_back(recording_key(recordings.name_of(i)));
  meta.extra["statistics_adaptation"] = {{"parent", {{"file", parent.name}, {"sha256", parent.sha256}}},
                                         {"recordings", names},
                                         {"windows", out.windows},
                                         {"rest_share", out.rest_share},
                                         {"max_rest_share", o.max_rest_share},
                                         {"batch", o.batch},
                                         {"seed", o.seed},
                                         {"networks", nlohmann::json::array({"adf"})}};
  for (const auto& [key, value] : parent.file.metadata())
    if (key != "midhmi") out.file.set_metadata(key, value);
  out.file.set_metadata("midhmi", meta.to_json_string());
  return out;
}

}  // namespace midhmi::train
