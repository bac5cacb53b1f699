#pragma once
// The stationarity MLP in training form (the model contract, prefix `zupt`):
//   logits = fc4(relu(fc3(relu(fc2(relu(fc1((x - mean) / std)))))))   36-64-128-64-2
// on a batch of N inputs, 36 x N (one per column, the contract's order,
// raw units), with the standardisation buffers norm.mean and norm.std.
#include "midhmi/nn/train/activations.hpp"
#include "midhmi/nn/train/linear.hpp"
#include "midhmi/train/layers.hpp"

namespace midhmi::train {

using nn::train::Linear;
using nn::train::Relu;

template <class T = float>
class StationarityMlpTrain {
 public:
  static constexpr int kInputs = 36;

  explicit StationarityMlpTrain(std::uint64_t seed)
      : mean_("mean", {kInputs}, false), std_("std", {kInputs}, false), fc1_(kInputs, 64), fc2_(64, 128), fc3_(128, 64),
        fc4_(64, 2) {
    init(seed);
    params_ = state_dict("").parameters();
  }
  StationarityMlpTrain(const StationarityMlpTrain&) = delete;
  StationarityMlpTrain& operator=(const StationarityMlpTrain&) = delete;

  /// Redraws the parameters from `seed`; resets the standardisation to mean 0, std 1.
  void init(std::uint64_t seed) {
    Rng rng(Rng(seed).fork());
    mean_.value.setZero();
    std_.value.setOnes();
    for (Linear<T>* fc : {&fc1_, &fc2_, &fc3_, &fc4_}) fc->init(rng);
  }
  void set_thread_pool(ThreadPool& pool) noexcept { pool_ = &pool; }
  void set_standardisation(VecIn<T> mean, VecIn<T> std) {
    if (mean.size() != kInputs || std.size() != kInputs)
      throw ConfigError("stationarity MLP: mean and std need 36 values");
    mean_.value = mean;
    std_.value = std;
  }

  StateDict<T> state_dict(const std::string& prefix = "zupt") {
    StateDict<T> s;
    s.add(join(prefix, "norm"), mean_);
    s.add(join(prefix, "norm"), std_);
    fc1_.state(join(prefix, "fc1"), s);
    fc2_.state(join(prefix, "fc2"), s);
    fc3_.state(join(prefix, "fc3"), s);
    fc4_.state(join(prefix, "fc4"), s);
    return s;
  }
  /// What the file must hold: the inference class's describe(), from the same names.
  ParamSpecs describe(const std::string& prefix = "zupt") {
    return state_dict(prefix).specs("network '" + prefix + "' config");
  }
  void zero_grad() noexcept {
    for (auto* p : params_) p->grad.setZero();
  }
  void load(const ParamSource& src, const std::string& prefix = "zupt") { state_dict(prefix).load(src); }

  /// x: 36 x N raw inputs; returns the logits, 2 x N.
  In<T> forward(In<T> x) {
    if (x.rows() != kInputs) throw ConfigError("stationarity MLP: inputs must have 36 rows");
    ThreadPool& p = *pool_;
    auto xs = x_.resize(kInputs, x.cols());
    xs = ((x.colwise() - mean_.value).array().colwise() / std_.value.array()).matrix();
    const auto h1 = relu1_.forward(fc1_.forward(x_.view(), p), p);
    const auto h2 = relu2_.forward(fc2_.forward(h1, p), p);
    const auto h3 = relu3_.forward(fc3_.forward(h2, p), p);
    return fc4_.forward(h3, p);
  }
  /// dlogits: 2 x N. Adds every parameter's gradient.
  void backward(In<T> dlogits) {
    ThreadPool& p = *pool_;
    const auto d3 = fc3_.backward(relu3_.backward(fc4_.backward(dlogits, p), p), p);
    const auto d2 = fc2_.backward(relu2_.backward(d3, p), p);
    fc1_.backward(relu1_.backward(d2, p), p, false);
  }

 private:
  ThreadPool* pool_ = &serial_pool();
  Param<T> mean_, std_;
  Linear<T> fc1_, fc2_, fc3_, fc4_;
  Relu<T> relu1_, relu2_, relu3_;
  Buffer<T> x_;
  std::vector<Param<T>*> params_;
};

}  // namespace midhmi::train
