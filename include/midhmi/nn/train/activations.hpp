#pragma once
// ReLU and sigmoid in training form, on any matrix (a batch matrix or a
// C x N block of vectors). Each keeps its output, which is all its
// gradient needs:
//   relu:    dx = dy where y > 0, else 0     (PyTorch's subgradient 0 at 0)
//   sigmoid: dx = dy y (1 - y)
// relu(0) = 0 keeps the batch padding zero; sigmoid(0) = 1/2 does not, so
// its batch form takes the layout and re-zeroes the padding.
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/core/thread_pool.hpp"

namespace midhmi::nn::train {

/// Columns per thread below which elementwise work is not split.
inline constexpr Index kMinElementwisePart = 1024;

template <class T>
class Relu {
 public:
  In<T> forward(In<T> x, ThreadPool& pool) {
    auto y = y_.resize(x.rows(), x.cols());
    pool.parallel_for(0, x.cols(), kMinElementwisePart, [&](int, IndexRange r) {
      y.middleCols(r.begin, r.size()) = x.middleCols(r.begin, r.size()).cwiseMax(T(0));
    });
    return y_.view();
  }
  In<T> backward(In<T> dy, ThreadPool& pool) {
    const auto y = y_.view();
    auto dx = dx_.resize(dy.rows(), dy.cols());
    pool.parallel_for(0, dy.cols(), kMinElementwisePart, [&](int, IndexRange r) {
      dx.middleCols(r.begin, r.size()) =
          (y.middleCols(r.begin, r.size()).array() > T(0)).select(dy.middleCols(r.begin, r.size()), T(0));
    });
    return dx_.view();
  }
  In<T> output() const { return y_.view(); }

 private:
  Buffer<T> y_, dx_;
};

template <class T>
class Sigmoid {
 public:
  /// On C x N vectors (no padding).
  In<T> forward(In<T> x) {
    auto y = y_.resize(x.rows(), x.cols());
    y = (T(1) / (T(1) + (-x.array()).exp())).matrix();
    return y_.view();
  }
  /// On a batch matrix: the padding stays zero.
  In<T> forward(In<T> x, const BatchLayout& l) {
    forward(x);
    zero_padding<T>(y_.view(), l);
    return y_.view();
  }
  /// dy must be zero where the output was re-zeroed (the batch invariant).
  In<T> backward(In<T> dy) {
    const auto y = y_.view();
    auto dx = dx_.resize(dy.rows(), dy.cols());
    dx = (dy.array() * y.array() * (T(1) - y.array())).matrix();
    return dx_.view();
  }
  In<T> output() const { return y_.view(); }

 private:
  Buffer<T> y_, dx_;
};

}  // namespace midhmi::nn::train
