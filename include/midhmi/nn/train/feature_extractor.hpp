#pragma once
// FE(c, k, blocks) in training form: ResBlocks in sequence
// (names blocks.0 ... blocks.{blocks-1}); backward runs them in reverse.
#include <optional>
#include <vector>

#include "midhmi/nn/train/resblock.hpp"

namespace midhmi::nn::train {

template <class T>
class FeatureExtractor {
 public:
  FeatureExtractor(int channels, int kernel, int blocks) : c_(channels) {
    if (blocks < 1) throw ConfigError("FE needs at least one block (got " + std::to_string(blocks) + ")");
    blocks_.reserve(std::size_t(blocks));
    for (int b = 0; b < blocks; ++b) blocks_.emplace_back(channels, kernel);
  }

  int channels() const noexcept { return c_; }
  std::size_t size() const noexcept { return blocks_.size(); }
  ResBlock<T>& block(std::size_t b) noexcept { return blocks_[b]; }

  void init(Rng& rng) {
    for (auto& b : blocks_) b.init(rng);
  }
  void state(const std::string& prefix, StateDict<T>& out) {
    for (std::size_t b = 0; b < blocks_.size(); ++b) blocks_[b].state(join(prefix, "blocks." + std::to_string(b)), out);
  }
  void set_training(bool on) noexcept {
    for (auto& b : blocks_) b.set_training(on);
  }
  template <class F>
  void for_each_batchnorm(F&& f) {
    for (auto& b : blocks_) b.for_each_batchnorm(f);
  }

  In<T> forward(In<T> x, const BatchLayout& l, ThreadPool& pool) {
    // A Ref cannot be re-pointed, so the running output is re-made in an optional.
    std::optional<In<T>> y(std::in_place, blocks_[0].forward(x, l, pool));
    for (std::size_t b = 1; b < blocks_.size(); ++b) y.emplace(blocks_[b].forward(*y, l, pool));
    return *y;
  }

  In<T> backward(In<T> dy, ThreadPool& pool, bool need_dx = true) {
    if (blocks_.size() == 1) return blocks_[0].backward(dy, pool, need_dx);
    std::optional<In<T>> d(std::in_place, blocks_.back().backward(dy, pool));
    for (std::size_t b = blocks_.size() - 1; b-- > 1;) d.emplace(blocks_[b].backward(*d, pool));
    return blocks_[0].backward(*d, pool, need_dx);
  }

 private:
  int c_;
  std::vector<ResBlock<T>> blocks_;
};

}  // namespace midhmi::nn::train
