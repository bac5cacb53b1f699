#include "midhmi/train/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/core/random.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/train/losses.hpp"

namespace midhmi::train {
namespace {

using Clock = std::chrono::steady_clock;
using nn::train::BatchLayout;
using nn::train::Param;
using nn::train::StateDict;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Every value of a network's state, to keep the best epoch's.
class Snapshot {
 public:
  void take(const StateDict<float>& s) {
    values_.clear();
    counters_.clear();
    for (const auto& e : s.entries()) {
      if (e.tensor) values_.push_back(e.tensor->value);
      else counters_.push_back(e.counter->value);
    }
  }
  void restore(const StateDict<float>& s) const {
    std::size_t v = 0, c = 0;
    for (const auto& e : s.entries()) {
      if (e.tensor) e.tensor->value = values_[v++];
      else e.counter->value = counters_[c++];
    }
  }
  bool empty() const noexcept { return values_.empty(); }

 private:
  std::vector<nn::Vec<float>> values_;
  std::vector<std::int64_t> counters_;
};

// Adam over a network's trainable tensors, with the schedule and clipping.
// `lr_scale(name)` gives a tensor's rate relative to the schedule's; a
// tensor of scale 0 is frozen: neither stepped nor counted in the clipping.
using LrScale = std::function<double(const std::string&)>;

class Optimiser {
 public:
  Optimiser(const StateDict<float>& state, const OptimiserOptions& o, const LrScale& lr_scale = {})
      : o_(o), adam_({o.lr, 0.9, 0.999, 1e-8, o.weight_decay, o.decoupled_weight_decay}) {
    for (const auto& e : state.entries()) {
      if (e.kind != StateDict<float>::Kind::parameter) continue;
      const double scale = lr_scale ? lr_scale(e.name) : 1.0;
      if (scale == 0.0) continue;
      Param<float>* p = e.tensor;
      adam_.add(p->value.data(), p->grad.data(), p->value.size(), scale);
      grads_.push_back({p->grad.data(), p->grad.size()});
    }
    schedule_.kind = o.schedule;
    schedule_.lr = o.lr;
    schedule_.min_lr = o.min_lr;
    schedule_.total_epochs = std::max(1, o.epochs);
    schedule_.step_epochs = std::max(1, o.epochs / 3);
  }
  void start_epoch(int epoch) { adam_.set_lr(schedule_.at(epoch)); }
  void step() {
    if (o_.clip_norm > 0) clip_grad_norm<float>(grads_, o_.clip_norm);
    adam_.step();
  }

 private:
  OptimiserOptions o_;
  Adam<float> adam_;
  Schedule schedule_;
  std::vector<std::pair<float*, Eigen::Index>> grads_;
};

// Model selection: an epoch whose validation score beats the best so far
// (the first always does) becomes the best one, and its state is kept.
bool select_best(NetworkReport& rep, Snapshot& best, const StateDict<float>& state, int epoch, double val_metric) {
  const bool improved = rep.best_epoch < 0 || val_metric > rep.best_val_metric;
  if (improved) {
    rep.best_epoch = epoch;
    rep.best_val_metric = val_metric;
    best.take(state);
  }
  return improved;
}

struct EarlyStop {
  int patience;
  int since_best = 0;
  bool update(bool improved) {
    since_best = improved ? 0 : since_best + 1;
    return patience > 0 && since_best >= patience;
  }
};

void report(const Progress& progress, EpochReport r, double epoch_s, int epochs_left) {
  if (!progress) return;
  r.eta_s = epoch_s * epochs_left;
  progress(r);
}

// What one epoch measured: the training loss and metric, the validation
// metric, and the items (training and validation) it went through.
struct EpochScores {
  double loss, train_metric, val_metric, items;
};

// The epochs of every network's training: each sets the learning rate and
// runs `run_epoch()` (a shuffled pass over the training data, then the
// validation), keeps the state of the best validation metric so far,
// reports, and stops early; at the end the best state is restored.
template <class RunEpoch>
void run_epochs(const std::string& network, const char* metric, const OptimiserOptions& o, Optimiser& opt,
                const StateDict<float>& state, NetworkReport& rep, const Progress& progress, RunEpoch&& run_epoch) {
  Snapshot best;
  EarlyStop stop{o.patience};
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    const auto t_epoch = Clock::now();
    opt.start_epoch(epoch);
    const EpochScores r = run_epoch();
    const bool improved = select_best(rep, best, state, epoch, r.val_metric);
    const double s = seconds_since(t_epoch);
    report(progress,
           {network, epoch + 1, o.epochs, r.loss, r.train_metric, r.val_metric, metric, r.items / s, 0, improved}, s,
           o.epochs - epoch - 1);
    if (stop.update(improved)) break;
  }
  if (!best.empty()) best.restore(state);
}

// The running statistics that eval mode uses, recomputed with the current
// weights as the plain average over training batches (PyTorch:
// reset_running_stats() and momentum=None, as torch.optim.swa_utils.update_bn
// does). The momentum-0.1 average lags behind weights that Adam moves quickly,
// and left eval-mode accuracy far below training-mode accuracy on sEMG.
// `run(b)` makes one training-mode forward of batch b; no weight changes.
constexpr std::size_t kBatchNormWindows = 2048;  // windows per recomputation: enough for stable statistics

template <class Net, class Run>
void recompute_batchnorm(Net& net, std::size_t batches, Run&& run) {
  net.for_each_batchnorm([](auto& bn) {
    bn.reset_running_stats();
    bn.set_cumulative(true);
  });
  net.set_training(true);
  for (std::size_t b = 0; b < batches; ++b) run(b);
  net.for_each_batchnorm([](auto& bn) { bn.set_cumulative(false); });
  net.set_training(false);
}

int argmax(const Eigen::Ref<const nn::Mat<float>>& logits, Eigen::Index col) {
  Eigen::Index arg = 0;
  logits.col(col).maxCoeff(&arg);
  return int(arg);
}

}  // namespace

