#pragma once
// TemporalAttention(kt) in training form (name conv; Conv1d(1, 1, kt,
// padding kt//2), odd kt):
//   d = mean over C of f (1 x cols);  a = sigmoid(conv(d));  y = f * a + f
// backward:
//   da = sum over C of dy * f;  dd = conv'(sigmoid'(da));  df = dy (a + 1) + dd / C
// d inherits f's zero padding, so the 1-channel convolution runs on the
// batch layout like any other; a is re-zeroed outside the windows.
#include "midhmi/nn/train/activations.hpp"
#include "midhmi/nn/train/conv1d.hpp"

namespace midhmi::nn::train {

template <class T>
class TemporalAttention {
 public:
  explicit TemporalAttention(int kernel) : conv_(1, 1, kernel) {
    if (kernel % 2 == 0)
      throw ConfigError("TemporalAttention needs an odd kernel (got " + std::to_string(kernel) + ")");
  }

  int padding() const noexcept { return conv_.padding(); }
  void init(Rng& rng) { conv_.init(rng); }
  void state(const std::string& prefix, StateDict<T>& out) { conv_.state(join(prefix, "conv"), out); }

  /// f: C x cols in layout l (kept for backward); returns y likewise.
  In<T> forward(In<T> f, const BatchLayout& l, ThreadPool& pool) {
    l_ = l;
    f_.set(f);
    auto d = d_.resize(1, l.cols());
    d = f.colwise().mean();
    const auto a = sig_.forward(conv_.forward(d_.view(), l, pool), l);
    auto y = y_.resize(f.rows(), l.cols());
    pool.parallel_for(0, l.cols(), kMinElementwisePart, [&](int, IndexRange r) {
      y.middleCols(r.begin, r.size()) =
          (f.middleCols(r.begin, r.size()).array().rowwise() * (a.middleCols(r.begin, r.size()).array() + T(1)).row(0))
              .matrix();
    });
    return y_.view();
  }

  In<T> backward(In<T> dy, ThreadPool& pool) {
    const auto f = f_.get();
    const auto a = sig_.output();
    auto da = da_.resize(1, l_.cols());
    da = dy.cwiseProduct(f).colwise().sum();
    const auto dd = conv_.backward(sig_.backward(da_.view()), pool);
    auto df = df_.resize(f.rows(), l_.cols());
    const T inv_c = T(1) / T(f.rows());
    pool.parallel_for(0, l_.cols(), kMinElementwisePart, [&](int, IndexRange r) {
      const Index b = r.begin, n = r.size();
      df.middleCols(b, n) =
          ((dy.middleCols(b, n).array().rowwise() * (a.middleCols(b, n).array() + T(1)).row(0)).rowwise() +
           dd.middleCols(b, n).array().row(0) * inv_c)
              .matrix();
    });
    return df_.view();
  }

  /// The attention weights a (1 x cols, zero outside the windows) of the last forward.
  In<T> weights() const { return sig_.output(); }

 private:
  Conv1d<T> conv_;
  Sigmoid<T> sig_;
  BatchLayout l_;
  Saved<T> f_;
  Buffer<T> d_, y_, da_, df_;
};

}  // namespace midhmi::nn::train
