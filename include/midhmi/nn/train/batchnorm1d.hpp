#pragma once
// BatchNorm1d in training form (PyTorch, eps 1e-5, momentum 0.1), on the
// batch layout.
//
// Training mode, per channel over the M = N T values of the batch:
//   mean = sum x / M,  var = sum (x - mean)^2 / M          (biased: normalises)
//   xhat = (x - mean) / sqrt(var + eps),  y = weight xhat + bias
//   running_mean = (1 - m) running_mean + m mean
//   running_var  = (1 - m) running_var  + m var M / (M - 1)   (UNBIASED, as PyTorch)
//   num_batches_tracked += 1
// and the backward pass carries the coupling through the batch statistics:
//   dx = weight / (M sqrt(var + eps)) (M dy - sum dy - xhat sum(dy xhat)).
// Eval mode uses the running statistics: dx = weight dy / sqrt(running_var + eps).
// With set_cumulative(true) the running statistics are a plain average of
// the batch statistics instead (PyTorch's momentum=None).
//
// The statistics are two-pass sums over the windows only (the zero padding
// would bias them), one partial sum per group of windows, summed in order.
#include <cmath>
#include <vector>

#include "midhmi/nn/train/batch.hpp"
#include "midhmi/nn/train/parameters.hpp"
#include "midhmi/core/thread_pool.hpp"

namespace midhmi::nn::train {

template <class T>
class BatchNorm1d {
 public:
  static constexpr double kEps = 1e-5, kMomentum = 0.1;
  /// Windows per thread below which the work is not split.
  static constexpr Index kMinWindows = 4;

  explicit BatchNorm1d(int channels)
      : c_(channels), weight_("weight", {channels}, true), bias_("bias", {channels}, true),
        running_mean_("running_mean", {channels}, false),
        running_var_("running_var", {channels}, false), count_{"num_batches_tracked", 0} {
    init();
  }

  int channels() const noexcept { return c_; }
  void init() noexcept {
    weight_.value.setOnes();
    bias_.value.setZero();
    running_mean_.value.setZero();
    running_var_.value.setOnes();
    count_.value = 0;
  }
  void state(const std::string& prefix, StateDict<T>& out) {
    out.add(prefix, weight_);
    out.add(prefix, bias_);
    out.add(prefix, running_mean_);
    out.add(prefix, running_var_);
    out.add(prefix, count_);
  }
  void set_training(bool on) noexcept { training_ = on; }
  bool training() const noexcept { return training_; }

  /// PyTorch's reset_running_stats(): mean 0, variance 1, count 0.
  void reset_running_stats() noexcept {
    running_mean_.value.setZero();
    running_var_.value.setOnes();
    count_.value = 0;
  }
  /// PyTorch's momentum=None: while on, each training forward folds its
  /// batch statistics into a plain average, running = running + (batch -
  /// running) / num_batches_tracked. After reset_running_stats() this gives
  /// the statistics of the current weights over the batches seen (what
  /// torch.optim.swa_utils.update_bn computes).
  void set_cumulative(bool on) noexcept { cumulative_ = on; }

  Param<T>& weight() noexcept { return weight_; }
  Param<T>& bias() noexcept { return bias_; }
  Param<T>& running_mean() noexcept { return running_mean_; }
  Param<T>& running_var() noexcept { return running_var_; }
  Counter& num_batches_tracked() noexcept { return count_; }

