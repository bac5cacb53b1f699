#pragma once
// Conv1d in training form, PyTorch's semantics (cross-correlation, weight
// [out, in, k], zero padding k//2, stride 1; T + 1 samples out for an even
// k), on the batch layout (batch.hpp):
//
//   forward   Y[:, c]  = b + sum_j W_j X[:, c + j - k//2]
//   backward  dX[:, c] = sum_j W_j^T dY[:, c - j + k//2]
//             dW_j    += sum_c dY[:, c] X[:, c + j - k//2]^T,   db += sum_c dY[:, c]
//
// Each line is k large matrix products over the whole batch span, cut into
// column ranges for the threads; the gap columns between windows are
// computed too (they are few) and re-zeroed. dY is zero outside the output
// windows (the batch invariant), so the sums over the span are the sums
// over the windows.
#include <vector>

#include "midhmi/nn/train/batch.hpp"
#include "midhmi/nn/train/init.hpp"
#include "midhmi/core/thread_pool.hpp"

namespace midhmi::nn::train {

template <class T>
class Conv1d {
 public:
  /// Columns per thread below which a product is not split.
  static constexpr Index kMinPart = 256;

  Conv1d(int in_channels, int out_channels, int kernel)
      : in_(in_channels), out_(out_channels), k_(kernel), weight_("weight", {out_channels, in_channels, kernel}, true),
        bias_("bias", {out_channels}, true), taps_(std::size_t(kernel)) {
    if (in_channels < 1 || out_channels < 1 || kernel < 1) throw ConfigError("Conv1d needs positive sizes");
  }

  int in_channels() const noexcept { return in_; }
  int out_channels() const noexcept { return out_; }
  int kernel() const noexcept { return k_; }
  int padding() const noexcept { return k_ / 2; }
  int output_length(int t) const noexcept { return t + 2 * padding() - k_ + 1; }
  BatchLayout output_layout(const BatchLayout& l) const noexcept { return l.with_length(output_length(l.t)); }

  Param<T>& weight() noexcept { return weight_; }
  Param<T>& bias() noexcept { return bias_; }

  void init(Rng& rng) {
    const double b = default_bound(std::int64_t(in_) * k_);
    fill_uniform(weight_, b, rng);
    fill_uniform(bias_, b, rng);
  }
  void state(const std::string& prefix, StateDict<T>& out) {
    out.add(prefix, weight_);
    out.add(prefix, bias_);
  }

  /// x: in x l.cols() in layout l, zero outside the windows, with at least
  /// k//2 zero columns on both sides of every window. Returns out x
  /// l.cols() in output_layout(l). x is kept for backward().
  In<T> forward(In<T> x, const BatchLayout& l, ThreadPool& pool) {
    check_batch<T>(x, in_, l, "Conv1d input");
    if (l.pad < padding() || l.right_gap() < padding())
      throw ConfigError("Conv1d with kernel " + std::to_string(k_) + " needs " + std::to_string(padding()) +
                        " padding columns per window side, the layout has " +
                        std::to_string(std::min(l.pad, l.right_gap())));
    in_layout_ = l;
    x_.set(x);
    load_taps();
    const BatchLayout lo = output_layout(l);
    auto y = y_.resize(out_, l.cols());
    const int p = padding();
    pool.parallel_for(lo.span_begin(), lo.span_end(), kMinPart, [&](int, IndexRange r) {
      auto ys = y.middleCols(r.begin, r.size());
      ys.colwise() = bias_.value;
      for (int j = 0; j < k_; ++j) ys.noalias() += taps_[std::size_t(j)] * x.middleCols(r.begin + j - p, r.size());
    });
    zero_padding<T>(y, lo);
    return y_.view();
  }

  /// dy: out x cols in the output layout, zero outside its windows. Adds
  /// the weight and bias gradients; returns dx (zero outside the windows),
  /// or an empty matrix when need_dx is false (the first layer of a network).
  In<T> backward(In<T> dy, ThreadPool& pool, bool need_dx = true) {
    const BatchLayout& l = in_layout_;
    const BatchLayout lo = output_layout(l);
    check_batch<T>(dy, out_, lo, "Conv1d output gradient");
    const auto x = x_.get();
    const int p = padding();

    // Weight and bias gradients: one partial sum per part, summed in part order.
    const int parts = pool.parts_for(lo.span_end() - lo.span_begin(), kMinPart);
    if (int(gw_.size()) < parts) {
      gw_.resize(std::size_t(parts));
      gb_.resize(std::size_t(parts));
    }
    pool.run(parts, [&](int part) {
      const IndexRange r = part_of(lo.span_begin(), lo.span_end(), parts, part);
      Mat<T>& gw = gw_[std::size_t(part)];
      gw.resize(out_, Index(in_) * k_);
      const auto dys = dy.middleCols(r.begin, r.size());
      for (int j = 0; j < k_; ++j)
        gw.middleCols(Index(j) * in_, in_).noalias() = dys * x.middleCols(r.begin + j - p, r.size()).transpose();
      gb_[std::size_t(part)] = dys.rowwise().sum();
    });
    for (int part = 1; part < parts; ++part) {
      gw_[0] += gw_[std::size_t(part)];
      gb_[0] += gb_[std::size_t(part)];
    }
    for (int o = 0; o < out_; ++o)
      for (int i = 0; i < in_; ++i)
        for (int j = 0; j < k_; ++j) weight_.grad[(Index(o) * in_ + i) * k_ + j] += gw_[0](o, Index(j) * in_ + i);
    bias_.grad += gb_[0];

    if (!need_dx) return dx_.resize(in_, 0);
    auto dx = dx_.resize(in_, l.cols());
    pool.parallel_for(l.span_begin(), l.span_end(), kMinPart, [&](int, IndexRange r) {
      auto dxs = dx.middleCols(r.begin, r.size());
      dxs.noalias() = taps_[0].transpose() * dy.middleCols(r.begin + p, r.size());
      for (int j = 1; j < k_; ++j)
        dxs.noalias() += taps_[std::size_t(j)].transpose() * dy.middleCols(r.begin - j + p, r.size());
    });
    zero_padding<T>(dx, l);
    return dx_.view();
  }

 private:
  // taps_[j](o, i) = W[o, i, j], from the parameter (which the optimiser changes between steps).
  void load_taps() {
    for (int j = 0; j < k_; ++j) {
      Mat<T>& w = taps_[std::size_t(j)];
      w.resize(out_, in_);
      for (int o = 0; o < out_; ++o)
        for (int i = 0; i < in_; ++i) w(o, i) = weight_.value[(Index(o) * in_ + i) * k_ + j];
    }
  }

  int in_, out_, k_;
  Param<T> weight_, bias_;
  std::vector<Mat<T>> taps_;
  BatchLayout in_layout_;
  Saved<T> x_;
  Buffer<T> y_, dx_;
  std::vector<Mat<T>> gw_;
  std::vector<Vec<T>> gb_;
};

}  // namespace midhmi::nn::train
