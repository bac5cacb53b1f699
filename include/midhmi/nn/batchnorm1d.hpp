#pragma once
// BatchNorm1d at inference (PyTorch, eps 1e-5): running statistics only,
//   y = (x - running_mean) / sqrt(running_var + eps) * weight + bias,
// i.e. y = x * scale + shift per channel. Where it follows a Conv1d the
// networks fold it into the convolution at load (Conv1d::fold_affine).
#include <cmath>

#include "midhmi/nn/param.hpp"
#include "midhmi/nn/tensor.hpp"

namespace midhmi::nn {

/// BatchNorm1d at inference (PyTorch): running statistics folded into a per-channel scale and shift.
template <class T>
class BatchNorm1d {
 public:
  static constexpr double kEps = 1e-5;  ///< PyTorch's default epsilon

  BatchNorm1d() = default;
  /// Identity (scale 1, shift 0) until load().
  explicit BatchNorm1d(int channels) : c_(channels), scale_(Vec<T>::Ones(channels)), shift_(Vec<T>::Zero(channels)) {}

  int channels() const noexcept { return c_; }  ///< C

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    for (const char* n : {"weight", "bias", "running_mean", "running_var"})
      out.push_back({join(prefix, n), {c_}, false, false, why});
    out.push_back({join(prefix, "num_batches_tracked"), {}, true, true, why});  // accepted and ignored
  }

  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) {
    const auto w = src.values(join(prefix, "weight"));
    const auto b = src.values(join(prefix, "bias"));
    const auto m = src.values(join(prefix, "running_mean"));
    const auto v = src.values(join(prefix, "running_var"));
    for (int i = 0; i < c_; ++i) {
      // Folded in double, then rounded once.
      const double s = w[i] / std::sqrt(v[i] + kEps);
      scale_[i] = T(s);
      shift_[i] = T(b[i] - m[i] * s);
    }
  }

  const Vec<T>& scale() const noexcept { return scale_; }  ///< per channel: weight / sqrt(running_var + eps)
  const Vec<T>& shift() const noexcept { return shift_; }  ///< per channel: bias - running_mean * scale()

  /// x, y: C x T (may alias).
  void forward(In<T> x, Out<T> y) const noexcept {
    y.leftCols(x.cols()).array() = (x.array().colwise() * scale_.array()).colwise() + shift_.array();
  }

 private:
  int c_ = 0;
  Vec<T> scale_, shift_;
};

}  // namespace midhmi::nn
