#pragma once
// TemporalAttention(kt) of the model contract (name conv;
// Conv1d(1, 1, kt, padding kt//2)):
//   d = mean over C of f (1 x T);  a = sigmoid(conv(d));  f * a + f
// kt must be odd so that a has T samples.
#include "midhmi/core/error.hpp"
#include "midhmi/nn/conv1d.hpp"

namespace midhmi::nn {

/// Temporal attention: samples reweighted by a gate convolved from the channel mean, f * a + f.
template <class T>
class TemporalAttention {
 public:
  TemporalAttention() = default;
  /// ConfigError for an even kernel (the gate must have T samples).
  explicit TemporalAttention(int kernel) : conv_(1, 1, kernel) {
    if (kernel % 2 == 0) throw ConfigError("TemporalAttention needs an odd kernel (got " + std::to_string(kernel) + ")");
  }

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    conv_.describe(join(prefix, "conv"), out, why);
  }
  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) { conv_.load(join(prefix, "conv"), src); }

  /// Sizes the buffers for windows of up to max_t samples (forward() then allocates nothing).
  void prepare(int max_t) {
    d_.resize(1, max_t);
    a_.resize(1, max_t);
  }

  /// In place on f (C x T).
  void forward(Out<T> f) noexcept {
    const Eigen::Index t = f.cols();
    d_.leftCols(t).noalias() = f.colwise().mean();
    conv_.forward(d_.leftCols(t), a_.leftCols(t));
    sigmoid_inplace(a_.leftCols(t).array());
    for (Eigen::Index i = 0; i < t; ++i) f.col(i) *= a_(0, i) + T(1);  // f * a + f
  }

 private:
  Conv1d<T> conv_;
  Mat<T> d_, a_;
};

}  // namespace midhmi::nn
