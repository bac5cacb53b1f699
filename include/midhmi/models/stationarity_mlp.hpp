#pragma once
// The stationarity MLP of the model contract (prefix `zupt`), a
// StationarityDetector for Soft-ZUPT and the ZUPT-EKF:
//   x = [a(t), w(t), a(t-1), w(t-1), ..., a(t-5), w(t-5)]     36 values, newest first
//   logits = fc4(relu(fc3(relu(fc2(relu(fc1((x - mean) / std)))))))
//   s(t) = argmax(logits)                                     1 = stationary
// a is the hand IMU's specific force (m/s^2), w its angular rate (rad/s),
// both in the hand frame. With fewer than six samples (start-up) the oldest
// available sample stands in for the missing ones.
#include "midhmi/nn/linear.hpp"
#include "midhmi/pose/stationarity_detector.hpp"

namespace midhmi::models {

template <class T = float>
class StationarityMlp final : public StationarityDetector {
 public:
  static constexpr int kInputs = 36, kSamples = 6;

  StationarityMlp()
      : mean_(nn::Vec<T>::Zero(kInputs)), inv_std_(nn::Vec<T>::Ones(kInputs)), fc1_(36, 64), fc2_(64, 128), fc3_(128, 64),
        fc4_(64, 2), x_(kInputs), h1_(64), h2_(128), h3_(64), logits_(2) {}

  nn::ParamSpecs describe(const std::string& prefix = "zupt") const {
    nn::ParamSpecs s;
    s.push_back({nn::join(prefix, "norm.mean"), {kInputs}, false, false, "the contract's 36 inputs"});
    s.push_back({nn::join(prefix, "norm.std"), {kInputs}, false, false, "the contract's 36 inputs"});
    fc1_.describe(nn::join(prefix, "fc1"), s);
    fc2_.describe(nn::join(prefix, "fc2"), s);
    fc3_.describe(nn::join(prefix, "fc3"), s);
    fc4_.describe(nn::join(prefix, "fc4"), s);
    return s;
  }

  void load(const nn::ParamSource& src, const std::string& prefix = "zupt") {
    const auto m = src.values(nn::join(prefix, "norm.mean"));
    const auto sd = src.values(nn::join(prefix, "norm.std"));
    for (int i = 0; i < kInputs; ++i) {
      mean_[i] = T(m[i]);
      inv_std_[i] = T(1.0 / sd[i]);
    }
    fc1_.load(nn::join(prefix, "fc1"), src);
    fc2_.load(nn::join(prefix, "fc2"), src);
    fc3_.load(nn::join(prefix, "fc3"), src);
    fc4_.load(nn::join(prefix, "fc4"), src);
  }

  /// Logits for a 36-value input in the contract's order (raw units).
  const nn::Vec<T>& logits(nn::VecIn<T> x) noexcept {
    x_ = (x - mean_).cwiseProduct(inv_std_);
    fc1_.forward(x_, h1_);
    nn::relu_inplace(h1_);
    fc2_.forward(h1_, h2_);
    nn::relu_inplace(h2_);
    fc3_.forward(h2_, h3_);
    nn::relu_inplace(h3_);
    fc4_.forward(h3_, logits_);
    return logits_;
  }

  // StationarityDetector
  std::size_t window_samples() const noexcept override { return kSamples; }
  std::string_view name() const noexcept override { return "mlp"; }
  bool is_stationary(const ImuHistory& recent) noexcept override {
    nn::Vec<T>& in = input_;
    if (in.size() != kInputs) return false;  // never: sized in the constructor
    for (int k = 0; k < kSamples; ++k) {
      const ImuSample& s = recent.from_back(std::min<std::size_t>(std::size_t(k), recent.size() - 1));
      in.template segment<3>(6 * k) = s.acc.template cast<T>();
      in.template segment<3>(6 * k + 3) = s.gyro.template cast<T>();
    }
    const auto& l = logits(in);
    return l[1] > l[0];
  }

 private:
  nn::Vec<T> mean_, inv_std_;
  nn::Linear<T> fc1_, fc2_, fc3_, fc4_;
  nn::Vec<T> x_, h1_, h2_, h3_, logits_;
  nn::Vec<T> input_ = nn::Vec<T>::Zero(kInputs);
};

}  // namespace midhmi::models
