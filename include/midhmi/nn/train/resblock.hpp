#pragma once
// ResBlock(c, k) in training form (names conv1, bn1, conv2, bn2; odd k):
//   h = relu(bn1(conv1(x)));  u = bn2(conv2(h));  y = relu(x + u)
// backward:
//   ds = dy [y > 0];  dh = conv2'(bn2'(ds)) [h > 0];  dx = conv1'(bn1'(dh)) + ds
// BatchNorm stays unfolded: in training its statistics change every batch.
#include "midhmi/nn/train/activations.hpp"
#include "midhmi/nn/train/batchnorm1d.hpp"
#include "midhmi/nn/train/conv1d.hpp"

namespace midhmi::nn::train {

template <class T>
class ResBlock {
 public:
  ResBlock(int channels, int kernel)
      : c_(channels), conv1_(channels, channels, kernel), bn1_(channels), conv2_(channels, channels, kernel),
        bn2_(channels) {
    if (kernel % 2 == 0) throw ConfigError("ResBlock needs an odd kernel (got " + std::to_string(kernel) + ")");
  }

  int channels() const noexcept { return c_; }
  int padding() const noexcept { return conv1_.padding(); }

  void init(Rng& rng) {
    conv1_.init(rng);
    bn1_.init();
    conv2_.init(rng);
    bn2_.init();
  }
  void state(const std::string& prefix, StateDict<T>& out) {
    conv1_.state(join(prefix, "conv1"), out);
    bn1_.state(join(prefix, "bn1"), out);
    conv2_.state(join(prefix, "conv2"), out);
    bn2_.state(join(prefix, "bn2"), out);
  }
  void set_training(bool on) noexcept {
    bn1_.set_training(on);
    bn2_.set_training(on);
  }
  template <class F>
  void for_each_batchnorm(F&& f) {
    f(bn1_);
    f(bn2_);
  }

  /// x: C x cols in layout l (kept for backward); returns y likewise.
  In<T> forward(In<T> x, const BatchLayout& l, ThreadPool& pool) {
    const auto h = relu_.forward(bn1_.forward(conv1_.forward(x, l, pool), l, pool), pool);
    const auto u = bn2_.forward(conv2_.forward(h, l, pool), l, pool);
    auto y = y_.resize(c_, l.cols());
    pool.parallel_for(0, l.cols(), kMinElementwisePart, [&](int, IndexRange r) {
      y.middleCols(r.begin, r.size()) =
          (x.middleCols(r.begin, r.size()) + u.middleCols(r.begin, r.size())).cwiseMax(T(0));
    });
    return y_.view();
  }

  /// Adds the parameter gradients; returns dx, or an empty matrix when
  /// need_dx is false.
  In<T> backward(In<T> dy, ThreadPool& pool, bool need_dx = true) {
    const auto y = y_.view();
    auto ds = ds_.resize(dy.rows(), dy.cols());
    pool.parallel_for(0, dy.cols(), kMinElementwisePart, [&](int, IndexRange r) {
      ds.middleCols(r.begin, r.size()) =
          (y.middleCols(r.begin, r.size()).array() > T(0)).select(dy.middleCols(r.begin, r.size()), T(0));
    });
    const auto dh = relu_.backward(conv2_.backward(bn2_.backward(ds_.view(), pool), pool), pool);
    const auto dconv1 = bn1_.backward(dh, pool);
    if (!need_dx) {
      conv1_.backward(dconv1, pool, false);
      return dx_.resize(c_, 0);
    }
    const auto d = conv1_.backward(dconv1, pool);
    auto dx = dx_.resize(c_, d.cols());
    pool.parallel_for(0, d.cols(), kMinElementwisePart, [&](int, IndexRange r) {
      dx.middleCols(r.begin, r.size()) = d.middleCols(r.begin, r.size()) + ds.middleCols(r.begin, r.size());
    });
    return dx_.view();
  }

  Conv1d<T>& conv1() noexcept { return conv1_; }
  Conv1d<T>& conv2() noexcept { return conv2_; }
  BatchNorm1d<T>& bn1() noexcept { return bn1_; }
  BatchNorm1d<T>& bn2() noexcept { return bn2_; }

 private:
  int c_;
  Conv1d<T> conv1_;
  BatchNorm1d<T> bn1_;
  Relu<T> relu_;
  Conv1d<T> conv2_;
  BatchNorm1d<T> bn2_;
  Buffer<T> y_, ds_, dx_;
};

}  // namespace midhmi::nn::train
