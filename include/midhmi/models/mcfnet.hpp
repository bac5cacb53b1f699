#pragma once
// MCF-Net, the grasp-force network of MI-DHMI, one per grasp gesture,
// exactly as the model contract (prefix `mcf.<gesture>`):
//   f   = cat(tatt_emg(fe_emg(s'_w)), tatt_quat(fe_quat(q_w)))     per window w
//   z_w = mean over T of relu(fuse2(relu(fuse1(f))))
//   h_w = lstm(z_w, state)                                          state carries across windows
//   force_w = out(h_w) * norm.force_scale + norm.force_offset       newtons
// emg_only drops the quaternion branch; attention=false drops tatt_*.
// The LSTM state is explicit: reset() at a gesture transition, get/set for
// sequences.
#include <optional>

#include "midhmi/models/input_normalisation.hpp"
#include "midhmi/models/network_config.hpp"
#include "midhmi/nn/conv1d.hpp"
#include "midhmi/nn/feature_extractor.hpp"
#include "midhmi/nn/linear.hpp"
#include "midhmi/nn/lstm.hpp"
#include "midhmi/nn/temporal_attention.hpp"

namespace midhmi::models {

/// MCF-Net, the grasp-force network of one gesture: windows to newtons, with an LSTM state across windows.
template <class T = float>
class McfNet {
 public:
  /// ConfigError naming the key when `config` is invalid; buffers sized for 150-sample windows.
  explicit McfNet(const McfConfig& config)
      : c_(config), norm_(config.emg_channels), fe_emg_(config.emg_channels, config.kernel, config.fe_blocks),
        fuse1_(config.fused_channels(), config.fused_channels(), config.kernel),
        fuse2_(config.fused_channels(), config.fused_channels(), config.kernel),
        lstm_(config.fused_channels(), config.lstm_hidden), out_(config.lstm_hidden, 1), z_(config.fused_channels()),
        y_(1) {
    c_.validate();
    if (c_.fusion == McfFusion::dual) fe_quat_.emplace(c_.quat_channels, c_.kernel, c_.fe_blocks);
    if (c_.attention) {
      tatt_emg_.emplace(c_.temporal_kernel);
      if (c_.fusion == McfFusion::dual) tatt_quat_.emplace(c_.temporal_kernel);
    }
    prepare(150);
  }

  const McfConfig& config() const noexcept { return c_; }  ///< as constructed

  /// Floating-point operations of one window step of t samples (as AdfNet::flops).
  double flops(int t) const noexcept {
    const double cs = c_.emg_channels, ci = c_.quat_channels, c = c_.fused_channels(), k = c_.kernel, b = c_.fe_blocks;
    const double h = c_.lstm_hidden;
    double f = b * 2 * (2 * cs * cs * k * t);
    if (c_.fusion == McfFusion::dual) f += b * 2 * (2 * ci * ci * k * t);
    if (c_.attention) f += (c_.fusion == McfFusion::dual ? 2 : 1) * 2.0 * c_.temporal_kernel * t;
    f += 2 * (2 * c * c * k * t);   // fuse1, fuse2
    f += 2 * 4 * h * (c + h) + 2 * h;  // lstm, out
    return f;
  }

  /// The tensors this network reads, with their shapes, under `prefix` ("mcf.<gesture>").
  nn::ParamSpecs describe(const std::string& prefix) const {
    nn::ParamSpecs s;
    const std::string why = "network '" + prefix + "' config";
    norm_.describe(nn::join(prefix, "norm"), s);
    s.push_back({nn::join(prefix, "norm.force_scale"), {1}, false, false, why});
    s.push_back({nn::join(prefix, "norm.force_offset"), {1}, false, false, why});
    fe_emg_.describe(nn::join(prefix, "fe_emg"), s, why);
    if (fe_quat_) fe_quat_->describe(nn::join(prefix, "fe_quat"), s, why);
    if (tatt_emg_) tatt_emg_->describe(nn::join(prefix, "tatt_emg"), s, why);
    if (tatt_quat_) tatt_quat_->describe(nn::join(prefix, "tatt_quat"), s, why);
    fuse1_.describe(nn::join(prefix, "fuse1"), s, why);
    fuse2_.describe(nn::join(prefix, "fuse2"), s, why);
    lstm_.describe(nn::join(prefix, "lstm"), s, why);
    out_.describe(nn::join(prefix, "out"), s, why);
    return s;
  }

