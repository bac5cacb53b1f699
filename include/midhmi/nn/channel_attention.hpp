#pragma once
// ChannelAttention(c, r) of the model contract (names enc, dec;
// h = max(1, c // r)):
//   z = mean over T of f;  a = sigmoid(dec(relu(enc(z))));  f * a[:, :, None]
#include <algorithm>

#include "midhmi/nn/linear.hpp"

namespace midhmi::nn {

/// Channel attention (squeeze and excitation): channels reweighted by a gate computed from their means over time.
template <class T>
class ChannelAttention {
 public:
  ChannelAttention() = default;
  /// Hidden width max(1, channels / reduction), as PyTorch's integer division gives.
  ChannelAttention(int channels, int reduction)
      : c_(channels), enc_(channels, std::max(1, channels / reduction)), dec_(std::max(1, channels / reduction), channels),
        z_(channels), h_(std::max(1, channels / reduction)), a_(channels) {}

  int channels() const noexcept { return c_; }  ///< C
  int hidden() const noexcept { return enc_.out_features(); }  ///< max(1, C / reduction)

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    enc_.describe(join(prefix, "enc"), out, why);
    dec_.describe(join(prefix, "dec"), out, why);
  }
  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) {
    enc_.load(join(prefix, "enc"), src);
    dec_.load(join(prefix, "dec"), src);
  }

  /// In place on f (c x T).
  void forward(Out<T> f) noexcept {
    z_.noalias() = f.rowwise().mean();
    enc_.forward(z_, h_);
    relu_inplace(h_);
    dec_.forward(h_, a_);
    sigmoid_inplace(a_.array());
    f.array().colwise() *= a_.array();  // coefficient-wise: no temporary
  }

  /// The gate a of the last forward(), one per channel (for inspection).
  const Vec<T>& last_weights() const noexcept { return a_; }

 private:
  int c_ = 0;
  Linear<T> enc_, dec_;
  Vec<T> z_, h_, a_;
};

}  // namespace midhmi::nn
