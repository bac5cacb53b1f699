#include "training_data.hpp"

#include <algorithm>
#include <set>
#include <thread>

#include "cli_util.hpp"
#include "input_files.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/number_format.hpp"
#include "midhmi/io/recording_check.hpp"
#include "midhmi/io/recording_file.hpp"
#include "midhmi/train/parent_adaptation.hpp"

namespace midhmi::cli {
namespace {

void apply_optimiser(const Args& args, const std::string& epochs_option, train::OptimiserOptions& o) {
  if (args.has(epochs_option)) o.epochs = int(args.get_int(epochs_option));
  if (args.has("lr")) o.lr = args.get_double("lr");
  if (args.has("patience")) o.patience = int(args.get_int("patience"));
  if (o.epochs < 1) throw UsageError("--" + epochs_option + " must be at least 1");
  if (!(o.lr > 0)) throw UsageError("--lr must be positive");
}

models::AdfFusion adf_fusion(const std::string& name) {
  for (auto f : {models::AdfFusion::dual, models::AdfFusion::data, models::AdfFusion::feature, models::AdfFusion::emg_only})
    if (models::to_string(f) == name) return f;
  throw UsageError("unknown fusion '" + name + "'");
}

// "LO,HI" in percent (0,100: the minimum and maximum) as quantiles.
std::pair<double, double> parse_percentiles(const std::string& text) {
  const auto comma = text.find(',');
  double lo = -1, hi = -1;
  try {
    if (comma == std::string::npos) throw std::invalid_argument(text);
    lo = std::stod(text.substr(0, comma));
    hi = std::stod(text.substr(comma + 1));
  } catch (const std::exception&) {
    throw UsageError("--norm-percentiles takes LO,HI in percent (e.g. 0.1,99.9), not '" + text + "'");
  }
  if (!(lo >= 0 && lo < hi && hi <= 100)) throw UsageError("--norm-percentiles: need 0 <= LO < HI <= 100 (got " + text + ")");
  return {lo / 100.0, hi / 100.0};
}

}  // namespace


train::RecordingSet read_recordings(const std::vector<std::string>& items, const std::string& option, bool leave_emg_on_disk) {
  train::RecordingSet s;
  for (const auto& f : expand_inputs(items, {".h5", ".hdf5"}, ".h5 recordings", option)) {
    s.recordings.push_back(io::read_untrusted_recording(f));
    s.sources.push_back(f.string());
    if (leave_emg_on_disk) {
      train::drop_samples(s.recordings.back());
      s.sample_files.push_back(f);
    }
  }
  return s;
}

void add_training_options(Args& args) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  args.option("fusion", "dual|data|feature|emg_only", "ADF-Net's fusion of sEMG and wrist orientation", "dual")
      .flag("no-attention", "ADF-Net and MCF-Net without channel and temporal attention")
      .option("force-fusion", "dual|emg_only", "MCF-Net's inputs (default: dual, emg_only when --fusion emg_only)")
      .option("epochs", "N", "ADF-Net epochs", std::to_string(train::AdfTrainOptions{}.optimiser.epochs))
      .option("force-epochs", "N", "MCF-Net epochs", std::to_string(train::McfTrainOptions{}.optimiser.epochs))
      .option("zupt-epochs", "N", "stationarity MLP epochs", std::to_string(train::MlpTrainOptions{}.optimiser.epochs))
      .option("batch", "N", "ADF-Net windows per step", std::to_string(train::AdfTrainOptions{}.optimiser.batch))
      .option("lr", "RATE", "Adam's learning rate for every network (default 1e-3)")
      .option("patience", "EPOCHS", "early stopping after this many epochs without a better validation score")
      .option("dropout", "P", "ADF-Net dropout before fc2", "0")
      .option("sequence", "N", "MCF-Net windows per sequence (truncated BPTT length)", std::to_string(train::McfTrainOptions{}.sequence))
      .option("hidden", "N", "ADF-Net fc1 width", "128")
      .option("kernel", "K", "convolution kernel of the feature extractors (odd)", "5")
      .option("fe-blocks", "N", "residual blocks per feature extractor", "2")
      .option("lstm-hidden", "N", "MCF-Net LSTM width", "64")
      .option("wrist", "relative|paper", "the wrist-orientation form recorded in the model", "relative")
      .option("q-offset", "W,X,Y,Z", "world_q_imuworld from `midhmi calibrate`, written to the model", "1,0,0,0")
      .option("norm-percentiles", "LO,HI", "norm.emg_min / emg_max: these percentiles of each channel's training sEMG "
              "(0,100: the minimum and maximum)", "0,100")
      .option("align-to", "MODEL.safetensors", "turn each training recording's electrodes to the ring rotation under which "
              "this model recognises it best (training on many people)")
      .flag("normalise-per-recording", "map each training recording's own range onto the split's (training on many "
            "people for a model that is adapted to each new user)")
      .option("augment-gain", "SD", "augmentation: each channel's gain exp(N(0, SD)) per window (0: off)", "0")
      .option("augment-noise-snr", "DB", "augmentation: white noise at this SNR per channel and window (default: off)")
      .option("augment-shift", "SECONDS", "augmentation: windows shifted by up to +-SECONDS (0: off)", "0")
      .option("augment-electrode-shift", "ELECTRODES", "augmentation: the armband turned by up to +-ELECTRODES around the "
              "arm, from the recording's layout (0: off)", "0")
      .option("augment-gain-field", "SD", "augmentation: a gain that varies smoothly around the arm, exp of a random "
              "3-harmonic field of sd SD, per window, from the recording's layout (0: off)", "0")
      .flag("no-baselines", "skip LDA and the random forest on the same windows")
      .option("baseline-windows", "N", "fit LDA and the random forest on at most N training windows, spread evenly "
              "(0: all)", std::to_string(train::kBaselineWindowsBesideTraining))
      .option("scratch", "DIR|off", "keep the aligned training data in an unlinked scratch file in DIR, read back a window at "
              "a time, instead of in memory (the same model, byte for byte). Default (midhmi train): in memory, or a scratch "
              "file in the system's temporary directory when three times the recordings' bytes exceed half of this machine's "
              "memory; off: in memory always")
      .option("seed", "N", "seed of initialisation and shuffling", "1")
      .option("threads", "N", "worker threads (the same seed and thread count give the same file bit for bit)",
              std::to_string(hw));
  add_window_options(args);
}

