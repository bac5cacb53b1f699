#pragma once
// ADF-Net, the gesture network of MI-DHMI, exactly as the model contract
// (prefix `adf`): min-max normalised sEMG s' and the canonical wrist
// quaternion q, fused by data (early), feature (late), both ("dual", the
// paper's model with learned weights) or sEMG alone:
//   fd = att_data(fe_data(cat(s', q)))
//   ff = att_feat(cat(fe_emg(s'), fe_quat(q)))
//   f  = w0 fd + w1 ff (dual) | fd (data) | ff (feature) | att_emg(fe_emg(s')) (emg_only)
//   logits = fc2(relu(fc1(mean over T of f)))
// prepare(max_T) sizes every buffer; forward() is noexcept and allocates nothing.
#include <optional>

#include "midhmi/models/input_normalisation.hpp"
#include "midhmi/models/network_config.hpp"
#include "midhmi/nn/channel_attention.hpp"
#include "midhmi/nn/feature_extractor.hpp"
#include "midhmi/nn/linear.hpp"

namespace midhmi::models {

/// ADF-Net, the gesture network: sEMG and wrist quaternion windows to class logits; forward() allocates nothing.
template <class T = float>
class AdfNet {
 public:
  /// ConfigError naming the key when `config` is invalid; buffers sized for 150-sample windows.
  explicit AdfNet(const AdfConfig& config)
      : c_(config), norm_(config.emg_channels), fc1_(config.fused_channels(), config.hidden),
        fc2_(config.hidden, int(config.classes.size())), z_(config.fused_channels()), h_(config.hidden) {
    c_.validate();
    const int cs = c_.emg_channels, ci = c_.quat_channels, c = cs + ci;
    if (has_data()) {
      fe_data_.emplace(c, c_.kernel, c_.fe_blocks);
      if (c_.attention) att_data_.emplace(c, c_.reduction);
    }
    if (has_feature() || c_.fusion == AdfFusion::emg_only) fe_emg_.emplace(cs, c_.kernel, c_.fe_blocks);
    if (has_feature()) {
      fe_quat_.emplace(ci, c_.kernel, c_.fe_blocks);
      if (c_.attention) att_feat_.emplace(c, c_.reduction);
    }
    if (c_.fusion == AdfFusion::emg_only && c_.attention) att_emg_.emplace(cs, c_.reduction);
    prepare(150);
  }

  const AdfConfig& config() const noexcept { return c_; }  ///< as constructed
  int classes() const noexcept { return int(c_.classes.size()); }  ///< logits per window

  /// Floating-point operations of one window of t samples (a multiply-add
  /// counts 2; convolutions, attention and the head; elementwise work
  /// excluded).
  double flops(int t) const noexcept {
    const double cs = c_.emg_channels, ci = c_.quat_channels, c = cs + ci, k = c_.kernel, b = c_.fe_blocks;
    auto fe = [&](double ch) { return b * 2 * (2 * ch * ch * k * t); };
    auto att = [&](double ch) { return c_.attention ? 2 * 2 * ch * std::max(1.0, std::floor(ch / c_.reduction)) : 0.0; };
    double f = 0;
    if (has_data()) f += fe(c) + att(c);
    if (has_feature()) f += fe(cs) + fe(ci) + att(c);
    if (c_.fusion == AdfFusion::emg_only) f += fe(cs) + att(cs);
    return f + 2 * c_.fused_channels() * c_.hidden + 2 * c_.hidden * double(c_.classes.size());
  }

  /// The tensors this network reads, with their shapes, under `prefix`.
  nn::ParamSpecs describe(const std::string& prefix = "adf") const {
    nn::ParamSpecs s;
    const std::string why = "network '" + prefix + "' config";
    norm_.describe(nn::join(prefix, "norm"), s);
    if (fe_data_) fe_data_->describe(nn::join(prefix, "fe_data"), s, why);
    if (att_data_) att_data_->describe(nn::join(prefix, "att_data"), s, why);
    if (fe_emg_) fe_emg_->describe(nn::join(prefix, "fe_emg"), s, why);
    if (fe_quat_) fe_quat_->describe(nn::join(prefix, "fe_quat"), s, why);
    if (att_feat_) att_feat_->describe(nn::join(prefix, "att_feat"), s, why);
    if (att_emg_) att_emg_->describe(nn::join(prefix, "att_emg"), s, why);
    if (c_.fusion == AdfFusion::dual) s.push_back({nn::join(prefix, "fusion_weight"), {2}, false, false, why});
    fc1_.describe(nn::join(prefix, "fc1"), s, why);
    fc2_.describe(nn::join(prefix, "fc2"), s, why);
    return s;
  }

