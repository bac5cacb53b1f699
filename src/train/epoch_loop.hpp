#pragma once
// What the three training loops (ADF-Net, MCF-Net, the stationarity MLP)
// share, private to src/train/: the best epoch's snapshot, Adam with its
// schedule and clipping, model selection and early stopping, the epoch
// loop, the batch-norm statistics recomputed at the end, arg-max.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "midhmi/train/trainer.hpp"

namespace midhmi::train::loop {

using Clock = std::chrono::steady_clock;
using nn::train::BatchLayout;
using nn::train::Param;
using nn::train::StateDict;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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
inline bool select_best(NetworkReport& rep, Snapshot& best, const StateDict<float>& state, int epoch, double val_metric) {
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

inline void report(const Progress& progress, EpochReport r, double epoch_s, int epochs_left) {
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
inline constexpr std::size_t kBatchNormWindows = 2048;  // windows per recomputation: enough for stable statistics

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

inline int argmax(const Eigen::Ref<const nn::Mat<float>>& logits, Eigen::Index col) {
  Eigen::Index arg = 0;
  logits.col(col).maxCoeff(&arg);
  return int(arg);
}

}  // namespace midhmi::train::loop
