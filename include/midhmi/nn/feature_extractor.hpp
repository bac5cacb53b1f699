#pragma once
// FE(c, k, blocks) of the model contract: ResBlocks in sequence
// (names blocks.0 ... blocks.{blocks-1}); preserves C x T.
#include <vector>

#include "midhmi/nn/resblock.hpp"

namespace midhmi::nn {

/// The contract's feature extractor: `blocks` ResBlocks in sequence; preserves C x T.
template <class T>
class FeatureExtractor {
 public:
  FeatureExtractor() = default;
  /// ConfigError for fewer than one block or an even kernel.
  FeatureExtractor(int channels, int kernel, int blocks) : c_(channels) {
    if (blocks < 1) throw ConfigError("FE needs at least one block (got " + std::to_string(blocks) + ")");
    for (int b = 0; b < blocks; ++b) blocks_.emplace_back(channels, kernel);
  }

  int channels() const noexcept { return c_; }  ///< C

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    for (std::size_t b = 0; b < blocks_.size(); ++b) blocks_[b].describe(join(prefix, "blocks." + std::to_string(b)), out, why);
  }

  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) {
    for (std::size_t b = 0; b < blocks_.size(); ++b) blocks_[b].load(join(prefix, "blocks." + std::to_string(b)), src);
  }

  /// Sizes the buffers for windows of up to max_t samples (forward() then allocates nothing).
  void prepare(int max_t) {
    for (auto& b : blocks_) b.prepare(max_t);
    ping_.resize(c_, max_t);
  }

  /// x, y: c x T; y must not alias x.
  void forward(In<T> x, Out<T> y) noexcept {
    const Eigen::Index t = x.cols();
    // Alternate between y and the internal buffer so that the last block writes y.
    const std::size_t n = blocks_.size();
    for (std::size_t b = 0; b < n; ++b) {
      const bool to_y = (n - 1 - b) % 2 == 0;
      if (b == 0) {
        if (to_y) blocks_[b].forward(x, y.leftCols(t));
        else blocks_[b].forward(x, ping_.leftCols(t));
      } else if (to_y) {
        blocks_[b].forward(ping_.leftCols(t), y.leftCols(t));
      } else {
        blocks_[b].forward(y.leftCols(t), ping_.leftCols(t));
      }
    }
  }

 private:
  int c_ = 0;
  std::vector<ResBlock<T>> blocks_;
  Mat<T> ping_;
};

}  // namespace midhmi::nn