  /// Reads the tensors under `prefix` (as describe() lists them; check_tensors() has checked them).
  void load(const nn::ParamSource& src, const std::string& prefix = "adf") {
    norm_.load(nn::join(prefix, "norm"), src);
    if (fe_data_) fe_data_->load(nn::join(prefix, "fe_data"), src);
    if (att_data_) att_data_->load(nn::join(prefix, "att_data"), src);
    if (fe_emg_) fe_emg_->load(nn::join(prefix, "fe_emg"), src);
    if (fe_quat_) fe_quat_->load(nn::join(prefix, "fe_quat"), src);
    if (att_feat_) att_feat_->load(nn::join(prefix, "att_feat"), src);
    if (att_emg_) att_emg_->load(nn::join(prefix, "att_emg"), src);
    if (c_.fusion == AdfFusion::dual) {
      const auto w = src.values(nn::join(prefix, "fusion_weight"));
      fusion_w_[0] = T(w[0]);
      fusion_w_[1] = T(w[1]);
    }
    fc1_.load(nn::join(prefix, "fc1"), src);
    fc2_.load(nn::join(prefix, "fc2"), src);
  }

  /// Sizes every buffer for windows of up to max_t samples.
  void prepare(int max_t) {
    const int cs = c_.emg_channels, ci = c_.quat_channels, c = cs + ci;
    max_t_ = max_t;
    cat_.resize(c, max_t);
    fd_.resize(c, max_t);
    ff_.resize(c, max_t);
    if (fe_data_) fe_data_->prepare(max_t);
    if (fe_emg_) fe_emg_->prepare(max_t);
    if (fe_quat_) fe_quat_->prepare(max_t);
  }
  int prepared_length() const noexcept { return max_t_; }  ///< the longest window forward() accepts, samples

  /// emg: raw sEMG, Cs x T (T <= prepared length); quat: wrist quaternion,
  /// 4 x T (any sign); logits: classes().
  void forward(nn::In<T> emg, nn::In<T> quat, nn::VecOut<T> logits) noexcept {
    const Eigen::Index t = emg.cols();
    const int cs = c_.emg_channels;
    // cat_ = [s'; q]: both branches read it.
    norm_.apply(emg, cat_.topRows(cs));
    canonicalise_quaternions<T>(quat.leftCols(t), cat_.bottomRows(4));
    auto s = cat_.topRows(cs).leftCols(t);
    auto q = cat_.bottomRows(4).leftCols(t);
    nn::Out<T> f = pooled_source(t);
    if (has_data()) {
      fe_data_->forward(cat_.leftCols(t), fd_.leftCols(t));
      if (att_data_) att_data_->forward(fd_.leftCols(t));
    }
    if (has_feature()) {
      fe_emg_->forward(s, ff_.topRows(cs).leftCols(t));
      fe_quat_->forward(q, ff_.bottomRows(4).leftCols(t));
      if (att_feat_) att_feat_->forward(ff_.leftCols(t));
    }
    switch (c_.fusion) {
      case AdfFusion::dual:
        fd_.leftCols(t) = fusion_w_[0] * fd_.leftCols(t) + fusion_w_[1] * ff_.leftCols(t);
        break;
      case AdfFusion::emg_only:
        fe_emg_->forward(s, ff_.topRows(cs).leftCols(t));
        if (att_emg_) att_emg_->forward(ff_.topRows(cs).leftCols(t));
        break;
      default:
        break;
    }
    z_.noalias() = f.rowwise().mean();
    fc1_.forward(z_, h_);
    nn::relu_inplace(h_);
    fc2_.forward(h_, logits);
  }

 private:
  bool has_data() const noexcept { return c_.fusion == AdfFusion::dual || c_.fusion == AdfFusion::data; }
  bool has_feature() const noexcept { return c_.fusion == AdfFusion::dual || c_.fusion == AdfFusion::feature; }
  // The buffer that holds f before pooling.
  nn::Out<T> pooled_source(Eigen::Index t) noexcept {
    switch (c_.fusion) {
      case AdfFusion::dual:
      case AdfFusion::data: return fd_.leftCols(t);
      case AdfFusion::feature: return ff_.leftCols(t);
      case AdfFusion::emg_only: return ff_.topRows(c_.emg_channels).leftCols(t);
    }
    return fd_.leftCols(t);
  }

  AdfConfig c_;
  EmgMinMax<T> norm_;
  std::optional<nn::FeatureExtractor<T>> fe_data_, fe_emg_, fe_quat_;
  std::optional<nn::ChannelAttention<T>> att_data_, att_feat_, att_emg_;
  T fusion_w_[2] = {T(0.5), T(0.5)};
  nn::Linear<T> fc1_, fc2_;
  int max_t_ = 0;
  nn::Mat<T> cat_, fd_, ff_;
  nn::Vec<T> z_, h_;
};

}  // namespace midhmi::models