// ------------------------------------------------------------------ ADF-Net

void recompute_adf_statistics(AdfNetTrain<float>& net, const std::vector<WindowRef>& windows, std::size_t batches,
                              std::size_t batch, const signal::WindowSamples& samples) {
  nn::Mat<float> emg, quat;
  recompute_batchnorm(net, batches, [&](std::size_t k) {
    const std::size_t b = k * batch, e = std::min(windows.size(), b + batch);
    const BatchLayout l = net.layout(int(e - b), samples.length);
    fill_batch(windows, b, e, l, emg, quat);
    net.forward(emg, quat, l);
  });
}

std::vector<int> predict_adf(AdfNetTrain<float>& net, const std::vector<WindowRef>& windows,
                             const signal::WindowSamples& samples) {
  net.set_training(false);
  std::vector<int> out;
  nn::Mat<float> emg, quat;
  constexpr std::size_t kBatch = 64;
  for (std::size_t b = 0; b < windows.size(); b += kBatch) {
    const std::size_t e = std::min(windows.size(), b + kBatch);
    const BatchLayout l = net.layout(int(e - b), samples.length);
    fill_batch(windows, b, e, l, emg, quat);
    const auto logits = net.forward(emg, quat, l);
    for (Eigen::Index i = 0; i < logits.cols(); ++i) out.push_back(argmax(logits, i));
  }
  return out;
}

namespace {

double accuracy(const std::vector<WindowRef>& windows, const std::vector<int>& predicted) {
  if (windows.empty()) return 0;
  long right = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) right += predicted[i] == windows[i].session->windows[windows[i].window].gesture;
  return double(right) / double(windows.size());
}

}  // namespace

