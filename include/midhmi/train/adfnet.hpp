#pragma once
// ADF-Net in training form (the model contract, prefix `adf`): every
// fusion (dual, data, feature, emg_only), attention on or off, the dual
// fusion_weight trainable, dropout before fc2.
//   fd = att_data(fe_data(cat(s', q)))
//   ff = att_feat(cat(fe_emg(s'), fe_quat(q)))
//   f  = w0 fd + w1 ff (dual) | fd (data) | ff (feature) | att_emg(fe_emg(s')) (emg_only)
//   logits = fc2(dropout(relu(fc1(mean over T of f))))
// The mean is linear, so dual mixes the pooled features, z = w0 mean(fd) +
// w1 mean(ff): the same value without materialising f, and
// d loss / d w_i = sum(dz * mean(f_i)).
//
// In eval mode (set_training(false)) the logits are those of models::AdfNet
// loaded with this network's state (StateSource(state_dict())).
#include <optional>
#include <string>

#include "midhmi/models/network_config.hpp"
#include "midhmi/nn/train/channel_attention.hpp"
#include "midhmi/nn/train/dropout.hpp"
#include "midhmi/nn/train/feature_extractor.hpp"
#include "midhmi/train/input_normalisation.hpp"
#include "midhmi/train/layers.hpp"

namespace midhmi::train {

using nn::train::ChannelAttention;
using nn::train::ChannelConcat;
using nn::train::Dropout;
using nn::train::FeatureExtractor;
using nn::train::Linear;
using nn::train::MeanOverTime;
using nn::train::Relu;

template <class T = float>
class AdfNetTrain {
 public:
  using Fusion = models::AdfFusion;

  /// Parameters drawn from `seed` like PyTorch's default initialisation;
  /// `dropout` is the probability before fc2 (0: none).
  AdfNetTrain(const models::AdfConfig& config, std::uint64_t seed, double dropout = 0.0)
      : c_(validated(config)), norm_(config.emg_channels), fusion_weight_("fusion_weight", {2}, true),
        fc1_(config.fused_channels(), config.hidden), fc2_(config.hidden, int(config.classes.size())), drop_(dropout) {
    const int cs = c_.emg_channels, c = cs + c_.quat_channels;
    if (has_data()) {
      fe_data_.emplace(c, c_.kernel, c_.fe_blocks);
      if (c_.attention) att_data_.emplace(c, c_.reduction);
    }
    if (has_feature() || c_.fusion == Fusion::emg_only) fe_emg_.emplace(cs, c_.kernel, c_.fe_blocks);
    if (has_feature()) {
      fe_quat_.emplace(c_.quat_channels, c_.kernel, c_.fe_blocks);
      if (c_.attention) att_feat_.emplace(c, c_.reduction);
    }
    if (c_.fusion == Fusion::emg_only && c_.attention) att_emg_.emplace(cs, c_.reduction);
    init(seed);
    params_ = state_dict("").parameters();
  }
  AdfNetTrain(const AdfNetTrain&) = delete;
  AdfNetTrain& operator=(const AdfNetTrain&) = delete;

  const models::AdfConfig& config() const noexcept { return c_; }
  int classes() const noexcept { return int(c_.classes.size()); }
  /// Zero columns the batch layout needs on each side of a window.
  int padding() const noexcept { return c_.kernel / 2; }
  BatchLayout layout(int windows, int samples) const { return BatchLayout::make(windows, samples, padding()); }

  /// Redraws every parameter from `seed` and resets the buffers
  /// (normalisation range [0, 1], BatchNorm statistics, fusion_weight [0.5, 0.5]).
  void init(std::uint64_t seed) {
    Rng master(seed);
    Rng rng(master.fork());
    drop_.reseed(master.fork());
    norm_.emg_min().value.setZero();
    norm_.emg_max().value.setOnes();
    fusion_weight_.value.setConstant(T(0.5));
    for (auto* fe : {&fe_data_, &fe_emg_, &fe_quat_})
      if (*fe) (*fe)->init(rng);
    for (auto* att : {&att_data_, &att_feat_, &att_emg_})
      if (*att) (*att)->init(rng);
    fc1_.init(rng);
    fc2_.init(rng);
  }

