// Training ADF-Net: the epochs over shuffled windows, its batch-norm statistics, predictions.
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

using loop::argmax;
using loop::EpochScores;
using loop::Clock;
using loop::kBatchNormWindows;
using loop::Optimiser;
using loop::recompute_batchnorm;
using loop::run_epochs;
using loop::seconds_since;
using nn::train::BatchLayout;
using nn::train::StateDict;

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

}  // namespace midhmi::train
