#pragma once
// Linear (PyTorch): y = W x + b, W [out, in].
#include "midhmi/nn/param.hpp"
#include "midhmi/nn/tensor.hpp"

namespace midhmi::nn {

/// Linear layer (PyTorch): y = W x + b, W out x in.
template <class T>
class Linear {
 public:
  Linear() = default;
  /// Zero weights and bias until load().
  Linear(int in_features, int out_features)
      : in_(in_features), out_(out_features), w_(Mat<T>::Zero(out_features, in_features)), b_(Vec<T>::Zero(out_features)) {}

  int in_features() const noexcept { return in_; }  ///< inputs
  int out_features() const noexcept { return out_; }  ///< outputs

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    out.push_back({join(prefix, "weight"), {out_, in_}, false, false, why});
    out.push_back({join(prefix, "bias"), {out_}, false, false, why});
  }

  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) {
    const auto w = src.values(join(prefix, "weight"));
    const auto b = src.values(join(prefix, "bias"));
    for (int o = 0; o < out_; ++o) {
      for (int i = 0; i < in_; ++i) w_(o, i) = T(w[std::size_t(o) * in_ + i]);
      b_[o] = T(b[o]);
    }
  }

  /// x: in, y: out (must not alias x). Written as y = b; y += W x, which
  /// Eigen evaluates without a temporary.
  void forward(VecIn<T> x, VecOut<T> y) const noexcept {
    y = b_;
    y.noalias() += w_ * x;
  }

  const Mat<T>& weight() const noexcept { return w_; }  ///< out x in
  const Vec<T>& bias() const noexcept { return b_; }  ///< out

 private:
  int in_ = 0, out_ = 0;
  Mat<T> w_;
  Vec<T> b_;
};

}  // namespace midhmi::nn