  void set_training(bool on) noexcept {
    training_ = on;
    for (auto* fe : {&fe_data_, &fe_emg_, &fe_quat_})
      if (*fe) (*fe)->set_training(on && !frozen_);
    drop_.set_training(on);
  }
  /// Frozen feature extraction (the feature extractors and their channel
  /// attention): it runs in eval mode (BatchNorm on its running
  /// statistics, which stay), and no gradient reaches it, so its tensors
  /// keep their bytes while the head (fusion_weight, fc1, fc2) learns: the
  /// adaptation of a trained network to a new user from little data.
  void set_features_frozen(bool on) noexcept {
    frozen_ = on;
    set_training(training_);
  }
  bool features_frozen() const noexcept { return frozen_; }
  /// Whether a state_dict name (under any prefix) is part of the feature
  /// extraction rather than the head.
  static bool is_feature_tensor(const std::string& name) {
    for (const char* part : {"fe_data.", "fe_emg.", "fe_quat.", "att_data.", "att_feat.", "att_emg."})
      if (name.rfind(part, 0) == 0 || name.find(std::string(".") + part) != std::string::npos) return true;
    return false;
  }
  /// Every BatchNorm1d, in state_dict order.
  template <class F>
  void for_each_batchnorm(F&& f) {
    for (auto* fe : {&fe_data_, &fe_emg_, &fe_quat_})
      if (*fe) (*fe)->for_each_batchnorm(f);
  }
  bool training() const noexcept { return training_; }
  /// The pool forward() and backward() use (the caller keeps it alive); serial by default.
  void set_thread_pool(ThreadPool& pool) noexcept { pool_ = &pool; }
  void set_emg_range(VecIn<T> lo, VecIn<T> hi) { norm_.set_range(lo, hi); }
  /// Restarts the dropout masks' stream.
  void set_dropout_seed(std::uint64_t seed) noexcept { drop_.reseed(seed); }

  /// Every tensor under its state_dict name (PyTorch's order: fusion_weight,
  /// norm, fe_data, att_data, fe_emg, fe_quat, att_feat, att_emg, fc1, fc2).
  StateDict<T> state_dict(const std::string& prefix = "adf") {
    StateDict<T> s;
    if (c_.fusion == Fusion::dual) s.add(prefix, fusion_weight_);
    norm_.state(join(prefix, "norm"), s);
    if (fe_data_) fe_data_->state(join(prefix, "fe_data"), s);
    if (att_data_) att_data_->state(join(prefix, "att_data"), s);
    if (fe_emg_) fe_emg_->state(join(prefix, "fe_emg"), s);
    if (fe_quat_) fe_quat_->state(join(prefix, "fe_quat"), s);
    if (att_feat_) att_feat_->state(join(prefix, "att_feat"), s);
    if (att_emg_) att_emg_->state(join(prefix, "att_emg"), s);
    fc1_.state(join(prefix, "fc1"), s);
    fc2_.state(join(prefix, "fc2"), s);
    return s;
  }
  /// What the file must hold: the inference class's describe(), from the same names.
  ParamSpecs describe(const std::string& prefix = "adf") {
    return state_dict(prefix).specs("network '" + prefix + "' config");
  }
  void zero_grad() noexcept {
    for (auto* p : params_) p->grad.setZero();
  }
  /// Reads every tensor from `src` (a model file, a fixture, another network's StateSource).
  void load(const ParamSource& src, const std::string& prefix = "adf") { state_dict(prefix).load(src); }