train::TrainConfig training_config(const Args& args) {
  train::TrainConfig c;
  c.fusion = adf_fusion(args.get_choice("fusion", {"dual", "data", "feature", "emg_only"}));
  c.attention = !args.has("no-attention");
  if (args.has("force-fusion")) c.force_fusion = args.get_choice("force-fusion", {"dual", "emg_only"}) == "dual" ? models::McfFusion::dual : models::McfFusion::emg_only;
  c.hidden = int(args.get_int("hidden"));
  c.kernel = int(args.get_int("kernel"));
  c.fe_blocks = int(args.get_int("fe-blocks"));
  if (c.kernel < 1 || c.kernel % 2 == 0) throw UsageError("--kernel must be odd and positive");
  if (c.fe_blocks < 1) throw UsageError("--fe-blocks must be at least 1");
  c.lstm_hidden = int(args.get_int("lstm-hidden"));
  apply_window_options(args, c);
  c.wrist = parse_wrist_form(args.get_choice("wrist", {"relative", "paper"}));
  c.q_offset = parse_quaternion(args.get("q-offset"), "--q-offset");
  c.train_force = !args.has("no-force");
  c.train_stationarity = !args.has("no-stationarity");
  apply_optimiser(args, "epochs", c.adf.optimiser);
  apply_optimiser(args, "force-epochs", c.mcf.optimiser);
  apply_optimiser(args, "zupt-epochs", c.mlp.optimiser);
  if (args.has("batch")) c.adf.optimiser.batch = int(args.get_int("batch"));
  if (c.adf.optimiser.batch < 1) throw UsageError("--batch must be at least 1");
  c.mcf.sequence = int(args.get_int("sequence"));
  if (c.mcf.sequence < 1) throw UsageError("--sequence must be at least 1");
  c.adf.dropout = args.get_double("dropout");
  c.seed = std::uint64_t(args.get_int("seed"));
  c.threads = int(args.get_int("threads"));
  if (c.threads < 1) throw UsageError("--threads must be at least 1");
  const auto norm = parse_percentiles(args.get("norm-percentiles"));
  c.norm_low_quantile = norm.first;
  c.norm_high_quantile = norm.second;
  c.per_recording_range = args.has("normalise-per-recording");
  if (auto dir = args.get_optional("scratch"); dir && *dir != "off") {
    if (!std::filesystem::is_directory(*dir)) throw UsageError("--scratch " + *dir + ": not a directory");
    c.scratch_dir = *dir;
  }
  if (args.has("align-to")) c.align_to = train::ParentModel::read(args.get("align-to"));
  c.adf.augment.gain_sd = args.get_double("augment-gain");
  c.adf.augment.noise_snr_db = args.has("augment-noise-snr") ? args.get_double("augment-noise-snr") : 0.0;
  c.adf.augment.shift_s = args.get_double("augment-shift");
  c.adf.augment.electrode_shift = args.get_double("augment-electrode-shift");
  c.adf.augment.gain_field_sd = args.get_double("augment-gain-field");
  try {
    c.adf.augment.validate();
  } catch (const ConfigError& e) {
    throw UsageError(std::string("--augment-*: ") + e.what());
  }
  c.baselines = !args.has("no-baselines");
  const long baseline_windows = args.get_int("baseline-windows");
  if (baseline_windows < 0) throw UsageError("--baseline-windows: a count of windows (0: all), got " + std::to_string(baseline_windows));
  c.baseline.max_train_windows = std::size_t(baseline_windows);
  return c;
}


