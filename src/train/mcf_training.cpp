// Training an MCF-Net on one gesture's window sequences: the epochs, its batch-norm statistics, predictions.
#include "midhmi/train/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"
#include "midhmi/core/random.hpp"
#include "midhmi/signal/metrics.hpp"
#include "midhmi/train/losses.hpp"

#include "epoch_loop.hpp"

namespace midhmi::train {

using loop::EpochScores;
using loop::Clock;
using loop::kBatchNormWindows;
using loop::Optimiser;
using loop::recompute_batchnorm;
using loop::run_epochs;
using loop::seconds_since;
using nn::train::BatchLayout;
using nn::train::StateDict;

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

}  // namespace midhmi::train
