#pragma once
// MCF-Net in training form (the model contract, prefix `mcf.<gesture>`):
// dual or emg_only, attention on or off, on a batch of S sequences of L
// consecutive windows (N = S L windows, window s L + l = step l of
// sequence s, as PyTorch's reshape of [S, L, C, T]):
//   f   = cat(tatt_emg(fe_emg(s'_w)), tatt_quat(fe_quat(q_w)))    every window at once
//   z_w = mean over T of relu(fuse2(relu(fuse1(f))))
//   h   = lstm(z, state)                                          S sequences of L steps
//   force_w = out(h_w) * norm.force_scale + norm.force_offset     newtons
// The window part runs on the whole batch; only the LSTM is step by step.
// The state a forward starts from may be given (truncated BPTT: the last
// call's final state) and its gradient is returned.
//
// In eval mode the forces are those of models::McfNet stepped through each
// sequence from the same state.
#include <optional>
#include <string>

#include "midhmi/models/network_config.hpp"
#include "midhmi/nn/train/feature_extractor.hpp"
#include "midhmi/train/input_normalisation.hpp"
#include "midhmi/nn/train/linear.hpp"
#include "midhmi/nn/train/lstm.hpp"
#include "midhmi/nn/train/pooling.hpp"
#include "midhmi/nn/train/temporal_attention.hpp"
#include "midhmi/train/layers.hpp"

namespace midhmi::train {

using nn::train::ChannelConcat;
using nn::train::Conv1d;
using nn::train::FeatureExtractor;
using nn::train::Linear;
using nn::train::Lstm;
using nn::train::MeanOverTime;
using nn::train::Relu;
using nn::train::TemporalAttention;

template <class T = float>
class McfNetTrain {
 public:
  using Fusion = models::McfFusion;

  McfNetTrain(const models::McfConfig& config, std::uint64_t seed)
      : c_(validated(config)), norm_(config.emg_channels), force_scale_("force_scale", {1}, false),
        force_offset_("force_offset", {1}, false), fe_emg_(config.emg_channels, config.kernel, config.fe_blocks),
        fuse1_(config.fused_channels(), config.fused_channels(), config.kernel),
        fuse2_(config.fused_channels(), config.fused_channels(), config.kernel),
        lstm_(config.fused_channels(), config.lstm_hidden), out_(config.lstm_hidden, 1) {
    if (dual()) fe_quat_.emplace(c_.quat_channels, c_.kernel, c_.fe_blocks);
    if (c_.attention) {
      tatt_emg_.emplace(c_.temporal_kernel);
      if (dual()) tatt_quat_.emplace(c_.temporal_kernel);
    }
    init(seed);
    params_ = state_dict("").parameters();
  }
  McfNetTrain(const McfNetTrain&) = delete;
  McfNetTrain& operator=(const McfNetTrain&) = delete;

  const models::McfConfig& config() const noexcept { return c_; }
  std::string prefix() const { return "mcf." + c_.gesture; }
  int padding() const noexcept { return std::max(c_.kernel, c_.attention ? c_.temporal_kernel : 1) / 2; }
  BatchLayout layout(int windows, int samples) const { return BatchLayout::make(windows, samples, padding()); }

  /// Redraws every parameter from `seed`; resets the buffers (range [0, 1],
  /// force scale 1 and offset 0, BatchNorm statistics).
  void init(std::uint64_t seed) {
    Rng rng(Rng(seed).fork());
    norm_.emg_min().value.setZero();
    norm_.emg_max().value.setOnes();
    force_scale_.value.setOnes();
    force_offset_.value.setZero();
    fe_emg_.init(rng);
    if (fe_quat_) fe_quat_->init(rng);
    if (tatt_emg_) tatt_emg_->init(rng);
    if (tatt_quat_) tatt_quat_->init(rng);
    fuse1_.init(rng);
    fuse2_.init(rng);
    lstm_.init(rng);
    out_.init(rng);
  }