NetworkReport train_adf(AdfNetTrain<float>& net, const Dataset& d, const AdfTrainOptions& o,
                        ThreadPool& pool, std::uint64_t seed, const Progress& progress) {
  const auto t_start = Clock::now();
  net.set_thread_pool(pool);
  net.set_emg_range(d.range.min.cast<float>(), d.range.max.cast<float>());
  std::vector<WindowRef> train = all_windows(d.train);
  const std::vector<WindowRef> val = d.validation.empty() ? train : all_windows(d.validation);
  const std::size_t k = d.classes.size();
  Eigen::VectorXd weights;
  if (o.class_weights) {
    // Inverse frequency, normalised to mean 1 over the classes present.
    const auto counts = class_counts(train, k);
    weights = Eigen::VectorXd::Zero(Eigen::Index(k));
    int present = 0;
    for (std::size_t c = 0; c < k; ++c)
      if (counts[c]) {
        weights[Eigen::Index(c)] = double(train.size()) / double(counts[c]);
        ++present;
      }
    weights *= double(present) / weights.sum();
  }
  const StateDict<float> state = net.state_dict();
  const bool frozen = o.feature_lr_scale == 0.0;
  net.set_features_frozen(frozen);
  Optimiser opt(state, o.optimiser,
                [&](const std::string& name) { return AdfNetTrain<float>::is_feature_tensor(name) ? o.feature_lr_scale : 1.0; });
  Rng rng(seed);
  net.set_dropout_seed(rng.fork());
  Augmenter augment(o.augment, seed, d.rate_hz);
  if (o.augment.needs_layout())
    for (const auto& s : d.train) ring_layout(s.layout, s.aligned->channels(), s.source);  // refused before any epoch
  NetworkReport rep;
  rep.train_items = long(train.size());
  rep.val_items = long(val.size());
  nn::Mat<float> emg, quat;
  std::vector<int> targets;
  run_epochs("adf", "CA", o.optimiser, opt, state, rep, progress, [&] {
    net.set_training(true);
    shuffle(train, rng);
    double loss_sum = 0;
    long right = 0;
    const std::size_t batch = std::size_t(std::max(2, o.optimiser.batch));  // BatchNorm needs two or more windows
    for (std::size_t b = 0; b + 2 <= train.size(); b += batch) {
      const std::size_t e = std::min(train.size(), b + batch);
      const BatchLayout l = net.layout(int(e - b), d.samples.length);
      augment.fill_batch(train, b, e, l, emg, quat);  // fill_batch() itself when no augmentation is on
      targets.clear();
      for (std::size_t i = b; i < e; ++i) targets.push_back(train[i].session->windows[train[i].window].gesture);
      net.zero_grad();
      const auto logits = net.forward(emg, quat, l);
      for (Eigen::Index i = 0; i < logits.cols(); ++i) right += argmax(logits, i) == targets[std::size_t(i)];
      const LossAndGradient ce = cross_entropy(logits.cast<double>(), targets, weights);
      loss_sum += ce.loss * double(e - b);
      net.backward(ce.grad.cast<float>());
      opt.step();
    }
    if (!frozen)  // every BatchNorm of ADF-Net is in the feature extractors, whose statistics a frozen part keeps
      // The epoch's shuffled order: a sample of the training windows.
      recompute_adf_statistics(net, train, std::max<std::size_t>(1, std::min(train.size(), kBatchNormWindows) / batch), batch,
                               d.samples);
    const double val_ca = accuracy(val, predict_adf(net, val, d.samples));
    return EpochScores{loss_sum / double(train.size()), double(right) / double(train.size()), val_ca,
                       double(train.size() + val.size())};
  });
  net.set_features_frozen(false);
  net.set_training(false);
  rep.seconds = seconds_since(t_start);
  return rep;
}

// ------------------------------------------------------------------ MCF-Net

std::vector<std::vector<WindowRef>> gesture_sequences(const std::vector<SessionData>& split, int gesture, int length) {
  std::vector<std::vector<WindowRef>> out;
  for (const auto& s : split) {
    std::vector<WindowRef> run;
    auto flush = [&] {
      for (std::size_t i = 0; i + std::size_t(length) <= run.size(); i += std::size_t(length))
        out.emplace_back(run.begin() + std::ptrdiff_t(i), run.begin() + std::ptrdiff_t(i) + length);
      run.clear();
    };
    for (std::size_t w = 0; w < s.windows.size(); ++w) {
      const signal::Window& win = s.windows[w];
      // Consecutive: the previous window of the run was the previous window step of the session.
      const bool continues = !run.empty() && run.back().window + 1 == w &&
                             s.windows[run.back().window].first + (win.first - s.windows[w - 1].first) == win.first;
      if (win.gesture != gesture) {
        flush();
        continue;
      }
      if (!continues) flush();
      run.push_back({&s, w});
    }
    flush();
  }
  return out;
}

namespace {

// The windows of a batch of sequences, sequence-major.
std::vector<WindowRef> flatten(const std::vector<std::vector<WindowRef>>& seqs, std::size_t b, std::size_t e) {
  std::vector<WindowRef> out;
  for (std::size_t i = b; i < e; ++i) out.insert(out.end(), seqs[i].begin(), seqs[i].end());
  return out;
}

double r2_of(const std::vector<double>& y, const std::vector<double>& p) {
  if (y.size() < 2) return 0;
  return signal::r2(Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(y.size())),
                    Eigen::Map<const Eigen::VectorXd>(p.data(), Eigen::Index(p.size())));
}

}  // namespace