  /// x: C x cols in layout l (zero outside the windows); returns y likewise.
  In<T> forward(In<T> x, const BatchLayout& l, ThreadPool& pool) {
    check_batch<T>(x, c_, l, "BatchNorm1d input");
    l_ = l;
    was_training_ = training_;
    const Index m = Index(l.n) * l.t;
    if (training_) {
      if (m < 2) throw ConfigError("BatchNorm1d in training needs more than one value per channel (PyTorch's rule)");
      window_sums(pool, mean_, [&](int w) { return window(x, l, w).rowwise().sum(); });
      mean_ /= T(m);
      window_sums(pool, var_,
                  [&](int w) { return (window(x, l, w).colwise() - mean_).array().square().matrix().rowwise().sum(); });
      var_ /= T(m);
      inv_std_ = (var_.array() + T(kEps)).rsqrt().matrix();
      const T mo = cumulative_ ? T(1.0 / double(count_.value + 1)) : T(kMomentum);
      const T unbias = T(double(m) / double(m - 1));
      running_mean_.value = (T(1) - mo) * running_mean_.value + mo * mean_;
      running_var_.value = (T(1) - mo) * running_var_.value + mo * unbias * var_;
      ++count_.value;
    } else {
      mean_ = running_mean_.value;
      inv_std_ = (running_var_.value.array() + T(kEps)).rsqrt().matrix();
    }
    auto xhat = xhat_.resize(c_, l.cols());
    auto y = y_.resize(c_, l.cols());
    zero_padding<T>(xhat, l);
    zero_padding<T>(y, l);
    for_windows(pool, [&](int w) {
      auto xh = window(xhat, l, w);
      xh = ((window(x, l, w).colwise() - mean_).array().colwise() * inv_std_.array()).matrix();
      window(y, l, w) = ((xh.array().colwise() * weight_.value.array()).colwise() + bias_.value.array()).matrix();
    });
    return y_.view();
  }

  /// dy: C x cols (zero outside the windows). Adds the weight and bias
  /// gradients; returns dx (zero outside the windows).
  In<T> backward(In<T> dy, ThreadPool& pool) {
    const BatchLayout& l = l_;
    check_batch<T>(dy, c_, l, "BatchNorm1d output gradient");
    const auto xhat = xhat_.view();
    Vec<T>& dbias = dbias_;
    Vec<T>& dweight = dweight_;
    window_sums(pool, dbias, [&](int w) { return window(dy, l, w).rowwise().sum(); });
    window_sums(pool, dweight,
                [&](int w) { return window(dy, l, w).cwiseProduct(window(xhat, l, w)).rowwise().sum(); });
    weight_.grad += dweight;
    bias_.grad += dbias;
    auto dx = dx_.resize(c_, l.cols());
    zero_padding<T>(dx, l);
    if (was_training_) {
      const T m = T(Index(l.n) * l.t);
      Vec<T>& a = scale_;
      a = weight_.value.cwiseProduct(inv_std_) / m;  // weight / (M sqrt(var + eps))
      for_windows(pool, [&](int w) {
        auto d = window(dx, l, w).array();
        d = (m * window(dy, l, w).array()).colwise() - dbias.array();
        d -= window(xhat, l, w).array().colwise() * dweight.array();
        d.colwise() *= a.array();
      });
    } else {
      Vec<T>& s = scale_;
      s = weight_.value.cwiseProduct(inv_std_);
      for_windows(pool, [&](int w) { window(dx, l, w) = (window(dy, l, w).array().colwise() * s.array()).matrix(); });
    }
    return dx_.view();
  }

  /// The batch statistics of the last training forward (biased variance).
  const Vec<T>& batch_mean() const noexcept { return mean_; }
  const Vec<T>& batch_var() const noexcept { return var_; }

 private:
  template <class F>
  void for_windows(ThreadPool& pool, F&& f) {
    pool.parallel_for(0, l_.n, kMinWindows, [&](int, IndexRange r) {
      for (Index w = r.begin; w < r.end; ++w) f(int(w));
    });
  }
  // total = sum over windows of f(w) (a C-vector), one partial per part, summed in part order.
  template <class F>
  void window_sums(ThreadPool& pool, Vec<T>& total, F&& f) {
    const int parts = pool.parts_for(l_.n, kMinWindows);
    if (int(partial_.size()) < parts) partial_.resize(std::size_t(parts));
    pool.run(parts, [&](int p) {
      const IndexRange r = part_of(0, l_.n, parts, p);
      Vec<T>& s = partial_[std::size_t(p)];
      s.setZero(c_);
      for (Index w = r.begin; w < r.end; ++w) s += f(int(w));
    });
    total = partial_[0];
    for (int p = 1; p < parts; ++p) total += partial_[std::size_t(p)];
  }

  int c_;
  Param<T> weight_, bias_, running_mean_, running_var_;
  Counter count_;
  bool training_ = true, was_training_ = true, cumulative_ = false;
  BatchLayout l_;
  Vec<T> mean_, var_, inv_std_, dbias_, dweight_, scale_;
  Buffer<T> xhat_, y_, dx_;
  std::vector<Vec<T>> partial_;
};

}  // namespace midhmi::nn::train