  void set_training(bool on) noexcept {
    training_ = on;
    fe_emg_.set_training(on && !frozen_);
    if (fe_quat_) fe_quat_->set_training(on && !frozen_);
  }
  /// Frozen feature extraction (the feature extractors and their temporal
  /// attention), as AdfNetTrain's: eval mode, no gradient, the tensors keep
  /// their bytes; the fusion convolutions, the LSTM and the output learn.
  void set_features_frozen(bool on) noexcept {
    frozen_ = on;
    set_training(training_);
  }
  bool features_frozen() const noexcept { return frozen_; }
  static bool is_feature_tensor(const std::string& name) {
    for (const char* part : {"fe_emg.", "fe_quat.", "tatt_emg.", "tatt_quat."})
      if (name.rfind(part, 0) == 0 || name.find(std::string(".") + part) != std::string::npos) return true;
    return false;
  }
  /// Every BatchNorm1d, in state_dict order.
  template <class F>
  void for_each_batchnorm(F&& f) {
    fe_emg_.for_each_batchnorm(f);
    if (fe_quat_) fe_quat_->for_each_batchnorm(f);
  }
  bool training() const noexcept { return training_; }
  void set_thread_pool(ThreadPool& pool) noexcept { pool_ = &pool; }
  void set_emg_range(VecIn<T> lo, VecIn<T> hi) { norm_.set_range(lo, hi); }
  /// force = out(h) * scale + offset (newtons).
  void set_force_scaling(T scale, T offset) noexcept {
    force_scale_.value[0] = scale;
    force_offset_.value[0] = offset;
  }

  StateDict<T> state_dict(const std::string& prefix) {
    StateDict<T> s;
    norm_.state(join(prefix, "norm"), s);
    s.add(join(prefix, "norm"), force_scale_);
    s.add(join(prefix, "norm"), force_offset_);
    fe_emg_.state(join(prefix, "fe_emg"), s);
    if (fe_quat_) fe_quat_->state(join(prefix, "fe_quat"), s);
    if (tatt_emg_) tatt_emg_->state(join(prefix, "tatt_emg"), s);
    if (tatt_quat_) tatt_quat_->state(join(prefix, "tatt_quat"), s);
    fuse1_.state(join(prefix, "fuse1"), s);
    fuse2_.state(join(prefix, "fuse2"), s);
    lstm_.state(join(prefix, "lstm"), s);
    out_.state(join(prefix, "out"), s);
    return s;
  }
  StateDict<T> state_dict() { return state_dict(prefix()); }
  /// What the file must hold: the inference class's describe(), from the same names.
  ParamSpecs describe(const std::string& prefix) { return state_dict(prefix).specs("network '" + prefix + "' config"); }
  void zero_grad() noexcept {
    for (auto* p : params_) p->grad.setZero();
  }
  void load(const ParamSource& src, const std::string& prefix) { state_dict(prefix).load(src); }