  /// emg: raw sEMG, Cs x l.cols(); quat: wrist quaternions, 4 x l.cols()
  /// (any sign; not read by emg_only, which takes a 0 x 0 matrix); both in
  /// layout l (make it with layout()). Returns the logits, classes x N.
  /// The inputs need not stay alive after the call.
  In<T> forward(In<T> emg, In<T> quat, const BatchLayout& l) {
    if (l.pad < padding() || l.right_gap() < padding())
      throw ConfigError("AdfNetTrain: the batch layout needs " + std::to_string(padding()) +
                        " padding columns per side");
    ThreadPool& p = *pool_;
    const int cs = c_.emg_channels;
    const bool quat_used = c_.fusion != Fusion::emg_only;
    l_ = l;
    auto in = in_.resize(quat_used ? cs + 4 : cs, l.cols());
    norm_.apply(emg, l, in.topRows(cs));
    if (quat_used) canonicalise_quaternions<T>(quat, l, in.bottomRows(4));
    const auto s = in_.view().topRows(cs);
    std::optional<In<T>> zd, zf;
    if (has_data()) {
      std::optional<In<T>> fd(std::in_place, fe_data_->forward(in_.view(), l, p));
      if (att_data_) fd.emplace(att_data_->forward(*fd, l, p));
      zd.emplace(mean_d_.forward(*fd, l));
    }
    if (has_feature()) {
      const auto e = fe_emg_->forward(s, l, p);
      const auto q = fe_quat_->forward(in_.view().bottomRows(4), l, p);
      std::optional<In<T>> ff(std::in_place, cat_.forward(e, q));
      if (att_feat_) ff.emplace(att_feat_->forward(*ff, l, p));
      zf.emplace(mean_f_.forward(*ff, l));
    }
    if (c_.fusion == Fusion::emg_only) {
      std::optional<In<T>> e(std::in_place, fe_emg_->forward(s, l, p));
      if (att_emg_) e.emplace(att_emg_->forward(*e, l, p));
      zf.emplace(mean_f_.forward(*e, l));
    }
    auto z = z_.resize(c_.fused_channels(), l.n);
    if (c_.fusion == Fusion::dual)
      z = fusion_weight_.value[0] * *zd + fusion_weight_.value[1] * *zf;
    else
      z = zd ? *zd : *zf;
    const auto h = relu_.forward(fc1_.forward(z_.view(), p), p);
    return fc2_.forward(drop_.forward(h), p);
  }

  /// dlogits: d loss / d logits, classes x N, for the last forward. Adds
  /// every parameter's gradient (zero_grad() first to start afresh).
  void backward(In<T> dlogits) {
    ThreadPool& p = *pool_;
    const int cs = c_.emg_channels;
    const auto dz = fc1_.backward(relu_.backward(drop_.backward(fc2_.backward(dlogits, p)), p), p);
    auto dzd = dzd_.resize(dz.rows(), dz.cols());
    auto dzf = dzf_.resize(dz.rows(), dz.cols());
    if (c_.fusion == Fusion::dual) {
      fusion_weight_.grad[0] += dz.cwiseProduct(mean_d_out()).sum();
      fusion_weight_.grad[1] += dz.cwiseProduct(mean_f_out()).sum();
      dzd = fusion_weight_.value[0] * dz;
      dzf = fusion_weight_.value[1] * dz;
    } else {
      dzd = dz;
      dzf = dz;
    }
    if (frozen_) return;
    if (has_data()) {
      std::optional<In<T>> d(std::in_place, mean_d_.backward(dzd_.view()));
      if (att_data_) d.emplace(att_data_->backward(*d, p));
      fe_data_->backward(*d, p, false);
    }
    if (has_feature()) {
      std::optional<In<T>> d(std::in_place, mean_f_.backward(dzf_.view()));
      if (att_feat_) d.emplace(att_feat_->backward(*d, p));
      fe_emg_->backward(d->topRows(cs), p, false);
      fe_quat_->backward(d->bottomRows(4), p, false);
    }
    if (c_.fusion == Fusion::emg_only) {
      std::optional<In<T>> d(std::in_place, mean_f_.backward(dzf_.view()));
      if (att_emg_) d.emplace(att_emg_->backward(*d, p));
      fe_emg_->backward(*d, p, false);
    }
  }

  Param<T>& fusion_weight() noexcept { return fusion_weight_; }

 private:
  static const models::AdfConfig& validated(const models::AdfConfig& c) {
    c.validate();
    return c;
  }
  bool has_data() const noexcept { return c_.fusion == Fusion::dual || c_.fusion == Fusion::data; }
  bool has_feature() const noexcept { return c_.fusion == Fusion::dual || c_.fusion == Fusion::feature; }
  In<T> mean_d_out() const { return mean_d_.output(); }
  In<T> mean_f_out() const { return mean_f_.output(); }

  models::AdfConfig c_;
  ThreadPool* pool_ = &serial_pool();
  bool training_ = true, frozen_ = false;
  EmgMinMax<T> norm_;
  std::optional<FeatureExtractor<T>> fe_data_, fe_emg_, fe_quat_;
  std::optional<ChannelAttention<T>> att_data_, att_feat_, att_emg_;
  Param<T> fusion_weight_;
  Linear<T> fc1_, fc2_;
  Relu<T> relu_;
  Dropout<T> drop_;
  MeanOverTime<T> mean_d_, mean_f_;
  ChannelConcat<T> cat_;
  BatchLayout l_;
  Buffer<T> in_, z_, dzd_, dzf_;
  std::vector<Param<T>*> params_;
};

}  // namespace midhmi::train