void add_adaptation_options(Args& args) {
  args.flag("no-align-electrodes", "with a parent model: do not turn its electrodes to the rotation (for ring layouts) "
            "under which it recognises the new training windows best")
      .flag("keep-normalisation", "with a parent model: keep the parent's norm.emg_min / emg_max (default: fit them on --train)")
      .option("adapt", "all|head|slow", "with a parent model: adapt every tensor alike, only the head (feature extractors frozen), "
              "or the feature extractors at --feature-lr-scale of the rate", "all")
      .option("feature-lr-scale", "F", "with --adapt slow: the feature extractors' learning rate relative to --lr", "0.1");
}

void apply_parent(const Args& args, train::TrainConfig& c, train::ParentModel parent, const std::string& what) {
  train::AdaptationRequest r;
  try {
    r.tensors = train::adaptation_tensors(args.get_choice("adapt", {"all", "head", "slow"}));
  } catch (const ConfigError& e) {
    throw UsageError(std::string("--adapt: ") + e.what());
  }
  r.feature_lr_scale = args.get_double("feature-lr-scale");
  r.keep_normalisation = args.has("keep-normalisation");
  r.align_electrodes = !args.has("no-align-electrodes");
  std::set<std::string> asked;
  for (const auto& o : train::parent_fixed_options())
    if (args.has(o)) asked.insert(o);
  try {
    train::adapt_from_parent(c, std::move(parent), r, asked, [](const std::string& o) { return "--" + o; }, what);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
}

void add_feature_threshold_options(Args& args) {
  args.option("zc-threshold", "UNITS", "ZC threshold in the recording's units", "1")
      .option("ssc-threshold", "UNITS2", "SSC threshold in squared units", "1");
}

signal::FeatureThresholds feature_thresholds(const Args& args) {
  return {args.get_double("zc-threshold"), args.get_double("ssc-threshold")};
}

void add_window_options(Args& args) {
  args.option("window", "SECONDS", "window length", format_number(signal::WindowTiming{}.length_s))
      .option("step", "SECONDS", "window step", format_number(signal::WindowTiming{}.step_s))
      .option("preprocessing", "auto|none|FILE.json",
              "sEMG filters (auto: 20-450 Hz band-pass + mains notch at rates >= 1 kHz, none below)", "auto")
      .option("mains", "HZ", "the notch of the automatic preprocessing (50 or 60; 0 for none)", "50")
      .option("validation-tail", "FRACTION", "without --val: the held-out tail of every labelled segment (0: none, "
              "the epoch is chosen on the training windows)", "0.2");
}

void apply_window_options(const Args& args, train::TrainConfig& c) {
  c.timing.length_s = args.get_double("window");
  c.timing.step_s = args.get_double("step");
  if (!(c.timing.length_s > 0) || !(c.timing.step_s > 0)) throw UsageError("--window and --step must be positive");
  c.preprocessing = train::preprocessing_setting(args.get("preprocessing"), "--preprocessing");
  c.mains_hz = args.get_double("mains");
  c.validation_tail = args.get_double("validation-tail");
  if (!(c.validation_tail >= 0 && c.validation_tail < 1)) throw UsageError("--validation-tail must lie in [0, 1)");
}

}  // namespace midhmi::cli