void predict_mcf(McfNetTrain<float>& net, const std::vector<std::vector<WindowRef>>& sequences,
                 const signal::WindowSamples& samples, std::vector<double>& estimates, std::vector<double>& targets) {
  net.set_training(false);
  estimates.clear();
  targets.clear();
  nn::Mat<float> emg, quat;
  constexpr std::size_t kBatch = 16;
  for (std::size_t b = 0; b < sequences.size(); b += kBatch) {
    const std::size_t e = std::min(sequences.size(), b + kBatch);
    const auto windows = flatten(sequences, b, e);
    const BatchLayout l = net.layout(int(windows.size()), samples.length);
    fill_batch(windows, 0, windows.size(), l, emg, quat);
    const auto f = net.forward(emg, quat, l, int(e - b));
    for (std::size_t i = 0; i < windows.size(); ++i) {
      estimates.push_back(f(0, Eigen::Index(i)));
      targets.push_back(windows[i].session->windows[windows[i].window].force);
    }
  }
}

NetworkReport train_mcf(McfNetTrain<float>& net, const Dataset& d, int gesture, const McfTrainOptions& o,
                        ThreadPool& pool, std::uint64_t seed, const Progress& progress) {
  const auto t_start = Clock::now();
  const std::string name = "mcf." + d.classes[std::size_t(gesture)];
  net.set_thread_pool(pool);
  net.set_emg_range(d.range.min.cast<float>(), d.range.max.cast<float>());
  auto train = gesture_sequences(d.train, gesture, o.sequence);
  if (train.empty())
    throw InputError(name + ": no training data for gesture '" + d.classes[std::size_t(gesture)] + "' (no run of " +
                     std::to_string(o.sequence) + " consecutive windows of it)");
  const auto val = d.validation.empty() ? train : gesture_sequences(d.validation, gesture, o.sequence);
  // Force normalisation from the training targets.
  double mean = 0, sq = 0;
  long n = 0;
  for (const auto& s : train)
    for (const auto& w : s) {
      const double f = w.session->windows[w.window].force;
      mean += f;
      sq += f * f;
      ++n;
    }
  mean /= double(n);
  const double scale = std::max(1.0, std::sqrt(std::max(0.0, sq / double(n) - mean * mean)));
  net.set_force_scaling(float(scale), float(mean));

  const StateDict<float> state = net.state_dict(name);
  const bool frozen = o.feature_lr_scale == 0.0;
  net.set_features_frozen(frozen);
  Optimiser opt(state, o.optimiser,
                [&](const std::string& n) { return McfNetTrain<float>::is_feature_tensor(n) ? o.feature_lr_scale : 1.0; });
  Rng rng(seed);
  NetworkReport rep;
  rep.train_items = n;
  nn::Mat<float> emg, quat;
  std::vector<double> est, tgt;
  run_epochs(name, "R2", o.optimiser, opt, state, rep, progress, [&] {
    net.set_training(true);
    shuffle(train, rng);
    double loss_sum = 0;
    long windows_seen = 0;
    std::vector<double> train_est, train_tgt;
    const std::size_t batch = std::size_t(std::max(1, o.optimiser.batch));
    for (std::size_t b = 0; b < train.size(); b += batch) {
      const std::size_t e = std::min(train.size(), b + batch);
      const auto windows = flatten(train, b, e);
      const BatchLayout l = net.layout(int(windows.size()), d.samples.length);
      fill_batch(windows, 0, windows.size(), l, emg, quat);
      Eigen::MatrixXd target(1, Eigen::Index(windows.size()));
      for (std::size_t i = 0; i < windows.size(); ++i) target(0, Eigen::Index(i)) = windows[i].session->windows[windows[i].window].force;
      net.zero_grad();
      const Eigen::MatrixXd force = net.forward(emg, quat, l, int(e - b)).cast<double>();
      const LossAndGradient mse = normalised_mse(force, target, scale);
      loss_sum += mse.loss * double(windows.size());
      windows_seen += long(windows.size());
      for (Eigen::Index i = 0; i < force.cols(); ++i) {
        train_est.push_back(force(0, i));
        train_tgt.push_back(target(0, i));
      }
      net.backward(mse.grad.cast<float>());
      opt.step();
    }
    if (!frozen) {  // MCF-Net's BatchNorms are all in its feature extractors
      const std::size_t per_batch = std::max<std::size_t>(1, std::min(train.size(), batch));
      const std::size_t windows_per_batch = per_batch * std::size_t(o.sequence);
      const std::size_t nb = std::max<std::size_t>(1, std::min(train.size() * std::size_t(o.sequence), kBatchNormWindows) / windows_per_batch);
      recompute_batchnorm(net, nb, [&](std::size_t k) {
        const std::size_t b = (k * per_batch) % train.size(), e = std::min(train.size(), b + per_batch);
        const auto windows = flatten(train, b, e);
        const BatchLayout l = net.layout(int(windows.size()), d.samples.length);
        fill_batch(windows, 0, windows.size(), l, emg, quat);
        net.forward(emg, quat, l, int(e - b));
      });
    }
    predict_mcf(net, val, d.samples, est, tgt);
    const double val_r2 = r2_of(tgt, est);
    return EpochScores{loss_sum / double(std::max(1L, windows_seen)), r2_of(train_tgt, train_est), val_r2,
                       double(windows_seen + long(est.size()))};
  });
  rep.val_items = long(est.size());
  net.set_features_frozen(false);
  net.set_training(false);
  rep.seconds = seconds_since(t_start);
  return rep;
}

