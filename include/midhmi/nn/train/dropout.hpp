#pragma once
// Inverted dropout (PyTorch's nn.Dropout): in training each value is kept
// with probability 1 - p and scaled by 1 / (1 - p), so that eval mode is
// the identity. The masks come from a seeded stream, drawn on the calling
// thread in column order: the same seed and the same sequence of calls give
// the same masks at every thread count.
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/core/random.hpp"

namespace midhmi::nn::train {

template <class T>
class Dropout {
 public:
  explicit Dropout(double p = 0.0, std::uint64_t seed = 0) : p_(p), rng_(seed) {
    if (!(p >= 0.0 && p <= 1.0))
      throw ConfigError("dropout probability must be in [0, 1] (got " + std::to_string(p) + ")");
  }

  double probability() const noexcept { return p_; }
  void set_training(bool on) noexcept { training_ = on; }
  bool training() const noexcept { return training_; }
  /// Restarts the mask stream (a gradient check replays the same masks).
  void reseed(std::uint64_t seed) noexcept { rng_ = Rng(seed); }

  In<T> forward(In<T> x) {
    active_ = training_ && p_ > 0.0;
    auto y = y_.resize(x.rows(), x.cols());
    if (!active_) {
      y = x;
      return y_.view();
    }
    auto mask = mask_.resize(x.rows(), x.cols());
    const T scale = p_ < 1.0 ? T(1.0 / (1.0 - p_)) : T(0);  // p = 1 drops everything, as PyTorch
    for (Index c = 0; c < x.cols(); ++c)
      for (Index r = 0; r < x.rows(); ++r) mask(r, c) = rng_.uniform() >= p_ ? scale : T(0);
    y = x.cwiseProduct(mask);
    return y_.view();
  }
  In<T> backward(In<T> dy) {
    auto dx = dx_.resize(dy.rows(), dy.cols());
    if (active_)
      dx = dy.cwiseProduct(mask_.view());
    else
      dx = dy;
    return dx_.view();
  }

 private:
  double p_;
  Rng rng_;
  bool training_ = true, active_ = false;
  Buffer<T> y_, dx_, mask_;
};

}  // namespace midhmi::nn::train