  /// emg: raw sEMG, Cs x l.cols(); quat: 4 x l.cols() (0 x 0 for
  /// emg_only); layout l holds sequences * L windows, sequence-major.
  /// h0, c0: the initial state, H x sequences, or 0 x 0 for zeros. Returns
  /// the forces, 1 x N (column s L + l).
  In<T> forward(In<T> emg, In<T> quat, const BatchLayout& l, int sequences, In<T> h0, In<T> c0) {
    if (l.pad < padding() || l.right_gap() < padding())
      throw ConfigError("McfNetTrain: the batch layout needs " + std::to_string(padding()) +
                        " padding columns per side");
    if (sequences < 1 || l.n % sequences != 0)
      throw ConfigError("McfNetTrain: " + std::to_string(l.n) + " windows are not " + std::to_string(sequences) +
                        " equal sequences");
    ThreadPool& p = *pool_;
    const int cs = c_.emg_channels;
    sequences_ = sequences;
    auto in = in_.resize(dual() ? cs + 4 : cs, l.cols());
    norm_.apply(emg, l, in.topRows(cs));
    if (dual()) canonicalise_quaternions<T>(quat, l, in.bottomRows(4));
    std::optional<In<T>> f(std::in_place, fe_emg_.forward(in_.view().topRows(cs), l, p));
    if (tatt_emg_) f.emplace(tatt_emg_->forward(*f, l, p));
    if (dual()) {
      std::optional<In<T>> g(std::in_place, fe_quat_->forward(in_.view().bottomRows(4), l, p));
      if (tatt_quat_) g.emplace(tatt_quat_->forward(*g, l, p));
      f.emplace(cat_.forward(*f, *g));
    }
    const auto r1 = relu1_.forward(fuse1_.forward(*f, l, p), p);
    const auto r2 = relu2_.forward(fuse2_.forward(r1, l, p), p);
    const auto z = mean_.forward(r2, l);
    const auto y = out_.forward(lstm_.forward(z, sequences, h0, c0, p), p);
    auto force = force_.resize(1, l.n);
    force = (y.array() * force_scale_.value[0] + force_offset_.value[0]).matrix();
    return force_.view();
  }
  In<T> forward(In<T> emg, In<T> quat, const BatchLayout& l, int sequences) {
    return forward(emg, quat, l, sequences, Mat<T>(), Mat<T>());
  }
  /// The final state of the last forward, H x sequences (the next chunk's initial state).
  In<T> h_n() const { return lstm_.h_n(); }
  In<T> c_n() const { return lstm_.c_n(); }

  /// dforce: d loss / d force, 1 x N; dh_n, dc_n: the final state's
  /// gradient or 0 x 0. Adds every parameter's gradient; dh0(), dc0() then
  /// hold the initial state's.
  void backward(In<T> dforce, In<T> dh_n, In<T> dc_n) {
    ThreadPool& p = *pool_;
    auto dy = dy_.resize(1, dforce.cols());
    dy = dforce * force_scale_.value[0];
    const auto dz = lstm_.backward(out_.backward(dy_.view(), p), dh_n, dc_n, p);
    const auto df = fuse1_.backward(relu1_.backward(fuse2_.backward(relu2_.backward(mean_.backward(dz), p), p), p), p, !frozen_);
    if (frozen_) return;
    if (!dual()) {
      fe_emg_.backward(tatt_emg_ ? tatt_emg_->backward(df, p) : df, p, false);
      return;
    }
    const auto de = cat_.grad_a(df), dq = cat_.grad_b(df);
    fe_emg_.backward(tatt_emg_ ? tatt_emg_->backward(de, p) : de, p, false);
    fe_quat_->backward(tatt_quat_ ? tatt_quat_->backward(dq, p) : dq, p, false);
  }
  void backward(In<T> dforce) { backward(dforce, Mat<T>(), Mat<T>()); }
  In<T> dh0() const { return lstm_.dh0(); }
  In<T> dc0() const { return lstm_.dc0(); }

 private:
  static const models::McfConfig& validated(const models::McfConfig& c) {
    c.validate();
    return c;
  }
  bool dual() const noexcept { return c_.fusion == Fusion::dual; }

  models::McfConfig c_;
  ThreadPool* pool_ = &serial_pool();
  bool training_ = true, frozen_ = false;
  EmgMinMax<T> norm_;
  Param<T> force_scale_, force_offset_;
  FeatureExtractor<T> fe_emg_;
  std::optional<FeatureExtractor<T>> fe_quat_;
  std::optional<TemporalAttention<T>> tatt_emg_, tatt_quat_;
  ChannelConcat<T> cat_;
  Conv1d<T> fuse1_, fuse2_;
  Relu<T> relu1_, relu2_;
  MeanOverTime<T> mean_;
  Lstm<T> lstm_;
  Linear<T> out_;
  int sequences_ = 0;
  Buffer<T> in_, force_, dy_;
  std::vector<Param<T>*> params_;
};

}  // namespace midhmi::train