// ------------------------------------------------------------------ stationarity MLP

namespace {

// The contract's input at sample k: [a(k), w(k), a(k-1), w(k-1), ..., a(k-5), w(k-5)].
void contract_input(const io::Rows<double>& acc, const io::Rows<double>& gyro, Eigen::Index k, Eigen::Ref<Eigen::VectorXd> x) {
  for (int j = 0; j < 6; ++j) {
    x.segment<3>(6 * j) = acc.row(k - j).transpose();
    x.segment<3>(6 * j + 3) = gyro.row(k - j).transpose();
  }
}

}  // namespace

std::optional<StationaritySamples> stationarity_samples(const io::Recording& r, const MlpTrainOptions& o) {
  if (!r.imu_hand || !r.imu_hand->has_acc() || !r.imu_hand->has_gyro() || r.imu_hand->size() < 7) return std::nullopt;
  const io::ImuStream& imu = *r.imu_hand;
  if (imu.gravity != GravityMode::included) throw InputError(r.subject + "/" + r.session + ": the stationarity MLP reads specific force (stream 'imu_hand' has gravity removed)");
  const std::size_t n = imu.size();
  std::vector<std::uint8_t> still(n, 0);
  StationaritySamples out;
  if (r.mocap && r.mocap->size() > 2) {
    // Speed of the motion-capture position by a central difference over +-speed_span_s.
    out.label_source = "motion-capture speed < " + std::to_string(o.stationary_speed_m_s) + " m/s";
    const auto& mt = r.mocap->t;
    auto position_at = [&](double t, Eigen::Vector3d& p) {
      if (t < mt.front() || t > mt.back()) return false;
      const auto it = std::upper_bound(mt.begin(), mt.end(), t);
      const std::size_t j = std::size_t(std::min<std::ptrdiff_t>(it - mt.begin(), std::ptrdiff_t(mt.size()) - 1)), i = j ? j - 1 : 0;
      const double a = mt[j] > mt[i] ? (t - mt[i]) / (mt[j] - mt[i]) : 0.0;
      p = ((1 - a) * r.mocap->position.row(Eigen::Index(i)) + a * r.mocap->position.row(Eigen::Index(j))).transpose();
      return true;
    };
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Vector3d a, b;
      if (position_at(imu.t[k] - o.speed_span_s, a) && position_at(imu.t[k] + o.speed_span_s, b))
        still[k] = (b - a).norm() / (2 * o.speed_span_s) < o.stationary_speed_m_s;
    }
  } else if (r.truth && r.truth->series.count("hand_stationary") && r.truth->size() == n) {
    out.label_source = "the recording's ground truth (hand_stationary)";
    const auto& s = r.truth->series.at("hand_stationary");
    for (std::size_t k = 0; k < n; ++k) still[k] = s(Eigen::Index(k), 0) > 0.5;
  } else {
    return std::nullopt;
  }
  out.x.resize(36, Eigen::Index(n - 5));
  for (std::size_t k = 5; k < n; ++k) {
    contract_input(imu.acc, imu.gyro, Eigen::Index(k), out.x.col(Eigen::Index(k - 5)));
    bool all = true;
    for (std::size_t j = 0; j < 6; ++j) all = all && still[k - j];
    out.y.push_back(all ? 1 : 0);
  }
  return out;
}

