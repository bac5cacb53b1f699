#pragma once
// ChannelAttention(c, r) in training form (names enc, dec; h = max(1, c // r)):
//   z = mean over T of f (C x N);  a = sigmoid(dec(relu(enc(z))));  y = f * a (per window)
// backward:
//   da[:, n] = sum over window n of dy * f;  dz = enc'(relu'(dec'(sigmoid'(da))))
//   df = dy * a + dz / T                      (the second term through the mean)
#include <algorithm>

#include "midhmi/nn/train/activations.hpp"
#include "midhmi/nn/train/linear.hpp"
#include "midhmi/nn/train/pooling.hpp"

namespace midhmi::nn::train {

template <class T>
class ChannelAttention {
 public:
  ChannelAttention(int channels, int reduction)
      : c_(channels), enc_(channels, std::max(1, channels / reduction)),
        dec_(std::max(1, channels / reduction), channels) {}

  int channels() const noexcept { return c_; }
  int hidden() const noexcept { return enc_.out_features(); }

  void init(Rng& rng) {
    enc_.init(rng);
    dec_.init(rng);
  }
  void state(const std::string& prefix, StateDict<T>& out) {
    enc_.state(join(prefix, "enc"), out);
    dec_.state(join(prefix, "dec"), out);
  }

  /// f: C x cols in layout l (kept for backward); returns y likewise.
  In<T> forward(In<T> f, const BatchLayout& l, ThreadPool& pool) {
    l_ = l;
    f_.set(f);
    const auto z = mean_.forward(f, l);
    const auto a = sig_.forward(dec_.forward(relu_.forward(enc_.forward(z, pool), pool), pool));
    auto y = y_.resize(c_, l.cols());
    zero_padding<T>(y, l);
    pool.parallel_for(0, l.n, 1, [&](int, IndexRange r) {
      for (Index w = r.begin; w < r.end; ++w)
        window(y, l, int(w)) = (window(f, l, int(w)).array().colwise() * a.col(w).array()).matrix();
    });
    return y_.view();
  }

  In<T> backward(In<T> dy, ThreadPool& pool) {
    const BatchLayout& l = l_;
    const auto f = f_.get();
    const auto a = sig_.output();
    auto da = da_.resize(c_, l.n);
    for (int w = 0; w < l.n; ++w) da.col(w) = window(dy, l, w).cwiseProduct(window(f, l, w)).rowwise().sum();
    const auto dz = enc_.backward(relu_.backward(dec_.backward(sig_.backward(da_.view()), pool), pool), pool);
    auto df = df_.resize(c_, l.cols());
    zero_padding<T>(df, l);
    pool.parallel_for(0, l.n, 1, [&](int, IndexRange r) {
      for (Index w = r.begin; w < r.end; ++w)
        window(df, l, int(w)) =
            ((window(dy, l, int(w)).array().colwise() * a.col(w).array()).colwise() + dz.col(w).array() / T(l.t))
                .matrix();
    });
    return df_.view();
  }

  /// The attention weights a (C x N) of the last forward.
  In<T> weights() const { return sig_.output(); }

 private:
  int c_;
  Linear<T> enc_, dec_;
  MeanOverTime<T> mean_;
  Relu<T> relu_;
  Sigmoid<T> sig_;
  BatchLayout l_;
  Saved<T> f_;
  Buffer<T> y_, da_, df_;
};

}  // namespace midhmi::nn::train
