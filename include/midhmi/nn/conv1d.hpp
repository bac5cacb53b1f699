#pragma once
// Conv1d with PyTorch's semantics: cross-correlation, weight [out, in, k],
// zero padding k//2 on both sides, stride 1, so the output has
// T + 2 (k//2) - k + 1 samples (T for odd k, T + 1 for even k).
//
//   y[o, t] = b[o] + sum_j sum_i W[o, i, j] x[i, t + j - k//2]
//
// Computed as k matrix products y += W_j x_shifted(j), one per tap, on
// views of the input: no im2col copy, and every product is small enough
// for Eigen to pack on the stack (no heap allocation in forward()).
#include <vector>

#include "midhmi/nn/param.hpp"
#include "midhmi/nn/tensor.hpp"

namespace midhmi::nn {

/// Conv1d with PyTorch's semantics (zero padding k/2, stride 1), as k small matrix products.
template <class T>
class Conv1d {
 public:
  Conv1d() = default;
  /// Zero weights and bias until load() or set_weight().
  Conv1d(int in_channels, int out_channels, int kernel)
      : in_(in_channels), out_(out_channels), k_(kernel), taps_(kernel, Mat<T>::Zero(out_channels, in_channels)),
        bias_(Vec<T>::Zero(out_channels)) {}

  int in_channels() const noexcept { return in_; }  ///< input channels
  int out_channels() const noexcept { return out_; }  ///< output channels
  int kernel() const noexcept { return k_; }  ///< taps, samples
  int padding() const noexcept { return k_ / 2; }  ///< zero samples added on each side: kernel() / 2
  /// Output samples for t input samples (t for an odd kernel).
  int output_length(int t) const noexcept { return t + 2 * padding() - k_ + 1; }

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    out.push_back({join(prefix, "weight"), {out_, in_, k_}, false, false, why});
    out.push_back({join(prefix, "bias"), {out_}, false, false, why});
  }

  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) {
    set_weight(src.values(join(prefix, "weight")));
    const auto b = src.values(join(prefix, "bias"));
    for (int o = 0; o < out_; ++o) bias_[o] = T(b[o]);
  }

  /// Weights in PyTorch order [out, in, k].
  void set_weight(const std::vector<double>& w) {
    for (int o = 0; o < out_; ++o)
      for (int i = 0; i < in_; ++i)
        for (int j = 0; j < k_; ++j) taps_[j](o, i) = T(w[(std::size_t(o) * in_ + i) * k_ + j]);
  }
  void set_bias(const Vec<T>& b) { bias_ = b; }  ///< one per output channel

  /// Folds a following BatchNorm (y' = y * scale + shift per channel) into
  /// the weights, so that inference pays nothing for it.
  void fold_affine(const Vec<T>& scale, const Vec<T>& shift) {
    for (auto& w : taps_) w = scale.asDiagonal() * w;
    bias_ = bias_.cwiseProduct(scale) + shift;
  }

  /// x: in x T, y: out x output_length(T). noexcept and allocation-free.
  void forward(In<T> x, Out<T> y) const noexcept {
    const int t_in = int(x.cols());
    const int t_out = output_length(t_in);
    y.leftCols(t_out).colwise() = bias_;
    const int p = padding();
    for (int j = 0; j < k_; ++j) {
      // Output t reads input t + j - p; keep the overlap inside [0, t_in).
      const int shift = j - p;
      const int first = std::max(0, -shift);
      const int last = std::min(t_out, t_in - shift);  // exclusive
      if (last <= first) continue;
      y.middleCols(first, last - first).noalias() += taps_[j] * x.middleCols(first + shift, last - first);
    }
  }

  const Mat<T>& tap(int j) const noexcept { return taps_[j]; }  ///< the weights of tap j, out x in
  const Vec<T>& bias() const noexcept { return bias_; }  ///< one per output channel

 private:
  int in_ = 0, out_ = 0, k_ = 1;
  std::vector<Mat<T>> taps_;  // taps_[j](o, i) = W[o, i, j]
  Vec<T> bias_;
};

}  // namespace midhmi::nn