  /// Reads the tensors under `prefix` (as describe() lists them; check_tensors() has checked them).
  void load(const nn::ParamSource& src, const std::string& prefix) {
    norm_.load(nn::join(prefix, "norm"), src);
    force_scale_ = T(src.values(nn::join(prefix, "norm.force_scale"))[0]);
    force_offset_ = T(src.values(nn::join(prefix, "norm.force_offset"))[0]);
    fe_emg_.load(nn::join(prefix, "fe_emg"), src);
    if (fe_quat_) fe_quat_->load(nn::join(prefix, "fe_quat"), src);
    if (tatt_emg_) tatt_emg_->load(nn::join(prefix, "tatt_emg"), src);
    if (tatt_quat_) tatt_quat_->load(nn::join(prefix, "tatt_quat"), src);
    fuse1_.load(nn::join(prefix, "fuse1"), src);
    fuse2_.load(nn::join(prefix, "fuse2"), src);
    lstm_.load(nn::join(prefix, "lstm"), src);
    out_.load(nn::join(prefix, "out"), src);
  }

  /// Sizes every buffer for windows of up to max_t samples.
  void prepare(int max_t) {
    const int cs = c_.emg_channels, c = c_.fused_channels();
    max_t_ = max_t;
    in_.resize(cs + 4, max_t);
    f_.resize(c, max_t);
    g_.resize(c, max_t);
    fe_emg_.prepare(max_t);
    if (fe_quat_) fe_quat_->prepare(max_t);
    if (tatt_emg_) tatt_emg_->prepare(max_t);
    if (tatt_quat_) tatt_quat_->prepare(max_t);
  }
  int prepared_length() const noexcept { return max_t_; }  ///< the longest window forward() accepts, samples

  /// One window: raw sEMG Cs x T and wrist quaternion 4 x T (ignored by
  /// emg_only). Advances the LSTM state; returns the force in newtons.
  T step(nn::In<T> emg, nn::In<T> quat) noexcept {
    const Eigen::Index t = emg.cols();
    const int cs = c_.emg_channels;
    norm_.apply(emg, in_.topRows(cs));
    auto s = in_.topRows(cs).leftCols(t);
    fe_emg_.forward(s, f_.topRows(cs).leftCols(t));
    if (tatt_emg_) tatt_emg_->forward(f_.topRows(cs).leftCols(t));
    if (fe_quat_) {
      canonicalise_quaternions<T>(quat.leftCols(t), in_.bottomRows(4));
      fe_quat_->forward(in_.bottomRows(4).leftCols(t), f_.bottomRows(4).leftCols(t));
      if (tatt_quat_) tatt_quat_->forward(f_.bottomRows(4).leftCols(t));
    }
    fuse1_.forward(f_.leftCols(t), g_.leftCols(t));
    nn::relu_inplace(g_.leftCols(t));
    fuse2_.forward(g_.leftCols(t), f_.leftCols(t));
    nn::relu_inplace(f_.leftCols(t));
    z_.noalias() = f_.leftCols(t).rowwise().mean();
    out_.forward(lstm_.step(z_), y_);
    return y_[0] * force_scale_ + force_offset_;
  }

  /// Zeroes the LSTM state: at each transition into this gesture.
  void reset_state() noexcept { lstm_.reset(); }
  const nn::Vec<T>& h() const noexcept { return lstm_.h(); }  ///< the LSTM's hidden state
  const nn::Vec<T>& c() const noexcept { return lstm_.c(); }  ///< the LSTM's cell state
  /// Sets the LSTM state (h, c), e.g. to resume a sequence.
  void set_state(nn::VecIn<T> h, nn::VecIn<T> c) noexcept { lstm_.set_state(h, c); }

 private:
  McfConfig c_;
  EmgMinMax<T> norm_;
  T force_scale_ = T(1), force_offset_ = T(0);
  nn::FeatureExtractor<T> fe_emg_;
  std::optional<nn::FeatureExtractor<T>> fe_quat_;
  std::optional<nn::TemporalAttention<T>> tatt_emg_, tatt_quat_;
  nn::Conv1d<T> fuse1_, fuse2_;
  nn::Lstm<T> lstm_;
  nn::Linear<T> out_;
  int max_t_ = 0;
  nn::Mat<T> in_, f_, g_;
  nn::Vec<T> z_, y_;
};

}  // namespace midhmi::models