StationaritySamples stationarity_samples(const io::ImuCsv& trial) {
  if (!trial.has_stationary) throw InputError(trial.source + ": no stationarity column to train on");
  const std::size_t n = trial.samples.size();
  io::Rows<double> acc(Eigen::Index(n), 3), gyro(Eigen::Index(n), 3);
  for (std::size_t k = 0; k < n; ++k) {
    acc.row(Eigen::Index(k)) = trial.samples[k].acc.transpose();
    gyro.row(Eigen::Index(k)) = trial.samples[k].gyro.transpose();
  }
  StationaritySamples out;
  out.label_source = trial.source + " labels";
  out.x.resize(36, Eigen::Index(n > 5 ? n - 5 : 0));
  for (std::size_t k = 5; k < n; ++k) {
    contract_input(acc, gyro, Eigen::Index(k), out.x.col(Eigen::Index(k - 5)));
    out.y.push_back(trial.samples[k].stationary_label == 1 ? 1 : 0);
  }
  return out;
}

double mlp_accuracy(StationarityMlpTrain<float>& net, const StationaritySamples& s) {
  if (s.y.empty()) return 0;
  long right = 0;
  constexpr Eigen::Index kBatch = 1024;
  for (Eigen::Index b = 0; b < s.x.cols(); b += kBatch) {
    const Eigen::Index e = std::min(s.x.cols(), b + kBatch);
    const auto logits = net.forward(s.x.middleCols(b, e - b).cast<float>());
    for (Eigen::Index i = 0; i < logits.cols(); ++i) right += argmax(logits, i) == s.y[std::size_t(b + i)];
  }
  return double(right) / double(s.y.size());
}

NetworkReport train_mlp(StationarityMlpTrain<float>& net, const StationaritySamples& train,
                        const StationaritySamples* validation, const MlpTrainOptions& o, ThreadPool& pool,
                        std::uint64_t seed, const Progress& progress) {
  const auto t_start = Clock::now();
  if (train.y.empty()) throw InputError("zupt: no samples to train the stationarity MLP on");
  net.set_thread_pool(pool);
  const Eigen::VectorXd mean = train.x.rowwise().mean();
  const Eigen::VectorXd sd =
      ((train.x.colwise() - mean).array().square().rowwise().sum() / double(train.x.cols())).sqrt().max(1e-6).matrix();
  net.set_standardisation(mean.cast<float>(), sd.cast<float>());
  const StateDict<float> state = net.state_dict();
  Optimiser opt(state, o.optimiser);
  Rng rng(seed);
  std::vector<Eigen::Index> order(std::size_t(train.x.cols()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = Eigen::Index(i);
  const StationaritySamples& val = validation ? *validation : train;
  NetworkReport rep;
  rep.train_items = long(train.y.size());
  rep.val_items = long(val.y.size());
  nn::Mat<float> x;
  std::vector<int> targets;
  run_epochs("zupt", "CA", o.optimiser, opt, state, rep, progress, [&] {
    shuffle(order, rng);
    double loss_sum = 0;
    long right = 0;
    const std::size_t batch = std::size_t(std::max(1, o.optimiser.batch));
    for (std::size_t b = 0; b < order.size(); b += batch) {
      const std::size_t e = std::min(order.size(), b + batch);
      x.resize(36, Eigen::Index(e - b));
      targets.clear();
      for (std::size_t i = b; i < e; ++i) {
        x.col(Eigen::Index(i - b)) = train.x.col(order[i]).cast<float>();
        targets.push_back(train.y[std::size_t(order[i])]);
      }
      net.zero_grad();
      const auto logits = net.forward(x);
      for (Eigen::Index i = 0; i < logits.cols(); ++i) right += argmax(logits, i) == targets[std::size_t(i)];
      const LossAndGradient ce = cross_entropy(logits.cast<double>(), targets);
      loss_sum += ce.loss * double(e - b);
      net.backward(ce.grad.cast<float>());
      opt.step();
    }
    const double val_ca = mlp_accuracy(net, val);
    return EpochScores{loss_sum / double(order.size()), double(right) / double(order.size()), val_ca,
                       double(order.size() + val.y.size())};
  });
  rep.seconds = seconds_since(t_start);
  return rep;
}

}  // namespace midhmi::train
