#pragma once
// ResBlock(c, k) of the model contract:
//   y = relu(bn1(conv1(x)));  y = bn2(conv2(y));  return relu(x + y)
// with Conv1d(c, c, k, padding k//2). Each BatchNorm is folded into its
// convolution at load. The kernel must be odd, so that T is preserved and
// the residual sum is defined (PyTorch would fail on the sum too).
#include <stdexcept>

#include "midhmi/core/error.hpp"
#include "midhmi/nn/batchnorm1d.hpp"
#include "midhmi/nn/conv1d.hpp"

namespace midhmi::nn {

/// The contract's residual block: two Conv1d + BatchNorm (folded at load), ReLU, and the skip connection.
template <class T>
class ResBlock {
 public:
  ResBlock() = default;
  /// ConfigError for an even kernel (the residual sum needs T preserved).
  ResBlock(int channels, int kernel) : c_(channels), conv1_(channels, channels, kernel), conv2_(channels, channels, kernel) {
    if (kernel % 2 == 0) throw ConfigError("ResBlock needs an odd kernel (got " + std::to_string(kernel) + ")");
  }

  int channels() const noexcept { return c_; }  ///< C

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    conv1_.describe(join(prefix, "conv1"), out, why);
    BatchNorm1d<T>(c_).describe(join(prefix, "bn1"), out, why);
    conv2_.describe(join(prefix, "conv2"), out, why);
    BatchNorm1d<T>(c_).describe(join(prefix, "bn2"), out, why);
  }

  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) {
    conv1_.load(join(prefix, "conv1"), src);
    conv2_.load(join(prefix, "conv2"), src);
    BatchNorm1d<T> bn1(c_), bn2(c_);
    bn1.load(join(prefix, "bn1"), src);
    bn2.load(join(prefix, "bn2"), src);
    conv1_.fold_affine(bn1.scale(), bn1.shift());
    conv2_.fold_affine(bn2.scale(), bn2.shift());
  }

  /// Sizes the buffer for windows of up to max_t samples (forward() then allocates nothing).
  void prepare(int max_t) { tmp_.resize(c_, max_t); }

  /// x, y: c x T, T <= the prepared length; y must not alias x.
  void forward(In<T> x, Out<T> y) noexcept {
    const Eigen::Index t = x.cols();
    auto h = tmp_.leftCols(t);
    conv1_.forward(x, h);
    relu_inplace(h);
    conv2_.forward(h, y);
    y.leftCols(t) = (y.leftCols(t) + x).cwiseMax(T(0));
  }

 private:
  int c_ = 0;
  Conv1d<T> conv1_, conv2_;
  Mat<T> tmp_;
};

}  // namespace midhmi::nn
