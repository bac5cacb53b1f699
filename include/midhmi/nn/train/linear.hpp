#pragma once
// Linear in training form (PyTorch: y = W x + b, W [out, in]) on a batch
// of column vectors (in x N):
//   dx = W^T dy,  dW += dy x^T,  db += sum over columns of dy.
// The weight is used in place: PyTorch's row-major [out, in] is a
// row-major Eigen map, no copy.
#include <vector>

#include "midhmi/nn/train/batch.hpp"
#include "midhmi/nn/train/init.hpp"
#include "midhmi/core/thread_pool.hpp"

namespace midhmi::nn::train {

template <class T>
class Linear {
 public:
  static constexpr Index kMinPart = 256;
  using RowMajor = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  Linear(int in_features, int out_features)
      : in_(in_features), out_(out_features), weight_("weight", {out_features, in_features}, true),
        bias_("bias", {out_features}, true) {
    if (in_features < 1 || out_features < 1) throw ConfigError("Linear needs positive sizes");
  }

  int in_features() const noexcept { return in_; }
  int out_features() const noexcept { return out_; }
  Param<T>& weight() noexcept { return weight_; }
  Param<T>& bias() noexcept { return bias_; }

  void init(Rng& rng) {
    const double b = default_bound(in_);
    fill_uniform(weight_, b, rng);
    fill_uniform(bias_, b, rng);
  }
  void state(const std::string& prefix, StateDict<T>& out) {
    out.add(prefix, weight_);
    out.add(prefix, bias_);
  }

  /// x: in x N; returns out x N. x is kept for backward().
  In<T> forward(In<T> x, ThreadPool& pool) {
    if (x.rows() != in_)
      throw ConfigError("Linear: expected " + std::to_string(in_) + " input rows, got " + std::to_string(x.rows()));
    x_.set(x);
    auto y = y_.resize(out_, x.cols());
    const auto w = W();
    pool.parallel_for(0, x.cols(), kMinPart, [&](int, IndexRange r) {
      auto ys = y.middleCols(r.begin, r.size());
      ys.colwise() = bias_.value;
      ys.noalias() += w * x.middleCols(r.begin, r.size());
    });
    return y_.view();
  }

  /// dy: out x N. Adds the weight and bias gradients; returns dx (in x N),
  /// or an empty matrix when need_dx is false.
  In<T> backward(In<T> dy, ThreadPool& pool, bool need_dx = true) {
    const auto x = x_.get();
    if (dy.rows() != out_ || dy.cols() != x.cols()) throw ConfigError("Linear: output gradient of the wrong size");
    const int parts = pool.parts_for(x.cols(), kMinPart);
    if (int(gw_.size()) < parts) {
      gw_.resize(std::size_t(parts));
      gb_.resize(std::size_t(parts));
    }
    pool.run(parts, [&](int p) {
      const IndexRange r = part_of(0, x.cols(), parts, p);
      gw_[std::size_t(p)].noalias() = dy.middleCols(r.begin, r.size()) * x.middleCols(r.begin, r.size()).transpose();
      gb_[std::size_t(p)] = dy.middleCols(r.begin, r.size()).rowwise().sum();
    });
    for (int p = 1; p < parts; ++p) {
      gw_[0] += gw_[std::size_t(p)];
      gb_[0] += gb_[std::size_t(p)];
    }
    Eigen::Map<RowMajor>(weight_.grad.data(), out_, in_) += gw_[0];
    bias_.grad += gb_[0];
    if (!need_dx) return dx_.resize(in_, 0);
    auto dx = dx_.resize(in_, x.cols());
    const auto w = W();
    pool.parallel_for(0, x.cols(), kMinPart, [&](int, IndexRange r) {
      dx.middleCols(r.begin, r.size()).noalias() = w.transpose() * dy.middleCols(r.begin, r.size());
    });
    return dx_.view();
  }

 private:
  Eigen::Map<const RowMajor> W() const noexcept { return Eigen::Map<const RowMajor>(weight_.value.data(), out_, in_); }

  int in_, out_;
  Param<T> weight_, bias_;
  Saved<T> x_;
  Buffer<T> y_, dx_;
  std::vector<Mat<T>> gw_;
  std::vector<Vec<T>> gb_;
};

}  // namespace midhmi::nn::train
